"""The compiled mean shift against the numpy steps it replaces, bit for bit."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from tracker import likelihood
from tracker.kernels import mean_shift
from tracker.likelihood import window_corners, window_sums


def _numpy_shift(s, centres, size, iterations):
    """Mean shift of every window at once, in numpy: the reference."""
    h, w = s.shape[0] - 1, s.shape[1] - 1
    c = centres.astype(np.float64).copy()
    half = size / 2.0
    for _ in range(iterations):
        sums = window_sums(s, *window_corners(c, half, w, h))
        has = sums[:, 0] > 1e-9
        c[has] = sums[has, 1:] / sums[has, :1] + 0.5
    x0, y0, x1, y1 = window_corners(c, half, w, h)
    area = np.maximum((x1 - x0) * (y1 - y0), 1)
    return c, window_sums(s[..., 0], x0, y0, x1, y1) / area


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31), h=st.integers(1, 50), w=st.integers(1, 50),
       n=st.integers(1, 120), iterations=st.integers(0, 4), sparse=st.booleans(),
       one_size=st.booleans())
def test_the_compiled_shift_gives_the_numpy_steps_bit_for_bit(seed, h, w, n, iterations,
                                                             sparse, one_size):
    rng = np.random.default_rng(seed)
    L = rng.random((h, w)).astype(np.float32)
    if sparse:  # windows with no mass keep their centre
        L[rng.random((h, w)) < 0.9] = 0
    s = likelihood.moment_integrals(L)
    centres = rng.uniform(-10, max(h, w) + 10, (n, 2))  # some outside the map
    size = rng.uniform(0, 30, 2 if one_size else (n, 2))
    want = _numpy_shift(s, centres, np.broadcast_to(size, centres.shape), iterations)
    got = mean_shift.shift(s, centres, size, iterations)
    assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])


def test_the_callers_centres_are_left_as_they_were():
    L = np.ones((20, 20), np.float32)
    centres = np.array([[3.0, 4.0]])
    mean_shift.shift(likelihood.moment_integrals(L), centres, np.array([6.0, 6.0]), 2)
    assert centres.tolist() == [[3.0, 4.0]]
