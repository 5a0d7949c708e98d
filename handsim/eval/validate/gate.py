"""``validate --baseline``: a run's agreement with real footage against a saved one, as the
bench's gate does for tracked frames (:mod:`handsim.eval.bench.gate`).

Both sides are recomputed on the (clip, tracker) pairs they share, so a baseline of more or
fewer clips or trackers compares like with like. A drop of ``reproduced`` or ``tau`` (or either
becoming undefined where the baseline had a number) is a regression; the rest are shown.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from handsim.eval.validate import metrics

#: The figures that fail the gate when they drop; the others are reported beside them.
GATED = ("reproduced", "tau")
SHOWN = ("spurious",)
#: Differences below this are rounding, not a change (the figures are shares and tau).
EPSILON = 1e-9


@dataclass(frozen=True)
class Change:
    name: str
    baseline: float | None
    now: float | None

    @property
    def regression(self) -> bool:
        if self.name not in GATED or self.baseline is None:
            return False
        return self.now is None or self.now < self.baseline - EPSILON


@dataclass(frozen=True)
class Comparison:
    changes: list[Change]
    shared: int  # (clip, tracker) pairs both hold
    only_baseline: list[str]
    only_now: list[str]

    @property
    def regressions(self) -> list[Change]:
        return [c for c in self.changes if c.regression]


def _keyed(pairs: Sequence[Mapping]) -> dict[tuple[str, str], Mapping]:
    return {(p["clip"], p["tracker"]): p for p in pairs}


def compare(now: Sequence[Mapping], baseline: Sequence[Mapping]) -> Comparison:
    """The gated and shown figures of both runs' pairs, on the pairs both hold."""
    a, b = _keyed(baseline), _keyed(now)
    shared = [k for k in b if k in a]
    old = metrics.summary([a[k] for k in shared], [])
    new = metrics.summary([b[k] for k in shared], [])
    changes = [Change(n, old[n], new[n]) for n in (*GATED, *SHOWN)]
    return Comparison(changes, len(shared), [f"{c}/{t}" for c, t in a if (c, t) not in b],
                      [f"{c}/{t}" for c, t in b if (c, t) not in a])


def _fmt(v: float | None) -> str:
    return "-" if v is None else f"{v:.3f}"


def report(c: Comparison, baseline: Path) -> str:
    """The comparison in a few lines: each figure then and now, and what dropped."""
    lines = [f"Against the baseline {baseline}, on the {c.shared} clip x tracker pairs both "
             "hold:"]
    for ch in c.changes:
        verdict = " DROPPED" if ch.regression else ""
        lines.append(f"  {ch.name}: {_fmt(ch.baseline)} -> {_fmt(ch.now)}{verdict}")
    for label, items in (("only in the baseline", c.only_baseline), ("only now", c.only_now)):
        if items:
            lines.append(f"  pairs {label}: {', '.join(items)}")
    dropped = [ch.name for ch in c.regressions]
    lines.append(f"{' and '.join(dropped)} dropped" if dropped else "no drop")
    return "\n".join(lines)
