"""Everything that judges: scoring, the bench and its reports, the sim-to-real gap, file formats
and the live augmented run.

- :mod:`~handsim.eval.formats`: truth, keypoint and mask files, clip writing, safe outputs;
- :mod:`~handsim.eval.scoring`: the score of one run, one sequence in lockstep, a clip's score,
  bootstrap intervals;
- :mod:`~handsim.eval.bench`: the bench over a suite, executors, results files, the CI gate,
  stress curves, tables, plots and the HTML report, the paper's numbers;
- :mod:`~handsim.eval.fidelity`: the same statistics on simulated and real clips, hand
  proportions from landmarks, the postures sheet;
- :mod:`~handsim.eval.live`: the simulated hand over a live camera, plate recording.

May use the environment (``handsim.env``) and the layers below it; nothing below imports it.
Within it: formats < scoring < bench, fidelity, live.
"""
