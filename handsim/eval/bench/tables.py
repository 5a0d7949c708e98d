"""Reading the bench: Table 2 as Markdown beside the paper's, and the PNG plots.

Absolute frame counts are only comparable with the paper's on the ``table1`` suite (the same
frame totals per type); the "% of frames" columns compare any suite.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from handsim.eval.bench import paper
from handsim.eval.scoring import crossings, score


def _pct(num: float, den: float) -> str:
    return f"{100 * num / den:.1f} %" if den else "-"


def _n(v: float) -> str:
    return str(int(v)) if float(v).is_integer() else f"{v:.1f}"


def _interval(iv: Sequence[float] | None) -> str:
    return f"{100 * iv[0]:.1f} % [{100 * iv[1]:.1f}, {100 * iv[2]:.1f}]" if iv else "-"


def _seeds(results: Mapping) -> int:
    return max((len(s.get("seeds", [None])) for s in results["sequences"]), default=1)


def table2(results: Mapping, crossings: bool = True) -> str:
    """Markdown table in Table 2's layout: trackers x types, total, % of frames, ms/frame;
    then each type's share with its 95 % interval beside the paper's; then, with
    ``crossings`` and where the suite's hands cross, :func:`crossing_table`."""
    types = list(results["frames_by_type"])
    frames = results["frames_by_type"]
    total_frames = sum(frames.values())
    seeds = _seeds(results)
    criterion = results.get("criterion", "mask")
    head = ("| tracker | " + " | ".join(types)
            + " | total | % of frames | % on hand | ms/frame |")
    rule = "|---|" + "---:|" * (len(types) + 4)
    per = f", mean of {seeds} seeds per sequence" if seeds > 1 else ""
    lines = [f"Tracked frames until first loss ({criterion} criterion), summed per video type "
             f"(suite `{results['suite']}`, {total_frames} frames{per}; paper: Table 2 on "
             f"{sum(paper.FRAMES.values())} real frames). \"% on hand\": the share of all "
             "judged frames on the hand, losses and recoveries included.", "", head, rule]
    for t in results["trackers"]:
        row = results["by_type"][t]
        total = sum(row.values())
        ms = [r["ms_per_frame"] for r in results["runs"] if r["tracker"] == t]
        lines.append(f"| {t} | " + " | ".join(_n(row[ty]) for ty in types)
                     + f" | {_n(total)} | {_pct(total, total_frames)} | "
                     + f"{_on_hand(results['runs'], t)} | "
                     + (f"{np.median(ms):.2f}" if ms else "-") + " |")
        if t in paper.TABLE2:
            p = paper.TABLE2[t]
            cells = [str(p.get(ty, "-")) for ty in types]
            ptotal = sum(p.get(ty, 0) for ty in types)
            pframes = sum(paper.FRAMES.get(ty, 0) for ty in types)
            lines.append(f"| {t} (paper) | " + " | ".join(cells) + f" | {ptotal} | "
                         f"{_pct(ptotal, pframes)} | - | {paper.MS_PER_FRAME.get(t, '-')} |")
    lines += ["", "Share of each type's frames tracked, with its 95 % bootstrap interval over "
              "sequences and seeds (ours / paper; * where the paper's share lies outside our "
              "interval):", "",
              "| tracker | " + " | ".join(types) + " | total |",
              "|---|" + "---:|" * (len(types) + 1)]
    for t in results["trackers"]:
        iv = results.get("intervals", {}).get(t, {})
        cells = []
        for ty in [*types, "total"]:
            theirs, outside = "-", ""
            if t in paper.TABLE2 and (ty in paper.FRAMES or ty == "total"):
                keys = [k for k in types if k in paper.FRAMES] if ty == "total" else [ty]
                share = sum(paper.TABLE2[t][k] for k in keys) / sum(paper.FRAMES[k] for k in keys)
                theirs = f"{100 * share:.1f} %"
                if ty in iv and not iv[ty][1] <= share <= iv[ty][2]:
                    outside = " *"
            cells.append(f"{_interval(iv.get(ty))} / {theirs}{outside}")
        lines.append(f"| {t} | " + " | ".join(cells) + " |")
    more = crossing_table(results) if crossings else ""
    return "\n".join(lines) + (f"\n\n{more}" if more else "")


def crossing_counts(runs: Sequence[Mapping], name: str) -> tuple[int, int, int] | None:
    """Judged crossings, met on the target and held, summed over the runs of ``name``
    (:mod:`handsim.eval.scoring.crossings`); None when none of its sequences has one."""
    mine = [r for r in runs if r["tracker"] == name and "crossings" in r]
    if not mine:
        return None
    return tuple(sum(r[k] for r in mine) for k in score.CROSSING_KEYS)


