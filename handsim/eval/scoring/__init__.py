"""Scoring: a run against ground truth as the paper's Table 2 was scored, one sequence with
every tracker in lockstep, a tracker on an annotated clip, and bootstrap intervals."""
