"""The camera's radial distortion: its inverse, and OpenCV's model with the same k1."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from handsim.world.camera import (
    Camera,
    distort,
    distortion_gain,
    fold_radius,
    half_diagonal,
    opencv_k1,
    undistort,
)

CENTRE = np.array([320.0, 240.0])
#: Iterate OpenCV's undistortion to convergence (its default stops after 5 steps).
CONVERGED = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 200, 1e-12)


def _radius(points):
    return np.hypot(*((points - CENTRE) / half_diagonal()).T)


def _pixels(n=500, seed=0, margin=80):
    rng = np.random.default_rng(seed)
    return rng.uniform([-margin, -margin], [640 + margin, 480 + margin], (n, 2))


@pytest.mark.parametrize("k1", [-0.4, -0.15, -0.05, 0.05, 0.2, 0.4])
def test_undistort_inverts_distort(k1):
    p = _pixels()
    inside = _radius(p) < 0.999 * fold_radius(k1)  # beyond the fold every point is the fold's
    assert np.abs(undistort(distort(p, k1), k1)[inside] - p[inside]).max() < 1e-8
    seen = _pixels(seed=1, margin=0)
    reach = _radius(seen) < (0.99 * 2 / 3 * fold_radius(k1) if k1 < 0 else np.inf)
    assert np.abs(distort(undistort(seen, k1), k1)[reach] - seen[reach]).max() < 1e-8


@pytest.mark.parametrize("k1", [-0.3, -0.15, -0.05, 0.1, 0.4])
@pytest.mark.parametrize("hfov", [60.0, 78.0])
def test_it_is_opencvs_radial_model_with_k1_in_focal_lengths(k1, hfov):
    f = Camera(hfov_deg=hfov).focal_px
    K = np.array([[f, 0, CENTRE[0]], [0, f, CENTRE[1]], [0, 0, 1]])
    D = np.array([opencv_k1(k1, f), 0, 0, 0])
    ideal = _pixels(seed=2)
    ideal = ideal[_radius(ideal) < 0.99 * fold_radius(k1)]
    rays = np.c_[(ideal - CENTRE) / f, np.ones(len(ideal))]
    shown, _ = cv2.projectPoints(rays, np.zeros(3), np.zeros(3), K, D)
    assert np.abs(shown.reshape(-1, 2) - distort(ideal, k1)).max() < 1e-8
    seen = _pixels(seed=3, margin=0)
    seen = seen[_radius(seen) < (0.98 * 2 / 3 * fold_radius(k1) if k1 < 0 else np.inf)]
    back = cv2.undistortPoints(seen.reshape(-1, 1, 2), K, D, P=K, criteria=CONVERGED)
    assert np.abs(back.reshape(-1, 2) - undistort(seen, k1)).max() < 1e-6


def test_barrel_pulls_points_in_and_pincushion_pushes_them_out():
    corner = np.array([[0.0, 0.0], [640.0, 480.0]])
    assert np.allclose(distort(CENTRE[None], -0.2), CENTRE)  # the centre stays
    assert (_radius(distort(corner, -0.1)) == pytest.approx(0.9))  # r' = r (1 + k1 r^2) at r=1
    assert (_radius(distort(corner, 0.1)) == pytest.approx(1.1))
    assert np.array_equal(distort(corner, 0.0), corner) and np.array_equal(
        undistort(corner, 0.0), corner)


def test_beyond_the_fold_points_stay_at_the_fold_and_radii_never_fold_back():
    k1 = -0.3
    r = np.linspace(0, 3, 400)
    p = CENTRE + np.c_[r, np.zeros_like(r)] * half_diagonal()
    shown = _radius(distort(p, k1))
    assert np.all(np.diff(shown) >= -1e-12)  # outward stays outward
    peak = 2 / 3 * fold_radius(k1)
    assert shown.max() == pytest.approx(peak)
    far = CENTRE + np.array([[0.95, 0.0]]) * half_diagonal() * 2  # seen past the peak
    assert _radius(undistort(far, k1))[0] == pytest.approx(fold_radius(k1))


def test_the_gain_is_the_local_magnification():
    k1 = -0.15
    p = np.array([[600.0, 400.0], [330.0, 250.0]])
    step = 0.5
    for q, g in zip(p, distortion_gain(p, k1), strict=True):
        dx = distort(np.array([q + (step, 0), q - (step, 0)]), k1)
        dy = distort(np.array([q + (0, step), q - (0, step)]), k1)
        (a, b), (c, d) = dx[0] - dx[1], dy[0] - dy[1]
        area = abs(a * d - b * c) / (2 * step) ** 2
        assert g == pytest.approx(np.sqrt(area), rel=1e-4)
    assert distortion_gain(CENTRE[None], k1)[0] == pytest.approx(1.0)
