"""Flocking rules as pure functions on (N, 2) float arrays of feature positions [px].

Flocks of Features (Kolsch & Turk 2004, as HandVu runs it) and the flocking model with obstacle
avoidance of HTFOA (Chen et al. 2014, eq. 4-13). ``D`` is always the (N, N) matrix of pairwise
Euclidean distances of the points it came from. Functions that draw take an explicit ``rng``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

#: HandVu's trimmed medoid leaves out each feature's furthest 15 % of distances.
TRIM_FRACTION = 0.15
#: HandVu: up to 20 colour tries when placing a feature at random, and the minimum colour
#: probability of a pixel a feature may be placed on.
PLACE_TRIES, PLACE_MIN_PROB = 20, 0.5


def distances(points: np.ndarray) -> np.ndarray:
    """(N, N) pairwise distances d(i, j)."""
    x, y = points[:, 0], points[:, 1]
    dx, dy = x[:, None] - x[None, :], y[:, None] - y[None, :]
    return np.sqrt(dx * dx + dy * dy)  # an (N, N, 2) einsum gives the same, 3x slower


def medoid(D: np.ndarray) -> int:
    """Median Feature MF = argmin_i sum_j d(i, j) (eq. 5)."""
    return int(np.argmin(D.sum(axis=1)))


def trimmed_medoid(D: np.ndarray, trim: float = TRIM_FRACTION) -> int:
    """HandVu's flock centre: the medoid after dropping each row's furthest ``trim`` share."""
    n = D.shape[0]
    keep = n - int(np.floor(trim * n))
    return int(np.argmin(np.sort(D, axis=1)[:, :keep].sum(axis=1)))


def neighbour_sets(D: np.ndarray, xi_nby: float, n_nby: int) -> np.ndarray:
    """(N, N) bool N_i = {j : d(i, j) <= xi_nby} U {the n_nby nearest of i} (eq. 4).

    Row i includes i itself (d(i, i) = 0), and at least ``n_nby`` others when N > n_nby.
    """
    n = D.shape[0]
    near = D <= xi_nby
    k = min(n_nby, n - 1)
    if k > 0:
        nearest = np.argpartition(D, k, axis=1)[:, : k + 1]  # k nearest others and i itself
        near[np.arange(n)[:, None], nearest] = True
    return near


def neighbourhood_medoids(D: np.ndarray, nb: np.ndarray) -> np.ndarray:
    """(N,) index MF_nby(i) = argmin_{j in N_i} sum_{k in N_i} d(j, k) (eq. 6)."""
    sums = nb.astype(D.dtype) @ D  # sums[i, j] = sum_{k in N_i} d(k, j)
    sums[~nb] = np.inf
    return np.argmin(sums, axis=1)


def reseed_lost(points: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """HandVu's handling of features LK lost (``LKPyramids``): the survivors packed into the
    first slots, the slots left over holding copies of the survivors in turn. The copies then
    collide with their originals, and the collision rule moves them to random skin pixels
    around the flock centre: every slot stays filled, a lost feature never stays where it was.
    (N, 2) points and (N,) bool survival in, (N, 2) out; with no survivor, unchanged."""
    ok = np.asarray(ok, bool)
    alive = np.asarray(points)[ok]
    if len(alive) == 0 or ok.all():
        return np.asarray(points).copy()
    fill = alive[np.arange(len(points) - len(alive)) % len(alive)]
    return np.concatenate([alive, fill])


def colliding(D: np.ndarray, xi_col: float) -> np.ndarray:
    """Indices to relocate: for every pair closer than xi_col, its second feature (eq. 8)."""
    close = np.triu(D < xi_col, k=1)
    return np.flatnonzero(close.any(axis=0))


def place_randomly(points: np.ndarray, index: int, centre: np.ndarray, size: tuple[float, float],
                   prob: Callable[[np.ndarray], np.ndarray], xi_col: float,
                   rng: np.random.Generator, shape: tuple[int, int]) -> np.ndarray:
    """Move ``points[index]`` to a random pixel of the box ``size`` (w, h) around ``centre``.

    The collision displacement d_ca (eq. 7-8), as HandVu does it: up to 20 candidates, the
    first with colour probability >= 0.5 that is at least xi_col from every other feature; else
    the first skin-coloured one; else the most skin-coloured. Returns a new array.
    """
    w, h = size
    H, W = shape
    cand = centre + rng.uniform(-0.5, 0.5, (PLACE_TRIES, 2)) * (w, h)
    cand = np.clip(cand, 0, (W - 1, H - 1))
    p = prob(cand)
    others = np.delete(points, index, axis=0)
    far = (np.sqrt(((cand[:, None, :] - others[None]) ** 2).sum(-1)).min(1) >= xi_col
           if len(others) else np.ones(len(cand), bool))
    skin = p >= PLACE_MIN_PROB
    pick = np.flatnonzero(skin & far)
    if len(pick) == 0:
        pick = np.flatnonzero(skin)
    choice = pick[0] if len(pick) else int(np.argmax(p))
    out = points.copy()
    out[index] = cand[choice]
    return out


def best_on_skin(candidates: np.ndarray, scores: np.ndarray, count: int) -> np.ndarray:
    """Up to ``count`` of (M, 2) ``candidates`` scoring >= PLACE_MIN_PROB, best first (ties in
    their order): HandVu's choice of start features among the box's corners."""
    order = np.argsort(-np.asarray(scores), kind="stable")
    return candidates[order[np.asarray(scores)[order] >= PLACE_MIN_PROB]][:count]


def place_many(count: int, centre: np.ndarray, size: tuple[float, float],
               prob: Callable[[np.ndarray], np.ndarray], rng: np.random.Generator,
               shape: tuple[int, int]) -> np.ndarray:
    """(count, 2) random pixels of the box ``size`` around ``centre``, each the first of
    PLACE_TRIES candidates with colour probability >= PLACE_MIN_PROB (else the most probable):
    :func:`place_randomly`'s rule for many features at once, without its spacing test (the
    collision rule that runs next spaces them)."""
    H, W = shape
    half = np.asarray(size, float) / 2
    lo = np.clip(np.asarray(centre, float) - half, 0, (W - 1, H - 1))
    hi = np.clip(np.asarray(centre, float) + half, 0, (W - 1, H - 1))
    cand = rng.uniform(lo, np.maximum(hi, lo + 1e-6), (count, PLACE_TRIES, 2))
    p = prob(cand.reshape(-1, 2)).reshape(count, PLACE_TRIES)
    good = p >= PLACE_MIN_PROB
    pick = np.where(good.any(axis=1), good.argmax(axis=1), p.argmax(axis=1))
    return cand[np.arange(count), pick]


def centre_in_box(points: np.ndarray, centre: np.ndarray, half: tuple[float, float]
                  ) -> np.ndarray:
    """HandVu's centring: a feature outside the box centre +/- ``half`` moves halfway to the
    centre, in x and y separately, repeatedly until inside (closed form: k halvings)."""
    d = points - centre
    half = np.asarray(half, dtype=points.dtype)
    ratio = np.abs(d) / np.maximum(half, 1e-9)
    k = np.where(ratio > 1, np.ceil(np.log2(np.maximum(ratio, 1.0))), 0.0)
    return centre + d / 2.0**k


def strays(D: np.ndarray, mf: int, mf_nby: np.ndarray, xi_cen: float, xi_nby: float
           ) -> np.ndarray:
    """(N,) bool: feature i has strayed, d(i, MF) > xi_cen and d(i, MF_nby(i)) > xi_nby (eq. 9)."""
    n = D.shape[0]
    return (D[:, mf] > xi_cen) & (D[np.arange(n), mf_nby] > xi_nby)


def pull(points: np.ndarray, targets: np.ndarray, radius: float) -> np.ndarray:
    """p_i <- p_i + (t_i - p_i) / 2, repeated until d(p_i, t_i) <= radius (eq. 10).

    Closed form: after k halvings the distance is d / 2**k, so k = ceil(log2(d / radius)).
    ``targets`` is (N, 2) (MF_nby(i) per feature) or (2,) (one sub-flock medoid, section 2.2).
    """
    d = np.sqrt(((points - targets) ** 2).sum(-1))
    k = np.where(d > radius, np.ceil(np.log2(np.maximum(d / max(radius, 1e-9), 1.0))), 0.0)
    return targets + (points - targets) / (2.0**k)[:, None]


def split_candidates(D: np.ndarray, mf: int, mf_nby: np.ndarray, xi_spl: float,
                     test: str = "neighbourhood") -> np.ndarray:
    """(N,) distance measured by the split test (eq. 11); a split is due where it > xi_spl.

    ``"literal"``: d(i, MF_nby(i)), as eq. 11 prints it. ``"neighbourhood"`` (the default): the
    distance of i's neighbourhood medoid from the flock medoid, d(MF_nby(i), MF): a group of
    features held by an obstacle has its own neighbourhood medoid, left behind by the flock.
    """
    n = D.shape[0]
    if test == "literal":
        return D[np.arange(n), mf_nby]
    return D[mf_nby, mf]


def split_members(D: np.ndarray, nb: np.ndarray, trigger: int, mf_nby: np.ndarray, mf: int,
                  members: str = "neighbours") -> np.ndarray:
    """(N,) bool sub-flock a: V_a = N_trigger (eq. 12), V_b = V - V_a.

    ``"nearest"`` instead puts each feature in a if it is nearer MF_nby(trigger) than the flock
    medoid MF (a 2-centre partition), for obstacles that hold scattered features.
    """
    if members == "nearest":
        return D[:, mf_nby[trigger]] < D[:, mf]
    return nb[trigger].copy()


def move_range(track: np.ndarray) -> float:
    """move_range = d(p(t), p(t + xi/2)) + d(p(t + xi/2), p(t + xi)) of a medoid track (eq. 13).

    ``track`` is (K, 2): the sub-flock medoid's position in the K = xi_t + 1 frames since the
    split. Two halves, so that a sub-flock that went and came back does not count as still.
    """
    t = np.asarray(track, dtype=np.float64)
    mid = (len(t) - 1) // 2
    return float(np.hypot(*(t[mid] - t[0])) + np.hypot(*(t[-1] - t[mid])))


def continuing_group(means: np.ndarray, origin: np.ndarray, velocity: np.ndarray,
                     frames: int) -> int:
    """Of two sub-flocks (their (2, 2) means), the one nearer where the output was heading:
    ``origin`` + ``frames`` x ``velocity``, the output's last position and motion [px/frame]
    before the split. Ties go to the first."""
    predicted = np.asarray(origin, float) + frames * np.asarray(velocity, float)
    d = np.hypot(*(np.asarray(means, float) - predicted).T)
    return int(d[1] < d[0])
