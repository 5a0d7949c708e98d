"""Plates: a real clip of a person with no hand in view, as the still part of every frame.

A plate (``[scene] plate``: a video file or a folder of images) replaces the drawn office,
people, skin object and clutter; the simulated arm and hand are drawn over it with exact truth.
Each plate frame is fitted to 640x480 (:func:`~handsim.io.video.fit_frame`). The face is found
by scikit-image's LBP cascade (:mod:`~tracker.face`) on every few frames and smoothed
(:func:`handsim.world.plate_track.smooth_faces`), or given as ``scene.face_box``. From the
plate, measured once, the hand takes what makes it belong there:

- its skin: the face's own skin (pixels on the skin locus in the inner face box), as the face
  tint (:data:`handsim.world.chromaticity.REGION_TINT`) relates a face to the hand beside it;
- exposure and white balance per frame: the face's colour in that frame over its median;
- its sleeves: the shirt's colour below the face;
- its noise: the plate's temporal noise at mid grey in still, flat blocks
  (:mod:`~handsim.io.frame_stats`);
- the light's direction: the left-right brightness change across the face's skin.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from handsim.errors import ScenarioError
from handsim.io.frame_stats import temporal_noise
from handsim.io.video import read_plate
from handsim.world.chromaticity import REGION_TINT, skin_locus_mask
from handsim.world.plate_track import PlateTrack, smooth_faces
from handsim.world.settings import SceneConfig
from tracker.face import FaceCascade

#: The face is searched every this many seconds of plate (0.08-0.12 s a search), smoothed
#: between.
FACE_EVERY_S = 0.2
#: The skin sample: the face box's inner part, as fractions of its width and height (cheeks,
#: nose and mouth; below the eyes and brows, inside the jaw).
SKIN_BOX = (0.25, 0.75, 0.45, 0.85)
#: The shirt sample below the face, in face boxes: across, and down from the box's top.
SHIRT_BOX = (0.1, 0.9, 1.6, 2.2)
#: The hand follows the plate's exposure within this factor of its median.
GAIN_LIMITS = (0.5, 2.0)
#: Light direction from the face: a left-right brightness change of this share of the mean
#: puts the light this far from overhead; skin darker than DARK_DN is hair or shadow.
SIDE_LIGHT_CHANGE, SIDE_LIGHT_DEG, DARK_DN = 0.3, 45.0, 40
#: The plate's noise is read from this many pairs of consecutive frames at most (0.006 s a
#: pair; a 10 s plate has 299).
NOISE_PAIRS = 30
#: Fewer skin pixels than this in the face box: no skin measured (the scenario's is kept).
MIN_SKIN_PIXELS = 50


@dataclass(frozen=True)
class Plate:
    """A plate fitted to 640x480, its face track and what the hand takes from it."""

    source: str
    frames: tuple[np.ndarray, ...]  # (480, 640, 3) uint8 RGB each
    track: PlateTrack
    skin_rgb: np.ndarray | None  # (3,) the face's skin as this camera shows it; None: not found
    shirt_rgb: np.ndarray  # (3,) the clothes below the face, for the sleeves
    gains: np.ndarray  # (N, 3) the face's colour in each frame over its median
    noise_sigma: float | None  # [DN] at mid grey; None: too few still, flat blocks


def load_plate(scene: SceneConfig) -> Plate:
    """Read and measure the plate a scenario's ``scene`` names."""
    frames, fps = read_plate(scene.plate, scene.plate_frames)
    return measure_plate(frames, fps, scene, scene.plate)


def measure_plate(frames: list[np.ndarray], fps: float, scene: SceneConfig,
                  source: str) -> Plate:
    """A :class:`Plate` of fitted ``frames``: the face found (or ``scene.face_box``) and the
    hand's skin, exposure, noise and light measured from them."""
    faces = _faces(frames, fps, scene.face_box, source)
    colours = np.array([_skin_mean(f, box) for f, box in zip(frames, faces, strict=True)])
    seen = np.isfinite(colours).all(1)
    skin = np.median(colours[seen], axis=0) if seen.any() else None
    gains = np.ones((len(frames), 3))
    if skin is not None:
        filled = np.where(seen[:, None], colours, skin)
        gains = np.clip(filled / np.maximum(skin, 1e-6), *GAIN_LIMITS)
    mid = len(frames) // 2
    light = scene.plate_light_deg
    if light is None:
        light = light_azimuth(frames[mid], faces[mid])
    return Plate(source, tuple(frames), PlateTrack(faces, fps, float(light)),
                 None if skin is None else skin / np.asarray(REGION_TINT["face"]),
                 shirt_colour(frames[mid], faces[mid]), gains, plate_noise(frames))


