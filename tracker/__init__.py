"""tracker: HTFOA, Flocks of Features, MSEPF and CamShift behind one API (issue 3)."""
