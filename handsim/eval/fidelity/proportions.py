"""Real hands' proportions from landmark files, and the rig's beside them.

A landmark file is a CSV in MediaPipe's layout (``file`` or ``frame``, ``detected``, then
``x0,y0 .. x20,y20`` in px; a two-hand file adds ``hand``, each hand's identity), as the outside
detector writes. Only open hands count (all four fingers straight,
:func:`handsim.world.anatomy.straight`). Every source (file) weighs the same however many frames
it has, so one long clip of one person does not stand for everyone.

Finger widths come from the images when a file names them (a ``file`` column, images beside the
CSV): across the proximal phalanx, at 60 % of its length from the MCP, the first colour-gradient
peak on each side (above half that side's largest, within 0.15 palm lengths) is the finger's edge.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from handsim.eval.formats.landmarks_csv import read_landmark_rows
from handsim.io.opencv_paths import opencv_name
from handsim.world import anatomy

WIDTH_AT = 0.6  # along the proximal phalanx, from the MCP
EDGE_SEARCH = 0.15  # [palm lengths] each side of the finger's axis
EDGE_SHARE = 0.5  # an edge is a gradient peak above this share of the side's largest
STEP_PX = 0.5  # profile sampling step
TOL = 1e-6  # landmark files round: a value on a quartile still counts as inside


def read_landmarks(path: Path) -> list[tuple[str, np.ndarray]]:
    """(image name or frame number, (21, 2) keypoints) of every detected hand in ``path``."""
    return [(key, kp) for key, _, kp in read_landmark_rows(path)]


def finger_widths(image: np.ndarray, kp: np.ndarray) -> np.ndarray:
    """(4,) widths of the proximal phalanges [palm lengths], NaN where no edge was found."""
    lab = cv2.cvtColor(cv2.GaussianBlur(image, (3, 3), 0), cv2.COLOR_BGR2Lab).astype(np.float32)
    _, _, palm = anatomy.palm_frame(kp)
    reach = EDGE_SEARCH * palm
    t = np.arange(-reach, reach + STEP_PX, STEP_PX, dtype=np.float32)
    mid = int(np.argmin(np.abs(t)))
    out = np.full(4, np.nan)
    for f, chain in enumerate(anatomy.CHAINS):
        a, b = kp[chain[0]], kp[chain[1]]
        d = (b - a) / max(float(np.hypot(*(b - a))), 1e-9)
        pts = (a + WIDTH_AT * (b - a) + t[:, None] * np.array([-d[1], d[0]])).astype(np.float32)
        prof = cv2.remap(lab, pts[None, :, 0], pts[None, :, 1], cv2.INTER_LINEAR)[0]
        light = cv2.GaussianBlur(prof[:, :1], (1, 5), 0).ravel()
        grad = np.abs(np.gradient(light)) + 0.5 * np.linalg.norm(
            np.gradient(prof[:, 1:], axis=0), axis=1)
        sides = [_first_peak(grad[mid:]), _first_peak(grad[mid::-1])]
        if None not in sides:
            out[f] = sum(sides) * STEP_PX / palm
    return out


def _first_peak(g: np.ndarray) -> int | None:
    if len(g) < 3 or g.max() <= 0:
        return None
    inner = (g[1:-1] >= EDGE_SHARE * g.max()) & (g[1:-1] >= g[:-2]) & (g[1:-1] >= g[2:])
    hits = np.flatnonzero(inner)
    return int(hits[0]) + 1 if len(hits) else None


def measure_file(path: Path) -> dict[str, np.ndarray]:
    """Per-frame ratios of the open hands in one landmark file (widths where images exist)."""
    values: dict[str, list[float]] = {}
    for name, kp in read_landmarks(path):
        if not anatomy.straight(kp):
            continue
        for key, v in anatomy.ratios(kp).items():
            values.setdefault(key, []).append(v)
        picture = path.parent / str(name)
        image = None
        if picture.suffix and picture.is_file():
            image = cv2.imread(opencv_name("image", picture))
        if image is not None:
            for finger, w in zip(anatomy.FINGERS, finger_widths(image, kp), strict=True):
                if np.isfinite(w):
                    values.setdefault(f"{finger}_width", []).append(float(w))
    return {k: np.asarray(v) for k, v in values.items()}


def pooled(per_file: list[dict[str, np.ndarray]]) -> dict[str, dict[str, float]]:
    """Median and quartiles of each ratio over all files, each file weighing the same: every
    file contributes its own 101 percentiles, however many frames it has."""
    out = {}
    grid = np.linspace(0.0, 100.0, 101)
    for key in sorted({k for d in per_file for k in d}):
        parts = [d[key] for d in per_file if key in d and len(d[key])]
        vals = np.concatenate([np.percentile(p, grid) for p in parts])
        q25, med, q75 = np.percentile(vals, (25, 50, 75))
        out[key] = {"median": float(med), "q25": float(q25), "q75": float(q75),
                    "n": int(sum(len(p) for p in parts)), "sources": len(parts)}
    return out


def to_toml(measured: dict[str, dict[str, float]], sources: list[str]) -> str:
    """The ``anatomy.toml`` the package ships: one table per ratio."""
    lines = ["# Real hands' proportions (palm lengths; degrees), measured by `handtrack anatomy`",
             "# from open hands (all fingers straight), every source weighing the same:",
             *[f"#   {s}" for s in sources], ""]
    for key, m in measured.items():
        lines.append(f"[ratios.{key}]")
        lines += [f"{f} = {round(m[f], 4)}" for f in ("median", "q25", "q75")]
        lines += [f"{f} = {m[f]}" for f in ("n", "sources")]
        lines.append("")
    return "\n".join(lines)


def compare(measured: dict[str, dict[str, float]], rig: dict[str, float]) -> list[dict]:
    """One row per ratio: measured median and quartiles, the rig's value, inside or not."""
    return [{"ratio": k, **{f: m[f] for f in ("median", "q25", "q75", "n")},
             "rig": rig[k],
             "inside": bool(m["q25"] - TOL <= rig[k] <= m["q75"] + TOL)}
            for k, m in measured.items() if k in rig]


def table(rows: list[dict]) -> str:
    """The comparison as a Markdown table."""
    lines = ["| ratio | real median | real quartiles | frames | rig | inside |",
             "|---|---:|---|---:|---:|---|"]
    lines += [f"| {r['ratio']} | {r['median']:.3f} | {r['q25']:.3f} - {r['q75']:.3f} | "
              f"{r['n']} | {r['rig']:.3f} | {'yes' if r['inside'] else 'NO'} |" for r in rows]
    inside = sum(r["inside"] for r in rows)
    return "\n".join(lines) + (f"\n\n{inside} of {len(rows)} ratios of the rig inside the real "
                              "quartiles")
