"""The PNGs of ``handtrack validate``: per tracker, real against twin frames until the first loss
on every clip (paired bars); and an overview: the trackers' totals real against twin, and every
pair's lengths against the line where twin equals real.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from handsim.eval.validate import metrics

REAL_COLOUR, TWIN_COLOUR, JUDGED_COLOUR = "#3b6fb6", "#e08a2c", "#d5d9e0"
#: One marker per tracker (hollow, of falling size), so pairs at one point all show.
MARKERS = ("o", "s", "^", "D", "v", "P", "X")


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _fmt(v: float | None, pct: bool = False) -> str:
    if v is None:
        return "-"
    return f"{100 * v:.0f} %" if pct else f"{v:.2f}"


def plot_tracker(tracker: str, pairs: Sequence[Mapping], judged: Mapping[str, int],
                 path: Path) -> None:
    """Paired bars per clip: real (blue) and twin (orange) frames until the first loss of
    ``tracker``, over the clip's judged frames (grey); a star where the twin reproduces the
    real loss."""
    plt = pyplot()
    mine = [p for p in pairs if p["tracker"] == tracker]
    x = np.arange(len(mine))
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(mine) + 2), 4.5), dpi=100)
    ax.bar(x, [judged.get(p["clip"], 0) for p in mine], 0.84, color=JUDGED_COLOUR,
           label="judged frames")
    ax.bar(x - 0.21, [p["real_tracked"] for p in mine], 0.4, color=REAL_COLOUR, label="real")
    ax.bar(x + 0.21, [p["twin_tracked"] for p in mine], 0.4, color=TWIN_COLOUR, label="twin")
    for i, p in enumerate(mine):
        if metrics.agree(p["real_lost_at"], p["twin_lost_at"], p["frames"]):
            ax.plot(i, max(p["real_tracked"], p["twin_tracked"]) * 1.04 + 1, marker="*",
                    color="black", ms=9)
    ax.set_xticks(x, [p["clip"] for p in mine], rotation=20, ha="right", fontsize=8)
    ax.set_ylabel("frames until the first loss")
    ax.set_title(f"{tracker}: real against twin per clip (reproduced "
                 f"{_fmt(metrics.reproduced(mine), True)}, spurious "
                 f"{_fmt(metrics.spurious(mine), True)}; * twin loss within the window)",
                 fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_overview(doc: Mapping, path: Path) -> None:
    """Left: each tracker's total, real beside twin (tau in the title). Right: every pair's
    twin length against its real length, the window of agreement shaded about twin = real."""
    plt = pyplot()
    real, twin = doc["totals"]["real"], doc["totals"]["twin"]
    names = list(real)
    x = np.arange(len(names))
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.8), dpi=100)
    left.bar(x - 0.2, [real[t] for t in names], 0.4, color=REAL_COLOUR, label="real")
    left.bar(x + 0.2, [twin[t] for t in names], 0.4, color=TWIN_COLOUR, label="twin")
    left.set_xticks(x, names)
    left.set_ylabel("frames until the first loss, summed over clips")
    left.set_title(f"Totals: tau-b {_fmt(doc['tau'])} (ties within {doc['tie_frames'] or 0:.0f}"
                   " frames)", fontsize=10)
    left.legend(fontsize=8)
    pairs = doc["pairs"]
    top = max([1, *(max(p["real_tracked"], p["twin_tracked"]) for p in pairs)]) * 1.05
    line = np.linspace(0, top, 50)
    band = np.array([metrics.window(p["frames"]) for p in pairs] or [0.0])
    right.fill_between(line, line - np.median(band), line + np.median(band), color="#eceff3",
                       label="within the median window")
    right.plot(line, line, color="grey", lw=0.8)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, t in enumerate(names):
        mine = [p for p in pairs if p["tracker"] == t]
        right.scatter([p["real_tracked"] for p in mine], [p["twin_tracked"] for p in mine],
                      s=60 - 8 * (i % 5), marker=MARKERS[i % len(MARKERS)], alpha=0.8,
                      facecolors="none", edgecolors=colours[i % len(colours)], label=t)
    right.set_xlim(0, top)
    right.set_ylim(0, top)
    right.set_xlabel("real: frames until the first loss")
    right.set_ylabel("twin: frames until the first loss")
    right.set_title(f"Every clip x tracker: reproduced {_fmt(doc['reproduced'], True)}, "
                    f"spurious {_fmt(doc['spurious'], True)},\nreplay error "
                    f"{_fmt(doc['replay_error_hw'])} hand widths", fontsize=10)
    right.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
