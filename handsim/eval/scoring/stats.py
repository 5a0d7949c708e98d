"""Confidence intervals for the bench's shares: a two-level bootstrap over sequences and seeds.

A type's share is its tracked frames over its frames. Outcomes are nearly all-or-nothing per
clip, so the uncertainty is in which clips (and which episodes of each, the seeds) were drawn.
Each resample draws the type's sequences with replacement, then, for each drawn sequence, its
seeds with replacement; the interval is the 2.5th to 97.5th percentile of the resampled shares.
A total resamples within each type (stratified) and sums. The resampling RNG is fixed, so the
same results give the same intervals.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

RESAMPLES = 2000
LEVEL = 0.95
RNG_SEED = 20140101  # fixed: intervals are a function of the results alone


def _resampled(tracked: np.ndarray, frames: np.ndarray, rng: np.random.Generator
               ) -> tuple[np.ndarray, np.ndarray]:
    """(B,) resampled tracked-frame and frame sums; ``tracked`` (S, K) by sequence and seed."""
    S, K = tracked.shape
    seq = rng.integers(0, S, (RESAMPLES, S))
    seeds = rng.integers(0, K, (RESAMPLES, S, K))
    t = tracked[seq[..., None], seeds].mean(axis=2)  # (B, S): a resampled episode mean
    return t.sum(axis=1), frames[seq].sum(axis=1)


def shares(runs: Sequence[Mapping], sequences: Sequence[Mapping], tracker: str
           ) -> dict[str, list[float]]:
    """{type or "total": [share, low, high]} of ``tracker``; seeds missing from ``runs`` (an
    unfinished bench) are left out of their sequence's mean."""
    rng = np.random.default_rng(RNG_SEED)
    by_key = {(r["sequence"], r.get("seed")): r["tracked_frames"] for r in runs
              if r["tracker"] == tracker}
    out: dict[str, list[float]] = {}
    totals_t, totals_f = np.zeros(RESAMPLES), np.zeros(RESAMPLES)
    point_t = point_f = 0.0
    for ty in sorted({s["type"] for s in sequences}):
        rows, frames = [], []
        for s in sequences:
            if s["type"] != ty:
                continue
            got = [by_key[(s["name"], k)] for k in s.get("seeds", [None])
                   if (s["name"], k) in by_key]
            if got:
                rows.append(got)
                frames.append(s["frames"])
        if not rows:
            continue
        K = max(len(r) for r in rows)
        tracked = np.array([r + [np.mean(r)] * (K - len(r)) for r in rows], float)
        f = np.array(frames, float)
        t_b, f_b = _resampled(tracked, f, rng)
        share = float(tracked.mean(axis=1).sum() / f.sum())
        lo, hi = np.percentile(t_b / f_b, [50 * (1 - LEVEL), 50 * (1 + LEVEL)])
        out[ty] = [round(share, 6), round(float(lo), 4), round(float(hi), 4)]
        totals_t += t_b
        totals_f += f_b
        point_t += tracked.mean(axis=1).sum()
        point_f += f.sum()
    if point_f:
        lo, hi = np.percentile(totals_t / totals_f, [50 * (1 - LEVEL), 50 * (1 + LEVEL)])
        out["total"] = [round(point_t / point_f, 6), round(float(lo), 4), round(float(hi), 4)]
    return out
