"""The simulator's picture as the photometric keys make it: what
:mod:`~handsim.eval.twin.photometry` inverts to turn a clip's measures into scenario keys.

Each table was measured on the simulator with the functions that measure a real clip
(:mod:`~handsim.eval.twin.picture`), with automatic exposure off, no drift and no noise unless
the table is about them, on seeds 0-3 with people wei, mei, jun and lin (the medians over
them): the room with the user's hand held low at the side, the hand before the body for its
colour and noise, a hand waving for the smear. ``test_calibration_is_the_simulators`` in
tests/handsim/eval/twin/test_photometry.py measures them again and fails when the simulator
has moved them (``pytest tests/handsim/eval/twin/test_photometry.py -m slow -s -k
calibration`` prints them as stored here). :func:`drawn_room` measures a twin's own room.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from handsim.eval.twin import picture as pic
from handsim.world.chromaticity import WHITE_POINT_K
from handsim.world.exposure import white_balance
from handsim.world.settings import CameraConfig, Lighting, SceneConfig

#: (gain, scene grey over its grey at gain 1): the drawn room's brightness away from hand and
#: person at each light gain, clipping as it brightens.
GAIN_SHAPE = ((0.1, 0.0994), (0.25, 0.2491), (0.5, 0.4991), (0.75, 0.7501), (1.0, 1.0),
              (1.25, 1.2152), (1.5, 1.3265), (2.0, 1.4946))
#: The hand's skin colour (:func:`~handsim.eval.twin.picture.hand_rgb`) over its person's
#: skin_rgb under neutral light: what shading and the palm's and back's tints make of it.
HAND_TRANSFER = (1.029, 1.016, 1.005)
#: noise_mid [DN] at each noise_sigma (NOISE_SIGMAS) at each JPEG quality (0: none). The
#: sensor's noise is drawn in steps of 1/8 DN of sigma (handsim.render.sensor.SIGMA_ONE) and
#: rounds away under about 1.5 steps; blocks noisier than the meter's NOISE_MAX_DN give no
#: reading, so the last one is held.
NOISE_SIGMAS = (0.0, 0.1, 0.18, 0.19, 0.3, 0.4, 0.55, 0.7, 1.0, 1.5, 2.0, 3.0, 5.0, 8.0)
NOISE_TABLE = {
    0: (0.0, 0.0, 0.153, 0.217, 0.342, 0.428, 0.636, 0.765, 1.019, 1.49, 1.952, 2.877, 4.168,
        4.168),
    50: (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.061, 1.346, 2.19, 3.644, 4.986),
    75: (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.586, 0.696, 0.875, 1.253, 1.686, 2.555, 3.916, 4.551),
    90: (0.0, 0.0, 0.0, 0.384, 0.459, 0.524, 0.667, 0.776, 0.996, 1.406, 1.836, 2.75, 4.263,
         4.263)}
#: (JPEG quality, blockiness (:func:`~handsim.eval.twin.picture.blockiness`)); below the last
#: one, no grid is seen.
BLOCK_TABLE = ((30, 1.743), (50, 1.513), (70, 1.356), (85, 1.2), (95, 1.071))
#: Smear width [px] (:func:`~handsim.eval.twin.picture.smear_width`) of a still hand, and its
#: growth per px of smear [px/px] (hands 120 and 200 px long waving at 0-16 px a frame).
SMEAR_BASE_PX, SMEAR_PER_PX = 1.657, 0.1847
#: (exposure, how much faster the smear widens with speed than at exposure 0, over that at 1):
#: the smear saturates as it nears a finger's width, so the rate grows less than in proportion
#: (a hand 240 px long waving at 0-13 px a frame).
SLOPE_SHAPE = ((0.0, 0.0), (0.2, 0.208), (0.35, 0.416), (0.5, 0.576), (0.7, 0.795),
               (0.85, 0.917), (1.0, 1.0))
#: (lighting.temperature_k [K], the room's cast: the log blue-red ratio of its near-grey pixels
#: over that at the white point): the white balance's, less where the warmest pixels clip;
#: above 6500 K the drawn room's near-grey pixels grow no bluer, so none is measured beyond.
CAST_TABLE = ((2500.0, -0.413), (3000.0, -0.28), (3500.0, -0.18), (4000.0, -0.125),
              (4800.0, -0.052), (5500.0, 0.0), (6500.0, 0.048))
#: (lighting.azimuth_deg, light_azimuth read on the drawn face [deg]).
AZIMUTH_TABLE = ((75.0, 47.2), (80.0, 60.4), (85.0, 78.7), (90.0, 97.8), (95.0, 116.4),
                 (100.0, 131.2))
#: (scene.clutter, corners per 1000 px away from hand and face); more clutter adds none.
CLUTTER_TABLE = ((0, 0.642), (2, 0.863), (4, 1.089), (6, 1.171), (12, 1.206))


@dataclass(frozen=True)
class Room:
    """The drawn room under neutral light (gain 1, the white point, automatic exposure off),
    away from hand and person: its mean ``grey`` [DN] and its near-grey pixels' mean ``rgb``
    (:func:`~handsim.eval.twin.picture.scene_colour`), what the light's level and colour are
    measured against."""

    grey: float
    rgb: tuple[float, float, float]


#: The calibration's room: the medians over its seeds and people.
DRAWN_ROOM = Room(144.4, (196.5, 203.5, 197.5))


_SECTIONS = {Lighting: "lighting", CameraConfig: "camera", SceneConfig: "scene"}


def bounded(cls: type, key: str, value: float, notes: list[str]) -> float:
    """``value`` clamped to the bounds of ``cls``'s field ``key``, with a note if it was."""
    lo, hi = next(f for f in dataclasses.fields(cls) if f.name == key).metadata["range"]
    if not lo <= value <= hi:
        notes.append(f"{_SECTIONS[cls]}.{key}: measured {value:.3g}, outside [{lo}, {hi}]; "
                     "clamped")
    return float(min(max(value, lo), hi))


