"""The CI gate: a bench result against a saved baseline, and a JUnit report CI systems show.

A regression is a drop of more than ``tolerance`` tracked frames in a tracker's total or in any
of its video types, counted over the sequences both results hold (a failed run counts as zero).
Trackers or sequences on one side only are listed, never failed.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path


@dataclass(frozen=True)
class Change:
    tracker: str
    type: str  # a Table 1 type id, or "total"
    baseline: int
    now: int
    tolerance: int

    @property
    def delta(self) -> int:
        return self.now - self.baseline

    @property
    def regression(self) -> bool:
        return self.delta < -self.tolerance


@dataclass(frozen=True)
class Comparison:
    changes: list[Change]
    tolerance: int
    #: Tracked frames of each (sequence, seed, tracker) run in the baseline.
    baseline_tracked: dict[tuple[str, object, str], int] = field(default_factory=dict)
    only_baseline: dict[str, list[str]] = field(default_factory=dict)  # "trackers"/"sequences"
    only_now: dict[str, list[str]] = field(default_factory=dict)

    @property
    def regressions(self) -> list[Change]:
        return [c for c in self.changes if c.regression]


def _by_key(results: Mapping) -> dict[tuple[str, object, str], Mapping]:
    return {(r["sequence"], r.get("seed"), r["tracker"]): r for r in results["runs"]}


def compare(now: Mapping, baseline: Mapping, tolerance: int) -> Comparison:
    """Per tracker and type, tracked frames now against the baseline on the sequence x seed
    runs both hold."""
    a, b = _by_key(baseline), _by_key(now)
    seq_a, seq_b = {s for s, _, _ in a}, {s for s, _, _ in b}
    trk_a, trk_b = {t for _, _, t in a}, {t for _, _, t in b}
    shared_trk = [t for t in now["trackers"] if t in trk_a]
    episodes = sorted({(s, k) for s, k, _ in a} & {(s, k) for s, k, _ in b}, key=str)
    changes = []
    for t in shared_trk:
        keys = [(s, k, t) for s, k in episodes if (s, k, t) in a and (s, k, t) in b]
        types = sorted({b[k]["type"] for k in keys})
        for ty in [*types, "total"]:
            ks = [k for k in keys if ty == "total" or b[k]["type"] == ty]
            changes.append(Change(t, ty, sum(a[k]["tracked_frames"] for k in ks),
                                  sum(b[k]["tracked_frames"] for k in ks), tolerance))
    return Comparison(
        changes, tolerance, {k: r["tracked_frames"] for k, r in a.items()},
        {"trackers": sorted(trk_a - trk_b), "sequences": sorted(seq_a - seq_b)},
        {"trackers": sorted(trk_b - trk_a), "sequences": sorted(seq_b - seq_a)})


def report(c: Comparison, baseline: Path) -> str:
    """The comparison as a Markdown table, with the one-sided trackers and sequences listed."""
    lines = [f"Against the baseline {baseline} (a regression: a drop of more than "
             f"{c.tolerance} tracked frames):", "",
             "| tracker | type | baseline | now | change | |", "|---|---|---:|---:|---:|---|"]
    for ch in c.changes:
        verdict = "REGRESSION" if ch.regression else "ok"
        lines.append(f"| {ch.tracker} | {ch.type} | {ch.baseline} | {ch.now} | {ch.delta:+d} | "
                     f"{verdict} |")
    for side, label in ((c.only_baseline, "only in the baseline"), (c.only_now, "only now")):
        for kind, items in side.items():
            if items:
                lines.append(f"\n{kind} {label}: {', '.join(items)}")
    n = len(c.regressions)
    lines.append(f"\n{n} regression{'s' if n != 1 else ''}" if n else "\nno regression")
    return "\n".join(lines)


def junit(results: Mapping, comparison: Comparison | None = None) -> ET.ElementTree:
    """One test case per tracker x sequence x seed; failed runs and (with a baseline) runs
    that lost more than the tolerance are failures."""
    base = comparison.baseline_tracked if comparison is not None else {}
    suite = ET.Element("testsuite", name="handtrack bench", tests=str(len(results["runs"])))
    failures = 0
    for r in results["runs"]:
        case = ET.SubElement(suite, "testcase", classname=f"handtrack.{r['tracker']}",
                             name=f"{r['sequence']} seed {r.get('seed')}",
                             time=f"{r['ms_per_frame'] * r['frames'] / 1000:.3f}")
        props = ET.SubElement(case, "properties")
        for key in ("type", "frames", "tracked_frames", "judged_frames", "on_hand_fraction",
                    "precision_20px", "lost_at", "lost_cause", "success_auc", "mean_iou",
                    "vot_failures", "vot_accuracy"):
            if key in r:  # a replay without a VOT run has no VOT figures
                ET.SubElement(props, "property", name=key, value=str(r[key]))
        why = r.get("failed")
        old = base.get((r["sequence"], r.get("seed"), r["tracker"]))
        if why:
            ET.SubElement(case, "failure", message=why, type="failed")
        elif old is not None and r["tracked_frames"] < old - comparison.tolerance:
            ET.SubElement(case, "failure", type="regression",
                          message=f"tracked {r['tracked_frames']} frames, baseline {old}")
        else:
            continue
        failures += 1
    suite.set("failures", str(failures))
    ET.indent(suite)
    return ET.ElementTree(suite)
