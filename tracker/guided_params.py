"""The guided flock's parameters (:mod:`tracker.guided`): one set for every suite and clip, each
value with the source or the argument for it."""

from __future__ import annotations

from dataclasses import dataclass

from tracker.params import check, check_at_most, rng_field


@dataclass(frozen=True)
class GuidedParams:
    """Defaults: HandVu's for the flock, MSEPF's for the particles, the rest argued here."""

    n_features: int = rng_field(4, 1000, 50, "features in the flock (HandVu)")
    min_features: int = rng_field(1, 1000, 15, "fewer LK survivors: the flock is re-seeded "
                                  "where the particles are (HandVu's loss limit)")
    xi_col: float = rng_field(0.0, 100.0, 3.0, "[px] collision distance (HandVu)")
    lk_win: int = rng_field(5, 101, 23, "[px] LK window side (HandVu)")
    lk_levels: int = rng_field(0, 6, 2, "LK pyramid levels: HandVu's 3 less one, as LK starts "
                               "at the displacement the output's velocity predicts and two "
                               "levels reach +/- 46 px beyond it (table1 3 seeds: 22,255 with "
                               "3 levels and the search at 2, 22,014 with 2 levels and the "
                               "search at 1.5; 0.2 ms less a frame)")
    lk_max_error: float = rng_field(1.0, 255.0, 50.0, "cv2 mean abs. patch error (HandVu)")
    link_factor: float = rng_field(0.01, 10.0, 0.15, "sub-flock link = this x (w + h): a "
                                   "finger's width, so a hand stays one group")
    keep_factor: float = rng_field(0.0, 10.0, 0.25, "groups whose centre lies further than this "
                                   "x (w + h) from the hand group's are re-seeded (xi_nby)")
    gate_factor: float = rng_field(0.01, 10.0, 0.5, "prediction gate = this x (w + h): a hand "
                                   "moves less than its size between frames")
    n_particles: int = rng_field(1, 100000, 64, "particles of the likelihood layer")
    mean_shift_iterations: int = rng_field(0, 50, 3, "mean-shift steps per particle (MSEPF)")
    position_noise: float = rng_field(0.0, 5.0, 0.15, "centre noise x (w + h) / 2 (MSEPF)")
    velocity_noise: float = rng_field(0.0, 5.0, 0.05, "velocity noise x (w + h) / 2 (MSEPF)")
    velocity_damping: float = rng_field(0.0, 1.0, 0.7, "velocity kept per frame (MSEPF)")
    motion_floor: float = rng_field(0.0, 1.0, 0.5, "weight of still skin pixels (MSEPF)")
    motion_threshold: float = rng_field(0.0, 255.0, 12.0, "grey change that is motion (MSEPF)")
    motion_spread: float = rng_field(0.0, 50.0, 4.0, "[px] grey changes spread this far (a "
                                     "dilation): a moving hand differs from the last frame "
                                     "near its edges and texture; MSEPF's 5 x 5 square, on the "
                                     "half-resolution map this flock was first set on")
    likelihood_sharpness: float = rng_field(0.0, 1000.0, 12.0, "lambda of the weights (MSEPF)")
    map_cells: int = rng_field(4, 1000, 60, "the likelihood map takes every s-th pixel, s "
                               "chosen so the hand box's shorter side spans at least this "
                               "many: a finger is then 6-8 map px wide; table1's 120-160 px "
                               "hands every 2nd pixel (MSEPF's half resolution); every 3rd "
                               "(40) lost fast hands: table1 3 seeds 21,637 against 22,255, "
                               "both with the search at 2 and 3 LK levels")
    search_factor: float = rng_field(1.0, 10.0, 1.0, "likelihood map covers the prediction "
                                     "+/- this x the box, and every particle's window: a hand "
                                     "moves less than its size a frame (the gate), and skin "
                                     "further out only gives the particles a face or a wall "
                                     "to drift to (table1 3 seeds: 22,561 at 1, 22,110 at "
                                     "1.25, 22,014 at 1.5; 2: 0.5 ms more a frame)")
    flock_margin: float = rng_field(0.0, 1.0, 1.0, "the particles lead where their window's "
                                    "mean L beats the flock's by this; 1: only when the flock "
                                    "is stuck or lost (a second, moving hand beside a still "
                                    "tracked one has the likelier window)")
    stuck_margin: float = rng_field(0.0, 1.0, 0.02, "... and by this when the flock is stuck")
    fast_factor: float = rng_field(0.0, 10.0, 0.25, "a flock is stuck when it moves less than "
                                   "a quarter of the output's velocity, and that is more than "
                                   "this x (w + h) / 2 a frame")
    velocity_smoothing: float = rng_field(0.0, 0.99, 0.5, "share of the old velocity kept "
                                          "when the output moves")
    lost_below: float = rng_field(0.0, 1.0, 0.08, "lost when the best window's mean L is "
                                  "less (MSEPF)")
    blob_threshold: float = rng_field(0.0, 1.0, 0.25, "re-detection: skin blobs where L is "
                                      "above this (half a still skin pixel's)")
    found_above: float = rng_field(0.0, 1.0, 0.15, "re-detection: a blob this likely is taken")
    near_frames: int = rng_field(0, 10000, 15, "re-detection searches near the last position "
                                 "this many frames (half a second) before the whole frame")
    recentre: int = rng_field(0, 20, 1, "mean-shift steps of the flock's output on L in a "
                              "hand-sized window: from where features are densest (the "
                              "fingers, the palm's edge) toward the skin's centroid; one step "
                              "(table1: precision at 20 px 0.45 -> 0.62; three pull it onto "
                              "a bare forearm)")
    enter_factor: float = rng_field(0.0, 10.0, 0.2, "after the hand left the frame, a moving "
                                    "skin blob at the edge is it coming back once it is this "
                                    "x (w + h) / 2 further in than it was (webcam_seated: the "
                                    "hand came 22 px in between two frames, 0.25 x; the arm "
                                    "settling at the edge 5 px, 0.06 x)")
    exit_share: float = rng_field(0.0, 1.0, 0.25, "a window cut by the frame's edge with less "
                                  "than this share of the start's skin: the hand is going out "
                                  "(a fist in an open hand's box, half out, still holds more)")
    learn_every: int = rng_field(1, 10000, 5, "[frames] colour update interval")
    learn_rate: float = rng_field(0.0, 1.0, 0.1, "weight of the new colour model in a blend")
    seed: int = rng_field(0, 2**32 - 1, 0, "seed of the particles and re-seeding")

    def __post_init__(self) -> None:
        check(self)
        check_at_most(self, "min_features", "n_features")