def invert(value: float, xs, ys) -> float:
    """The x at which the rising table (xs, ys) reads ``value``, interpolated (the largest x of
    a flat run), held at its ends."""
    x = np.asarray(xs, np.float64)
    y = np.maximum.accumulate(np.asarray(ys, np.float64))
    last = np.r_[y[1:] > y[:-1], True]  # the last point of each run of equal readings
    return float(np.interp(value, y[last], x[last]))


def noise_row(quality: int) -> np.ndarray:
    """(NOISE_SIGMAS,) the noise_mid each noise_sigma reads at JPEG ``quality`` (0: none),
    interpolated between the tabulated qualities and, toward quality 100, no compression's."""
    if not quality:
        return np.asarray(NOISE_TABLE[0], np.float64)
    levels = sorted(k for k in NOISE_TABLE if k)
    rows = np.array([NOISE_TABLE[k] for k in levels] + [NOISE_TABLE[0]], np.float64)
    return np.array([np.interp(quality, [*levels, 100], rows[:, i]) for i in range(rows.shape[1])])


def white_gains(temperature_k) -> np.ndarray:
    """(N, 3) the simulator's white-balanced RGB gains of each light temperature [K]."""
    return white_balance(np.atleast_1d(np.asarray(temperature_k, np.float64)), 30.0,
                         CameraConfig(auto_exposure=False))


def drawn_room(scenario: dict) -> Room:
    """The drawn room of a twin's ``scenario`` mapping (its geometry, before the photometry is
    merged in) as the photometry's reference: its first frame under neutral light, measured
    as a clip's scene is, the person under ``scene.face_box`` left out. What the room draws
    does not depend on the light or the camera, so it is the twin's own (0.2-0.5 s)."""
    from handsim.env import HandTrackingEnv
    from handsim.world.scenario import parse_scenario

    light = {k: v for k, v in scenario.get("lighting", {}).items()
             if k in ("azimuth_deg", "shading")}
    data = {**scenario,
            "lighting": {**light, "gain": 1.0, "drift": 0.0, "temperature_k": WHITE_POINT_K},
            "camera": {**scenario.get("camera", {}), "auto_exposure": False, "noise_sigma": 0.0,
                       "jpeg_quality": 0}}
    env = HandTrackingEnv(parse_scenario(data, "the twin's room", "room"))
    frame, info = env.reset(seed=env.scenario.seed)
    kp = info["hand_keypoints"]
    box = np.r_[kp.min(0), np.ptp(kp, 0)] if info["hand_visible_fraction"] > 0 else None
    grey, rgb = pic.scene_colour(frame, box, scenario.get("scene", {}).get("face_box"))
    return Room(grey, tuple(rgb) if np.all(np.isfinite(rgb)) else DRAWN_ROOM.rgb)


def rendered(scenario: dict) -> tuple[list[np.ndarray], np.ndarray, np.ndarray, np.ndarray]:
    """(frames, boxes (N, 4), centroids (N, 2), visible (N,)) of a scenario mapping rendered as a
    real clip's truth is read: the bounds and the centre of the hand's 21 keypoints, NaN and 0
    where no hand pixel is in view."""
    from handsim.env import HandTrackingEnv
    from handsim.eval.formats.clip_writer import rollout
    from handsim.world.scenario import parse_scenario

    env = HandTrackingEnv(parse_scenario(scenario, "the twin", "twin"))
    frames, box, centroid, visible = [], [], [], []
    for _, obs, info in rollout(env, env.scenario.seed):
        kp, seen = info["hand_keypoints"], info["hand_visible_fraction"] > 0
        frames.append(obs)
        box.append(np.r_[kp.min(0), np.ptp(kp, 0)] if seen else np.full(4, np.nan))
        centroid.append(kp.mean(0) if seen else np.full(2, np.nan))
        visible.append(float(seen))
    return frames, np.array(box), np.array(centroid), np.array(visible)