def crossing_table(results: Mapping) -> str:
    """Markdown: per tracker, the share of the crossings it met on the target after which it
    is still on the target CROSSING_LAG frames later; "" when the suite's hands never cross."""
    rows = [(t, crossing_counts(results["runs"], t)) for t in results["trackers"]]
    if all(c is None for _, c in rows):
        return ""
    lines = [f"Crossings (the hands' boxes begin to overlap; {results.get('criterion', 'mask')} "
             "criterion): of those a tracker met on the target, the share after which it is "
             f"still on the target {crossings.CROSSING_LAG} frames later (or when the target is "
             "next seen); a crossing whose clip ends first is not judged.", "",
             "| tracker | crossings | met on the target | held | % held |",
             "|---|---:|---:|---:|---:|"]
    for t, c in rows:
        judged, met, held = c or (0, 0, 0)
        lines.append(f"| {t} | {judged} | {met} | {held} | {_pct(held, met)} |")
    return "\n".join(lines)


def _on_hand(runs: Sequence[Mapping], name: str) -> str:
    """The share of all judged frames (of every run of ``name``) on the hand: where a tracker
    that finds the hand again after a loss earns what the first-loss count does not show."""
    mine = [r for r in runs if r["tracker"] == name]
    judged = sum(r["judged_frames"] for r in mine)
    on = sum(r["on_hand_fraction"] * r["judged_frames"] for r in mine if not r.get("failed"))
    return _pct(on, judged)


def parse_table2(text: str) -> dict[str, dict[str, int]]:
    """The 'ours' rows of :func:`table2`'s first table back as {tracker: {type: frames}}."""
    lines = [ln for ln in text.splitlines() if ln.startswith("|")]
    types = [c.strip() for c in lines[0].strip("|").split("|")][1:-4]
    out = {}
    for ln in lines[2:]:
        cells = [c.strip() for c in ln.strip("|").split("|")]
        if cells[0] == "tracker":
            break
        if not cells[0].endswith("(paper)"):
            out[cells[0]] = {ty: float(v) if "." in v else int(v)
                             for ty, v in zip(types, cells[1:], strict=False)}
    return out


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_table2(results: Mapping, path: Path) -> None:
    """Grouped bars: share of each type's frames tracked, ours (solid) beside the paper's."""
    plt = pyplot()
    types = list(results["frames_by_type"])
    trackers = results["trackers"]
    x = np.arange(len(types))
    width = 0.8 / max(len(trackers), 1)
    fig, ax = plt.subplots(figsize=(11, 4.5), dpi=100)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    first_paper = next((t for t in trackers if t in paper.TABLE2), None)
    for i, t in enumerate(trackers):
        ours = np.array([results["by_type"][t][ty] / results["frames_by_type"][ty]
                         for ty in types])
        pos = x - 0.4 + width * (i + 0.5)
        iv = results.get("intervals", {}).get(t, {})
        err = None
        if all(ty in iv for ty in types):
            lo, hi = (np.array([iv[ty][j] for ty in types]) for j in (1, 2))
            err = np.vstack([np.clip(ours - lo, 0, None), np.clip(hi - ours, 0, None)])
        ax.bar(pos, ours, width * 0.9, color=colours[i % len(colours)], label=f"{t} (ours)",
               yerr=err, capsize=2, error_kw={"elinewidth": 0.8})
        if t in paper.TABLE2:
            theirs = [paper.TABLE2[t][ty] / paper.FRAMES[ty] for ty in types]
            ax.scatter(pos, theirs, marker="_", s=220, linewidths=2.5, color="black",
                       zorder=3, label="paper" if t == first_paper else None)
    ax.set_xticks(x, types)
    ax.set_xlabel("video type (speed quick, posture change, short sleeves)")
    ax.set_ylabel("share of frames tracked until first loss")
    ax.set_ylim(0, 1)
    ax.set_title(f"Table 2 on suite '{results['suite']}' ({results.get('criterion', 'mask')} "
                 "criterion): bars ours with 95 % intervals, black ticks the paper")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def pooled_precision(runs: Sequence[Mapping]) -> tuple[np.ndarray, float, float | None]:
    """Precision curve, precision at 20 px and mean centre error [px] of ``runs`` together:
    over all their judged frames (each run weighted by its judged frames; a failed run's are
    misses, :mod:`handsim.eval.scoring.score`). The error is None where no run has one."""
    w = np.array([r["judged_frames"] for r in runs], float)
    if not len(runs) or w.sum() <= 0:
        return np.zeros(len(score.CURVE_PX)), 0.0, None
    curve = np.average(np.array([r["precision_curve"] for r in runs], float), axis=0, weights=w)
    p20 = float(np.average([r["precision_20px"] for r in runs], weights=w))
    errs = [(r["mean_center_error_px"], wi) for r, wi in zip(runs, w, strict=True)
            if r.get("mean_center_error_px") is not None]
    err = float(np.average([a for a, _ in errs], weights=[b for _, b in errs])) \
        if errs and sum(b for _, b in errs) > 0 else None
    return curve, p20, err


