"""A suite written as a standard tracking dataset (OTB, GOT-10k or VOT), so that a tracking
researcher's own toolkit reads handsim sequences: the layouts as pure writers
(:mod:`~.layouts`) and the export run that renders and writes them (:mod:`~.export`)."""
