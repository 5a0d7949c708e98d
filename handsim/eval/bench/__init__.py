"""The bench: every tracker on a suite in parallel and resumable, its results file, the CI
gate, stress curves, Table 2 and its plots, the HTML report, and the paper's numbers."""
