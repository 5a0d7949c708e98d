"""The parameters several trackers share, each declared once: its range, unit, doc and source.

Each function returns the dataclass field (:func:`tracker.params.rng_field`) for one parameter;
a params class that has it calls the function, with its own default where its tracker's differs.
The KLT flock's fields are FoF's, HTFOA's and the guided flock's (HandVu's defaults); the
particle fields are MSEPF's and the guided flock's likelihood layer's.
"""

from __future__ import annotations

from typing import Any

from tracker.params import rng_field

# The KLT flock (HandVu: config/default.conductor, OpticalFlow.cpp).


def n_features(default: int = 50) -> Any:
    return rng_field(4, 1000, default, "features in the flock (HandVu: 50)")


def min_features(default: int = 15) -> Any:
    return rng_field(1, 1000, default, "fewest LK survivors the flock keeps (HandVu's loss "
                     "limit, 15): below it FoF and HTFOA are lost and the guided flock is "
                     "re-seeded where its particles are")


def xi_col(default: float = 3.0) -> Any:
    return rng_field(0.0, 100.0, default, "[px] collision distance (paper: xi_col; HandVu: 3)")


def lk_win(default: int = 23) -> Any:
    return rng_field(5, 101, default, "[px] LK window side (HandVu's 11 half-width)")


def lk_levels(default: int = 3) -> Any:
    return rng_field(0, 6, default, "LK pyramid levels (HandVu: 3)")


def lk_max_error(default: float = 50.0) -> Any:
    return rng_field(1.0, 255.0, default, "cv2 mean abs. patch error limit (HandVu: 50)")


# The particles (MSEPF, Shan et al. 2007, details reconstructed: see tracker.msepf).


def n_particles(default: int = 100) -> Any:
    return rng_field(1, 100000, default, "particles (the HTFOA paper's MSEPF: 100)")


def mean_shift_iterations(default: int = 3) -> Any:
    return rng_field(0, 50, default, "mean-shift steps per particle (MSEPF)")


def position_noise(default: float = 0.15) -> Any:
    return rng_field(0.0, 5.0, default, "centre noise x (w + h) / 2 a frame (MSEPF)")


def velocity_noise(default: float = 0.05) -> Any:
    return rng_field(0.0, 5.0, default, "velocity noise x (w + h) / 2 a frame (MSEPF)")


def velocity_damping(default: float = 0.7) -> Any:
    return rng_field(0.0, 1.0, default, "share of the velocity kept per frame (MSEPF)")


def motion_floor(default: float = 0.5) -> Any:
    return rng_field(0.0, 1.0, default, "likelihood weight of still skin pixels (MSEPF)")


def motion_threshold(default: float = 12.0) -> Any:
    return rng_field(0.0, 255.0, default, "[DN] grey-level change that is motion (MSEPF)")


def likelihood_sharpness(default: float = 12.0) -> Any:
    return rng_field(0.0, 1000.0, default, "lambda of the weights exp(-lambda (1 - rho)) "
                     "(MSEPF)")


def lost_below(default: float = 0.08) -> Any:
    return rng_field(0.0, 1.0, default, "lost when the best window's mean likelihood is less "
                     "(MSEPF)")


def seed(default: int = 0) -> Any:
    return rng_field(0, 2**32 - 1, default, "seed of the tracker's random draws (relocations, "
                     "re-seeding, particle noise and resampling)")
