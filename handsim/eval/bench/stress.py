"""Robustness curves: trackers' tracked share as one or two factors sweep a base scenario.

Each grid point is the base scenario with the factors set (:mod:`handsim.world.factors`), run
with every seed by the bench (so it saves as it goes and resumes); a point's share is its
tracked frames over its frames, with the bench's bootstrap interval over seeds. The breaking
point of a tracker is where its share first falls below BREAK_SHARE, interpolated linearly
between grid values.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence

import numpy as np

from handsim.errors import HandsimError
from handsim.eval.scoring import stats
from handsim.world import factors as fx
from handsim.world.scenario import Scenario, parse_scenario, scenario_to_dict

BREAK_SHARE = 0.5
MAX_POINTS = 200  # per factor: a grid larger than this is a typo, not a curve


def parse_factor(text: str) -> tuple[str, list[float]]:
    """``name=lo:hi:n`` (n values, evenly spaced) or ``name=v1,v2,...``, checked."""
    name, sep, spec = text.partition("=")
    name = name.strip()
    where = f"--factor {text!r}"
    if not sep or name not in fx.FACTORS:
        raise HandsimError(f"{where}: give NAME=LOW:HIGH:COUNT or NAME=V1,V2,...; NAME one of "
                           f"{', '.join(fx.FACTORS)}")
    try:
        if ":" in spec:
            lo, hi, n = spec.split(":")
            count = int(n)
            if not 1 <= count <= MAX_POINTS:
                raise ValueError
            values = np.linspace(float(lo), float(hi), count).round(6).tolist()
        else:
            values = [float(v) for v in spec.split(",") if v.strip()]
    except ValueError:
        raise HandsimError(f"{where}: LOW:HIGH:COUNT needs two numbers and a whole count from 1 "
                           f"to {MAX_POINTS}; or give numbers separated by commas") from None
    if not values or len(set(values)) != len(values):
        raise HandsimError(f"{where}: give each value once")
    for v in values:
        fx.check(name, v, where)
    return name, values


def grid(base: Scenario, axes: Sequence[tuple[str, list[float]]]) -> list[tuple[dict, Scenario]]:
    """Every combination of the axes' values, as (factor values, scenario)."""
    if not 1 <= len(axes) <= 2:
        raise HandsimError("give one --factor (a curve) or two (a grid)")
    if len({a[0] for a in axes}) != len(axes):
        raise HandsimError("the two --factor options name the same factor")
    out = []
    for combo in itertools.product(*(values for _, values in axes)):
        point = {name: v for (name, _), v in zip(axes, combo, strict=True)}
        label = ",".join(f"{k}={v:g}" for k, v in point.items())
        data = scenario_to_dict(base)
        data["factors"] = point
        data["name"] = f"{base.name}@{label}"
        out.append((point, parse_scenario(data, f"{base.name} with {label}", data["name"])))
    return out


def curves(results: Mapping, points: Sequence[tuple[dict, Scenario]]) -> list[dict]:
    """Per grid point: its factor values and each tracker's [share, low, high]."""
    entries = {s["name"]: s for s in results["sequences"]}
    out = []
    for values, scenario in points:
        runs = [r for r in results["runs"] if r["sequence"] == scenario.name]
        share = {t: stats.shares(runs, [entries[scenario.name]], t).get("total")
                 for t in results["trackers"]}
        out.append({"factors": values, "scenario": scenario.name, "share": share})
    return out


def breaking_point(values: Sequence[float], shares: Sequence[float]) -> float | None:
    """The first factor value where the share falls below BREAK_SHARE (interpolated), the first
    value if it starts below, None if it never does."""
    for i, s in enumerate(shares):
        if s < BREAK_SHARE:
            if i == 0:
                return float(values[0])
            s0, v0, v1 = shares[i - 1], values[i - 1], values[i]
            return float(v0 + (v1 - v0) * (s0 - BREAK_SHARE) / (s0 - s))
    return None


def breaking_points(axes: Sequence[tuple[str, list[float]]], table: Sequence[dict],
                    trackers: Sequence[str]) -> dict:
    """{tracker: value} for one factor; {tracker: {second value: value}} for two."""
    first, values = axes[0]
    out: dict = {}
    for t in trackers:
        if len(axes) == 1:
            shares = [p["share"][t][0] for p in table]
            out[t] = breaking_point(values, shares)
            continue
        second, others = axes[1]
        out[t] = {}
        for w in others:
            row = [p for p in table if p["factors"][second] == w]
            out[t][f"{w:g}"] = breaking_point([p["factors"][first] for p in row],
                                              [p["share"][t][0] for p in row])
    return out


def _say(value: float | None, start: float) -> str:
    if value is None:
        return "never, over the range tried"
    return f"below from the first value, {value:.3g}" if value == start else f"{value:.3g}"


def summary(axes, breaks: Mapping, trackers: Sequence[str]) -> str:
    first, values = axes[0]
    lines = [f"Where the tracked share first falls below {BREAK_SHARE:.0%} ({first}):"]
    for t in trackers:
        b = breaks[t]
        if len(axes) == 1:
            lines.append(f"  {t}: {_say(b, values[0])}")
        else:
            parts = [f"{axes[1][0]}={w}: {_say(v, values[0])}" for w, v in b.items()]
            lines.append(f"  {t}: " + "; ".join(parts))
    return "\n".join(lines)


def plot(axes, table: Sequence[dict], trackers: Sequence[str], title: str, path) -> None:
    """Share against the first factor with its interval band; for two factors one panel per
    tracker and one curve per value of the second."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    first, values = axes[0]
    panels = [None] if len(axes) == 1 else list(trackers)
    fig, axs = plt.subplots(1, len(panels), figsize=(6.5 * len(panels), 4.5), dpi=100,
                            squeeze=False)
    for ax, panel in zip(axs[0], panels, strict=True):
        series = ([(t, t, None) for t in trackers] if panel is None else
                  [(panel, f"{axes[1][0]}={w:g}", w) for w in axes[1][1]])
        for tracker, label, w in series:
            rows = [p for p in table if w is None or p["factors"][axes[1][0]] == w]
            x = [p["factors"][first] for p in rows]
            s = np.array([p["share"][tracker] for p in rows], float)
            ax.plot(x, s[:, 0], marker="o", ms=3, label=label)
            ax.fill_between(x, s[:, 1], s[:, 2], alpha=0.2)
        ax.axhline(BREAK_SHARE, color="grey", lw=0.8, ls="--")
        ax.set_xlabel(first)
        ax.set_ylabel("share of frames tracked until first loss")
        ax.set_ylim(0, 1.02)
        ax.set_title(title if panel is None else f"{panel}: {title}", fontsize=10)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
