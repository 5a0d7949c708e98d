"""Live runs: the simulated arm and hand over a camera with exact truth, and recording a plate."""
