"""The sim-to-real gap: the same statistics on simulated and real clips, where they come from,
how they are shown, real hands' proportions from landmarks, and the postures sheet."""
