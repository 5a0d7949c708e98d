"""The guided flock's parameters (:mod:`tracker.guided`): one set for every suite and clip, each
value with the source or the argument for it."""

from __future__ import annotations

from dataclasses import dataclass

from tracker import shared_fields as sf
from tracker.params import check, check_at_most, rng_field


@dataclass(frozen=True)
class GuidedParams:
    """Defaults: HandVu's for the flock, MSEPF's for the particles, the rest argued here."""

    n_features: int = sf.n_features()
    min_features: int = sf.min_features()
    xi_col: float = sf.xi_col()
    lk_win: int = sf.lk_win()
    # One level less than HandVu: LK starts at the displacement the output's velocity predicts,
    # and two levels reach +/- 46 px beyond it (docs/tuning.md).
    lk_levels: int = sf.lk_levels(2)
    lk_max_error: float = sf.lk_max_error()
    link_factor: float = rng_field(0.01, 10.0, 0.15, "sub-flock link = this x (w + h): a "
                                   "finger's width, so a hand stays one group")
    keep_factor: float = rng_field(0.0, 10.0, 0.25, "groups whose centre lies further than this "
                                   "x (w + h) from the hand group's are re-seeded (xi_nby)")
    gate_factor: float = rng_field(0.01, 10.0, 0.5, "prediction gate = this x (w + h): a hand "
                                   "moves less than its size between frames")
    n_particles: int = sf.n_particles(64)
    mean_shift_iterations: int = sf.mean_shift_iterations()
    position_noise: float = sf.position_noise()
    velocity_noise: float = sf.velocity_noise()
    velocity_damping: float = sf.velocity_damping()
    motion_floor: float = sf.motion_floor()
    motion_threshold: float = sf.motion_threshold()
    motion_spread: float = rng_field(0.0, 50.0, 4.0, "[px] grey changes spread this far (a "
                                     "dilation): a moving hand differs from the last frame "
                                     "near its edges and texture (MSEPF's 5 x 5 square on a "
                                     "half-resolution map)")
    likelihood_sharpness: float = sf.likelihood_sharpness()
    map_cells: int = rng_field(4, 1000, 60, "the likelihood map takes every s-th pixel, s "
                               "chosen so the hand box's shorter side spans at least this "
                               "many: a finger is then 6-8 map px wide, and table1's "
                               "120-160 px hands get every 2nd pixel (MSEPF's half "
                               "resolution); docs/tuning.md")
    search_factor: float = rng_field(1.0, 10.0, 1.0, "likelihood map covers the prediction "
                                     "+/- this x the box, and every particle's window: a hand "
                                     "moves less than its size a frame (the gate), and skin "
                                     "further out only gives the particles a face or a wall "
                                     "to drift to (docs/tuning.md)")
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
    lost_below: float = sf.lost_below()
    blob_threshold: float = rng_field(0.0, 1.0, 0.25, "re-detection: skin blobs where L is "
                                      "above this (half a still skin pixel's)")
    found_above: float = rng_field(0.0, 1.0, 0.15, "re-detection: a blob this likely is taken")
    near_frames: int = rng_field(0, 10000, 15, "re-detection searches near the last position "
                                 "this many frames (half a second) before the whole frame")
    recentre: int = rng_field(0, 20, 1, "mean-shift steps of the flock's output on L in a "
                              "hand-sized window: from where features are densest (the "
                              "fingers, the palm's edge) toward the skin's centroid; more "
                              "steps pull it onto a bare forearm (docs/tuning.md)")
    enter_factor: float = rng_field(0.0, 10.0, 0.2, "after the hand left the frame, a moving "
                                    "skin blob at the edge is it coming back once it is this "
                                    "x (w + h) / 2 further in than it was: between a hand "
                                    "coming in and an arm settling at the edge "
                                    "(docs/tuning.md)")
    exit_share: float = rng_field(0.0, 1.0, 0.25, "a window cut by the frame's edge with less "
                                  "than this share of the start's skin: the hand is going out "
                                  "(a fist in an open hand's box, half out, still holds more)")
    face_every: int = rng_field(1, 10000, 30, "[frames] the face is searched this often (a "
                                "second at 30 fps), around the last face: a face moves little "
                                "in a second, and a search costs 4 ms (tracker.face)")
    face_whole_every: int = rng_field(1, 100000, 30, "[frames] while no face is known, the "
                                      "whole frame is searched this often: 40 ms a search, "
                                      "1.3 ms a frame on a clip without a face; the cascade "
                                      "misses faces in some frames, so a rarer search leaves "
                                      "a face unknown for long (docs/tuning.md)")
    face_hold: int = rng_field(0, 1000, 3, "searches a face the cascade misses is held for: "
                               "a hand over the face hides it from the cascade for a few "
                               "seconds at most")
    face_grow: float = rng_field(0.0, 2.0, 0.0, "the face is the cascade's box grown by this x "
                                 "its size each side; 0: the box itself, brows to mouth, where "
                                 "skin is the face for certain. Chin and neck are where hands "
                                 "sign: grown by 0.15 or 0.3, the shared two-hand clips lose "
                                 "the hand there (docs/tuning.md)")
    face_floor: float = rng_field(0.0, 1.0, 0.0, "likelihood weight of still skin on the face, "
                                  "for the particles and re-detection (motion_floor elsewhere): "
                                  "a face is an obstacle, not a hand; a hand over it moves")
    learn_every: int = rng_field(1, 10000, 5, "[frames] colour update interval")
    learn_rate: float = rng_field(0.0, 1.0, 0.1, "weight of the new colour model in a blend")
    seed: int = sf.seed()

    def __post_init__(self) -> None:
        check(self)
        check_at_most(self, "min_features", "n_features")
