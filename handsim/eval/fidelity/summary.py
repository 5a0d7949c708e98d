"""How ``handtrack fidelity`` shows the gap (:mod:`handsim.eval.fidelity.meter` measures it): a
Markdown table of each statistic beside the real one (and of the two-hand statistics), and box
plots of both sides' samples."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from handsim.eval.fidelity.meter import pool
from handsim.eval.fidelity.two_hands import STATS


def table(stats: Mapping[str, Mapping], unmatched: Mapping[str, Mapping] | None = None) -> str:
    """The comparison as a Markdown table, then what only one side measured (:func:`one_sided`)."""
    lines = ["| statistic | sim | real | ratio | real range | inside | samples sim / real |",
             "|---|---:|---:|---:|---|---|---:|"]
    for name, v in stats.items():
        ratio = "-" if v["ratio"] is None else f"{v['ratio']:.2f}"
        lines.append(f"| {name} | {v['sim']:.4g} | {v['real']:.4g} | {ratio} | "
                     f"{v['low']:.4g} - {v['high']:.4g} | {'yes' if v['inside'] else 'NO'} | "
                     f"{v['n_sim']} / {v['n_real']} |")
    n = sum(v["inside"] for v in stats.values())
    lines.append(f"\n{n} of {len(stats)} statistics inside the real range")
    for side, other in (("sim", "real clips"), ("real", "simulated suite")):
        if unmatched and unmatched[side]:
            lines.append(f"not in the {other} ({side} only, not compared): " + ", ".join(
                f"{name} {v:.4g}" for name, v in unmatched[side].items()))
    return "\n".join(lines)


def two_hand_table(stats: Mapping[str, Mapping], clips: list[str]) -> str:
    """The two-hand statistics (:mod:`~handsim.eval.fidelity.two_hands`) as a Markdown table:
    each real clip's value, their span and the simulated value inside it or not ("-" where the
    simulated clips show no two hands)."""
    def num(v) -> str:
        return "-" if v is None else f"{v:.4g}"

    lines = ["| statistic | unit | sim | real | real range | inside | "
             + " | ".join(clips) + " | samples sim / real |",
             "|---|---|---:|---:|---|---|" + "---:|" * len(clips) + "---:|"]
    for name, v in stats.items():
        inside = "-" if v["inside"] is None else ("yes" if v["inside"] else "NO")
        lines.append(f"| {name} | {STATS[name]} | {num(v['sim'])} | {num(v['real'])} | "
                     f"{num(v['low'])} - {num(v['high'])} | {inside} | "
                     + " | ".join(num(c) for c in v["by_clip"])
                     + f" | {v['n_sim']} / {v['n_real']} |")
    judged = [v["inside"] for v in stats.values() if v["inside"] is not None]
    lines.append(f"\n{sum(judged)} of {len(judged)} two-hand statistics inside the real range"
                 if judged else "\nno simulated clip shows both hands: nothing compared")
    return "\n".join(lines)


def plot(sim: Mapping[str, list[float]], real: list[Mapping[str, list[float]]], stats, path
         ) -> None:
    """Box plots of each statistic's samples, simulated beside real."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [n for n in stats if n != "speed_hw_p95"]
    pooled = pool(real)
    cols = 4
    rows = int(np.ceil(len(names) / cols))
    fig, axs = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.6 * rows), dpi=100,
                            squeeze=False)
    for ax, name in zip(axs.flat, names, strict=False):
        ax.boxplot([sim.get(name, []), pooled.get(name, [])], showfliers=False)
        ax.set_xticks([1, 2], ["sim", "real"])
        mark = "" if stats[name]["inside"] else "  (outside)"
        ax.set_title(name + mark, fontsize=9, color="black" if not mark else "firebrick")
    for ax in list(axs.flat)[len(names):]:
        ax.axis("off")
    fig.suptitle("Simulated against real clips (boxes: quartiles, whiskers: 1.5 IQR)")
    fig.tight_layout(rect=(0, 0, 1, 0.97))  # room for the title above the top row
    fig.savefig(path)
    plt.close(fig)