def _faces(frames, fps, given, source) -> np.ndarray:
    if given is not None:
        return np.tile(np.asarray(given, float), (len(frames), 1))
    cascade = FaceCascade()
    every = max(int(round(FACE_EVERY_S * fps)), 1)
    boxes = np.full((len(frames), 4), np.nan)
    last = None
    for k in range(0, len(frames), every):
        found = cascade.find(frames[k], near=last)
        if found is not None:
            boxes[k] = last = found
    if not np.isfinite(boxes).any():
        raise ScenarioError(f"plate {source!r}: no face found in its {len(frames)} frames; give "
                            "scene.face_box = [x, y, w, h] (px in the plate fitted to 640x480)")
    return smooth_faces(boxes, fps / every)


def _box_part(shape: tuple[int, ...], box: np.ndarray, part: tuple[float, float, float, float]
              ) -> tuple[int, int, int, int]:
    """(x0, x1, y0, y1), clipped to the frame, of ``part`` (x0, x1, y0, y1 as fractions of
    the box's width and height, from its top-left corner) of ``box`` (x, y, w, h)."""
    x, y, w, h = box
    fx0, fx1, fy0, fy1 = part
    x0, x1 = int(max(x + fx0 * w, 0)), int(min(x + fx1 * w, shape[1]))
    y0, y1 = int(max(y + fy0 * h, 0)), int(min(y + fy1 * h, shape[0]))
    return x0, max(x1, x0), y0, max(y1, y0)


def _skin_pixels(frame: np.ndarray, box: np.ndarray) -> np.ndarray:
    """(K, 3) float pixels of the inner face box whose chromaticity is on the skin locus."""
    x0, x1, y0, y1 = _box_part(frame.shape, box, SKIN_BOX)
    px = frame[y0:y1, x0:x1].reshape(-1, 3).astype(np.float64)
    return px[skin_locus_mask(px) & (px.max(1) < 250) & (px.min(1) > 5)]


def _skin_mean(frame: np.ndarray, box: np.ndarray) -> np.ndarray:
    px = _skin_pixels(frame, box)
    return px.mean(0) if len(px) >= MIN_SKIN_PIXELS else np.full(3, np.nan)


def shirt_colour(frame: np.ndarray, box: np.ndarray) -> np.ndarray:
    """The median colour of the chest below the face (SHIRT_BOX), or of the frame's bottom
    strip if the chest is out of view."""
    x0, x1, y0, y1 = _box_part(frame.shape, box, SHIRT_BOX)
    if x1 - x0 < 4 or y1 - y0 < 4:
        x0, x1, _, _ = _box_part(frame.shape, box, (0.0, 1.0, 0.0, 1.0))
        y0, y1 = frame.shape[0] - 8, frame.shape[0]
    return np.median(frame[y0:y1, x0:x1].reshape(-1, 3), axis=0)


def light_azimuth(frame: np.ndarray, box: np.ndarray) -> float:
    """Where the key light comes from [deg, counter-clockwise from +x, 90 above].

    A face is left-right symmetric but not top-bottom (brows, eyes, beard), so only its
    left-right brightening is read: a plane fitted to its skin's luminance. A change of
    SIDE_LIGHT_CHANGE of the mean across the face puts the light SIDE_LIGHT_DEG from
    overhead, toward the brighter side; rooms are lit from above.
    """
    w, h = box[2], box[3]
    x0, x1, y0, y1 = _box_part(frame.shape, box, (0.0, 1.0, 0.0, 1.0))
    patch = frame[y0:y1, x0:x1]
    grey = cv2.cvtColor(np.ascontiguousarray(patch), cv2.COLOR_RGB2GRAY).astype(np.float64)
    skin = skin_locus_mask(patch) & (grey > DARK_DN)
    yy, xx = np.nonzero(skin)
    if len(xx) < MIN_SKIN_PIXELS:
        return 90.0
    a = np.stack([np.ones(len(xx)), xx / max(w, 1), yy / max(h, 1)], 1)
    _, gx, _ = np.linalg.lstsq(a, grey[yy, xx], rcond=None)[0]
    side = np.clip(gx / max(grey[yy, xx].mean(), 1.0) / SIDE_LIGHT_CHANGE, -1.0, 1.0)
    return float(90.0 - SIDE_LIGHT_DEG * side)


def plate_noise(frames: list[np.ndarray]) -> float | None:
    """The plate's temporal noise at mid grey [DN]: the median over up to NOISE_PAIRS pairs of
    consecutive frames spread over the plate (:func:`~handsim.io.frame_stats.temporal_noise`);
    None with too few frames or still blocks."""
    starts = np.unique(np.linspace(0, len(frames) - 2, NOISE_PAIRS).round().astype(int)) \
        if len(frames) > 1 else []
    grey = lambda k: cv2.cvtColor(frames[k], cv2.COLOR_RGB2GRAY)  # noqa: E731
    pairs = (temporal_noise(grey(k), grey(k + 1)).get("mid") for k in starts)
    mids = [m for m in pairs if m is not None]
    return float(np.median(mids)) if mids else None
