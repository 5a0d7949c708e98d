"""``handtrack validate``: does the simulator predict real footage? Each real clip's twin
(:mod:`handsim.eval.twin`) is run beside the clip by every tracker, both scored alike, and the
agreement is a few numbers: the real losses the twins reproduce, the twins' spurious losses, the
trackers' order (Kendall's tau-b) and how far the twin's hand is from the real one.

:mod:`~.metrics` (pure functions of per-clip pairs), :mod:`~.clips` (finding clips on disk),
:mod:`~.lockstep` (trackers on one stream of frames), :mod:`~.runner` (one clip, and the run),
:mod:`~.store` (per-clip results, resume), :mod:`~.gate` (against a baseline), :mod:`~.plots`,
:mod:`~.report` (tables, strips and the HTML page).
"""