def plot_precision(results: Mapping, path: Path) -> None:
    """OTB precision curves: share of judged frames within a centre-error threshold, per
    tracker (frames without an answer and failed runs count as misses)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.5), dpi=100)
    for t in results["trackers"]:
        runs = [r for r in results["runs"] if r["tracker"] == t]
        if not runs:
            continue
        curve, p20, _ = pooled_precision(runs)
        ax.plot(score.CURVE_PX, curve, label=f"{t} [{p20:.2f} at 20 px]")
    ax.axvline(score.PRECISION_PX, color="grey", lw=0.8, ls="--")
    curve_plot(plt, fig, ax, ("centre error threshold [px]", "precision (share of frames)"),
               f"Precision, suite '{results['suite']}'", path)


def curve_plot(plt, fig, ax, labels: tuple[str, str], title: str, path: Path) -> None:
    """Finish and save a plot of shares against a threshold (precision, success): axis
    labels, shares from 0 to 1, a legend, written to ``path`` and closed."""
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.set_ylim(0, 1)
    ax.set_title(title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def figure3(tracker: str, param: str, values: Sequence, by_value: Sequence[Mapping]
            ) -> tuple[str, dict]:
    """Figure 3's columns (eq. 14) as a Markdown table, and the heights.

    sum(type) is the summed tracking length of a type; each type's columns are divided by that
    type's largest sum over the values tried, so the best value of each type reaches 1.
    """
    types = list(by_value[0]["frames_by_type"])
    frames = np.array([by_value[0]["frames_by_type"][ty] for ty in types], float)
    sums = np.array([[r["by_type"][tracker][ty] for ty in types] for r in by_value], float)
    top = np.maximum(sums.max(axis=0, keepdims=True), 1)
    heights = sums / top
    # The 95 % intervals of each share, in the same units as the heights.
    bounds = np.array([[[r.get("intervals", {}).get(tracker, {}).get(ty, [np.nan] * 3)[j]
                         for ty in types] for r in by_value] for j in (1, 2)], float)
    lo, hi = bounds * frames / top
    lines = [f"{tracker}: {param} swept; column heights as eq. 14 (per type, best = 1).", "",
             f"| {param} | " + " | ".join(types) + " | total frames |",
             "|---|" + "---:|" * (len(types) + 1)]
    for v, h, s in zip(values, heights, sums, strict=True):
        lines.append(f"| {v} | " + " | ".join(f"{x:.2f}" for x in h) + f" | {_n(s.sum())} |")
    best = values[int(np.argmax(sums.sum(axis=1)))]
    paper_best = f" (paper: {paper.N_NBY_BEST})" if param == "n_nby" else ""
    lines += ["", f"Best {param} by total tracked frames: {best}{paper_best}."]
    return "\n".join(lines), {"types": types, "values": list(values),
                              "heights": heights.round(4).tolist(), "sums": sums.tolist(),
                              "heights_low": np.nan_to_num(lo, nan=0).round(4).tolist(),
                              "heights_high": np.nan_to_num(hi, nan=0).round(4).tolist()}


def plot_figure3(param: str, fig3: Mapping, path: Path) -> None:
    plt = pyplot()
    types, values, heights = fig3["types"], fig3["values"], np.array(fig3["heights"])
    x = np.arange(len(types))
    width = 0.8 / len(values)
    fig, ax = plt.subplots(figsize=(10, 4.5), dpi=100)
    lo = np.array(fig3.get("heights_low", heights))
    hi = np.array(fig3.get("heights_high", heights))
    for i, v in enumerate(values):
        err = np.vstack([np.clip(heights[i] - lo[i], 0, None), np.clip(hi[i] - heights[i], 0,
                                                                         None)])
        ax.bar(x - 0.4 + width * (i + 0.5), heights[i], width * 0.9, label=f"{param}={v}",
               yerr=err, capsize=2, error_kw={"elinewidth": 0.8})
    ax.set_xticks(x, types)
    ax.set_xlabel("video type")
    ax.set_ylabel("height (eq. 14)")
    ax.set_ylim(0, max(1.05, float(np.max(hi)) + 0.05))
    ax.set_title(f"Figure 3: {param} swept (bars: 95 % intervals)")
    ax.legend(fontsize=8, ncol=len(values))
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
