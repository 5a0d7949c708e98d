"""The walk of a person behind the user: speed, entering and leaving, pauses, gait."""


import numpy as np
import pytest

from handsim.world.bystander import PAUSE_S, bob_m, cadence_hz, plan_walk

FPS = 30.0
HALF_VIEW_M = 1.385  # half of a 60-degree view at 2.4 m
EXTENT_M = (0.25, 0.3)


def _walk(speed=1.0, frames=3000, start=0.4, seed=1):
    return plan_walk(speed, frames, FPS, start, HALF_VIEW_M, EXTENT_M, np.random.default_rng(seed))


def _crossings(walk):
    """(first, last) frame of each walker on their line."""
    seen = np.isfinite(walk.x_m).astype(int)
    edges = np.flatnonzero(np.diff(np.r_[0, seen, 0]))
    return list(zip(edges[::2], edges[1::2] - 1, strict=True))


def test_a_walker_keeps_their_speed_and_crosses_the_view_in_the_expected_time():
    walk = _walk(1.0)
    assert walk.x_m[0] == pytest.approx(0.4)  # the first stands where the person stood
    for a, b in _crossings(walk)[1:-1]:  # whole crossings: the view plus the body's width
        assert np.allclose(np.diff(walk.x_m[a:b + 1]), walk.vx_mps[a] / FPS)
        assert abs(walk.vx_mps[a]) == 1.0
        span = 2 * HALF_VIEW_M + sum(EXTENT_M)
        assert (b - a) / FPS == pytest.approx(span / 1.0, abs=1.5 / FPS)


def test_walkers_enter_and_leave_wholly_out_of_view_and_pause_between():
    walk = _walk(1.3)
    spans = _crossings(walk)
    assert len(spans) >= 8  # 100 s: a walker every few seconds
    directions = set()
    for (a, b), (c, _) in zip(spans, spans[1:], strict=False):
        d = np.sign(walk.vx_mps[a])
        directions.add(d)
        leaving_edge = walk.x_m[b] - EXTENT_M[0] if d > 0 else walk.x_m[b] + EXTENT_M[1]
        assert abs(leaving_edge) > HALF_VIEW_M - 1.3 / FPS  # the body wholly out, near enough
        pause = (c - b - 1) / FPS
        assert PAUSE_S[0] - 1 / FPS <= pause <= PAUSE_S[1] + 1 / FPS
        d_next = np.sign(walk.vx_mps[c])
        entering_edge = walk.x_m[c] + EXTENT_M[1] if d_next > 0 else walk.x_m[c] - EXTENT_M[0]
        assert abs(entering_edge) == pytest.approx(HALF_VIEW_M)  # enters from outside
    assert directions == {-1.0, 1.0}


def test_the_gait_dips_the_body_twice_a_stride_as_walkers_do():
    # Cadence at a usual indoor walking speed: about 110 steps/min at 1.3 m/s.
    assert 100 <= cadence_hz(1.3) * 60 <= 120
    assert bob_m(0.7) == pytest.approx(0.027) and bob_m(1.6) == pytest.approx(0.048)
    walk = _walk(1.3)
    a, b = _crossings(walk)[1]
    lift = walk.lift_m[a:b + 1]
    assert lift.max() <= 0 and lift.min() >= -bob_m(1.3) - 1e-9
    assert np.ptp(lift) == pytest.approx(bob_m(1.3), rel=0.05)
    # Dips per second: the lift's minima, one per step.
    minima = np.sum((lift[1:-1] < lift[:-2]) & (lift[1:-1] <= lift[2:]))
    assert minima / ((b - a) / FPS) == pytest.approx(cadence_hz(1.3), rel=0.25)


def test_the_same_draws_give_the_same_walk_and_speed_zero_stands():
    a, b, c = _walk(seed=4), _walk(seed=4), _walk(seed=5)
    np.testing.assert_array_equal(a.x_m, b.x_m)
    assert not np.array_equal(a.x_m, c.x_m, equal_nan=True)
    still = _walk(0.0, frames=50)
    assert np.all(still.x_m == 0.4) and not still.vx_mps.any() and not still.lift_m.any()
