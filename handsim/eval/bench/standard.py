"""The tracking community's figures of a bench, beside the paper's: success, precision, VOT.

Per tracker, over all its runs' frames pooled (as GOT-10k and VOT pool a dataset): the success
plot's area under the curve and the average overlap (:mod:`~handsim.eval.scoring.overlap`),
precision at 20 px, and VOT's robustness (failures per 100 frames, re-initialised after each)
with its accuracy (:mod:`~handsim.eval.scoring.resets`). A failed run counts as a tracker that
never answered. Runs replayed from result files without a VOT run have no robustness figure.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from handsim.eval.bench import tables
from handsim.eval.scoring import overlap, resets


def figures(runs: Sequence[Mapping]) -> dict:
    """The pooled figures of one tracker's ``runs``: success curve and AUC, mean IoU,
    precision at 20 px, VOT failures, frames, failure rate and accuracy (None where no run has
    them)."""
    out = overlap.pooled(runs)
    _, p20, _ = tables.pooled_precision(runs) if runs else (None, 0.0, None)
    out["precision_20px"] = p20
    if any("vot_failures" in r for r in runs):
        out.update(resets.pooled(runs))
    else:
        out.update({"vot_failures": None, "vot_frames": None, "vot_failure_rate": None,
                    "vot_accuracy": None, "vot_accuracy_frames": None})
    return out


def by_tracker(results: Mapping) -> dict[str, dict]:
    """:func:`figures` of every tracker of a results document."""
    return {t: figures([r for r in results["runs"] if r["tracker"] == t])
            for t in results["trackers"]}


def _f(v, fmt: str) -> str:
    return "-" if v is None else format(v, fmt)


def table(results: Mapping) -> str:
    """Markdown: the standard figures per tracker (:func:`by_tracker`)."""
    fig = results.get("standard") or by_tracker(results)
    lines = ["Standard metrics, all frames pooled as GOT-10k pools them: success AUC (OTB's 21 "
             "thresholds of IoU with the hand's box), average overlap (GOT-10k's AO), precision "
             "at 20 px; "
             f"VOT's protocol (re-initialised {resets.SKIP_FRAMES} frames after each failure, "
             "IoU 0): failures per 100 frames and accuracy (mean IoU, "
             f"the {resets.BURN_IN} frames after each start not counted).", "",
             "| tracker | success AUC | average overlap | precision 20 px | VOT failures "
             "/ 100 frames | VOT failures | VOT accuracy |", "|---|---:|---:|---:|---:|---:|---:|"]
    for t in results["trackers"]:
        f = fig[t]
        lines.append(f"| {t} | {f['success_auc']:.3f} | {f['mean_iou']:.3f} | "
                     f"{f['precision_20px']:.3f} | {_f(f['vot_failure_rate'], '.2f')} | "
                     f"{_f(f['vot_failures'], 'd')} | {_f(f['vot_accuracy'], '.3f')} |")
    return "\n".join(lines)


def plot_success(results: Mapping, path: Path) -> None:
    """OTB's success plot: the share of frames whose IoU exceeds each threshold, per tracker,
    its AUC in the legend."""
    plt = tables.pyplot()
    fig = results.get("standard") or by_tracker(results)
    figure, ax = plt.subplots(figsize=(6, 4.5), dpi=100)
    for t in results["trackers"]:
        f = fig[t]
        ax.plot(overlap.SUCCESS_THRESHOLDS, np.asarray(f["success_curve"]),
                label=f"{t} [{f['success_auc']:.3f}]")
    ax.set_xlim(0, 1)
    tables.curve_plot(plt, figure, ax, ("overlap threshold (IoU with the hand's box)",
                                        "success rate (share of frames)"),
                      f"Success, suite '{results['suite']}' [AUC]", path)
