"""A twin: the scenario that replays a real clip in the simulator, made from measurements of the
clip only (never from how trackers fare on it), drawn with the simulator's own pixels.

From the clip's truth and landmarks (:mod:`~handsim.eval.twin.fit`): the wrist's path, the
palm's direction and the finger curls frame by frame (``motion.kind = "replay"``), the hand's
length in the picture (``scene.hand_length_px``); from its frames: the face's box (the drawn
head goes where the face finder found the real one; none found, none drawn), the skin colour,
the shirt's, and, merged in, the light, noise and blur
(:func:`handsim.eval.twin.photometry.photometry`). Given hand-free frames, they are written
beside the twin as its plate; no frame holding the hand ever is.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from handsim.errors import HandsimError
from handsim.eval.twin import fit, other, surroundings
from handsim.eval.twin.clip import RealClip
from handsim.eval.twin.writer import rounded
from handsim.io.plate import FACE_EVERY_S, _skin_pixels, shirt_colour
from handsim.world.chromaticity import REGION_TINT, skin_locus_mask
from handsim.world.posture import curl_vector
from handsim.world.rig import Rig
from handsim.world.scenario import load_people
from handsim.world.settings import ROLL_LIMIT_DEG
from tracker.face import FaceCascade

#: Every twin replays with this seed (the clip's randomness is its own: only the room's
#: texture, noise and the like are drawn).
TWIN_SEED = 0
#: The simulator's hand is measured at these curls (0 open .. 1 fist) to invert its map.
CURL_LEVELS = np.linspace(0.0, 1.0, 11)
#: The hand's skin is sampled on at most this many frames spread over the clip; fewer skin
#: pixels than MIN_SKIN_PIXELS on them: not measured.
SKIN_FRAMES, MIN_SKIN_PIXELS = 24, 200
#: Pixels this bright or dark in any channel are clipped or black, not skin [DN].
CLIPPED_DN, BLACK_DN = 250, 5
#: A hand's skin seen palm-on or back-on: the mean of the two regions' tints on the base tone.
HAND_TINT = (np.asarray(REGION_TINT["palm"]) + np.asarray(REGION_TINT["back"])) / 2
#: The rig is posed at this frame rate [fps] (a posture set at once does not depend on it).
RIG_FPS = 30.0
#: ``scene.hand_length_px``'s bounds [px] (SceneConfig).
HAND_PX_BOUNDS = (20.0, 2000.0)


@dataclass(frozen=True)
class Twin:
    """A twin of clip ``name``: its ``scenario`` (a mapping
    :func:`~handsim.world.scenario.parse_scenario` loads) and ``notes``: what it could not
    measure, one line each."""

    name: str
    scenario: dict
    notes: tuple[str, ...]


@dataclass(frozen=True)
class SimulatedHand:
    """The simulator's own hand measured as a real one is (:func:`simulated_hand`):
    ``shapes`` (L, 21, 2) its keypoints posed at each of the curls ``levels`` (L,) (wrist at
    0, palm along +x, y up, hand length 1), their ``measures`` (L, 5)
    (:func:`~handsim.eval.twin.fit.finger_measures`), and the open hand's length and its
    knuckles' span (:func:`~handsim.eval.twin.fit.palm_span`) per palm length."""

    levels: np.ndarray
    shapes: np.ndarray
    measures: np.ndarray
    hand_per_palm: float
    span_per_palm: float


def simulated_hand() -> SimulatedHand:
    """Measure the rig's keypoints, posed at each of CURL_LEVELS (all five fingers alike), with
    the functions that measure the real clip's landmarks, so the fit inverts the simulator's
    own map. The measures are ratios within the hand, so the rig's plane (metres) serves as
    well as the picture."""
    length, kps = 1.0, []
    for c in CURL_LEVELS:
        rig = Rig(length, np.array([-1.0, 0.0]), np.zeros(2), 0.0, fps=RIG_FPS)
        rig.set_posture_now(curl_vector([c] * 5))
        kps.append(rig.pose().keypoints())
    kp = np.array(kps) - np.array(kps)[:, :1]
    _, _, palm = fit.palm_axes(kp[:1])
    return SimulatedHand(CURL_LEVELS.copy(), kp, fit.finger_measures(kp),
                         length / float(palm[0]), float(fit.palm_span(kp[:1])[0] / palm[0]))


def make_twin(clip: RealClip, plate_frames: tuple[int, int] | None = None,
              plate_dir: Path | None = None, hand: SimulatedHand | None = None) -> Twin:
    """The twin of ``clip``. With ``plate_frames`` (first, last; 0-based, both included), those
    frames, which the truth must show without the hand, are written as PNGs into ``plate_dir``
    (a new folder) and become the twin's plate (``scene.plate``, the folder's path).
    ``hand``: the simulator's hand (:func:`simulated_hand`), measured here when not given."""
    from handsim.eval.twin.photometry import photometry

    hand = hand or simulated_hand()
    if not np.any(clip.visible > 0):
        raise HandsimError(f"the truth of {clip.name} shows the hand in none of its "
                           f"{len(clip)} frames: nothing to replay")
    if plate_frames is not None:
        check_plate_frames(clip, plate_frames)
    notes: list[str] = []
    scene = _geometry(clip, hand, notes)
    two = other.other_hand(clip, hand, scene["hand_length_px"], notes)
    if two is not None:
        scene.update(two.scene)
    motion = _motion(clip, hand, notes, left=two is not None and two.scene["target"] == "left")
    face = _face(clip)
    if face is None:
        notes.append(f"no face found in {clip.name}: the twin draws none")
        scene["face"] = False
    else:
        scene["face_box"] = [max(float(v), 0.0) for v in face]
    tables, more = photometry(clip, face)
    seen = hand_skin(clip)
    person = _person(clip, face, tables.get("person", {}).get("skin_rgb"), seen, notes)
    sleeve = surroundings.sleeve_length(clip.frames, clip.landmarks)
    scene.update(surroundings.backdrop(
        clip.frames, clip.box, face,
        None if seen is None else np.divide(person["skin_rgb"], np.maximum(seen, 1.0))))
    if plate_frames is not None:
        if face is None:
            raise HandsimError(f"--plate-frames: no face found in {clip.name}, and a plate needs "
                               "its user's face; leave --plate-frames out to draw the room")
        scene["plate"] = str(write_plate(clip, plate_frames, plate_dir))
    ours = {"frames": len(clip), "seed": TWIN_SEED, "person": person,
            **({} if sleeve is None else {"sleeve_length": sleeve}),
            "camera": {"fps": float(clip.fps)}, "scene": scene, "motion": motion,
            **({} if two is None else {"other_motion": two.motion})}
    if plate_frames is None:  # one round on the twin itself: its own room, skin, noise, shutter
        tables, more = photometry(clip, face, twin=ours)
        if "person" in tables:
            person["skin_rgb"] = tables["person"]["skin_rgb"]
    notes += list(more)
    return Twin(clip.name, rounded(_merged(tables, ours)), tuple(notes))


def _merged(theirs: dict, ours: dict) -> dict:
    """``ours`` over ``theirs``, table by table (the geometry wins over the photometry)."""
    out = {k: dict(v) if isinstance(v, dict) else v for k, v in theirs.items()}
    for key, value in ours.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = {**out[key], **value}
        else:
            out[key] = value
    return {k: out[k] for k in sorted(out, key=lambda k: k in ("motion", "other_motion"))}


def _motion(clip: RealClip, hand: SimulatedHand, notes: list[str], left: bool = False) -> dict:
    """The replayed motion: the wrist's path, and with landmarks the fingers' curls and the
    direction that best lays the simulator's hand (a ``left`` one: mirrored) over the real
    one."""
    lm = clip.landmarks
    motion = {"kind": "replay", "path": fit.wrist_path(lm, clip.centroid, clip.box).tolist()}
    if lm is None or not np.isfinite(lm).all((1, 2)).any():
        notes.append(f"no landmarks for {clip.name}: the twin's hand is held open and upright, "
                     "its wrist at the bottom of the truth box")
        return motion
    curl = fit.curls(fit.finger_measures(lm), hand.levels, hand.measures)
    roll = other.roll_deg(lm, curl, hand, left)
    motion["roll_deg"] = np.clip(roll, -ROLL_LIMIT_DEG, ROLL_LIMIT_DEG).tolist()
    motion["curl"] = curl.tolist()
    return motion


def _geometry(clip: RealClip, hand: SimulatedHand, notes: list[str]) -> dict:
    """The hand's size in the picture: from the landmarks' palms, else from the truth boxes
    (an open, raised hand's box is as high as the hand is long)."""
    length = None if clip.landmarks is None else fit.hand_length_px(
        clip.landmarks, hand.hand_per_palm, hand.span_per_palm)
    if length is None:
        seen = clip.visible > 0
        length = float(np.median(np.max(clip.box[seen, 2:], axis=1)))
    return {"hand_length_px": float(np.clip(length, *HAND_PX_BOUNDS))}


def _face(clip: RealClip) -> np.ndarray | None:
    """The face's box over the clip (:func:`~handsim.eval.twin.fit.face_box`), searched every
    FACE_EVERY_S as a plate's is, each search near the last face found."""
    cascade = FaceCascade()
    every = max(int(round(FACE_EVERY_S * clip.fps)), 1)
    searched = np.arange(0, len(clip), every)
    found = np.full((len(searched), 4), np.nan)
    last = None
    for i, k in enumerate(searched):
        box = cascade.find(clip.frames[k], near=last)
        if box is not None:
            found[i] = last = box
    return fit.face_box(found, clip.box[searched], clip.fps / every)


def _person(clip: RealClip, face: np.ndarray | None, skin, seen, notes: list[str]) -> dict:
    """The person table: the shipped person nearest in skin colour, with the clip's ``skin``
    (the photometry's, measured under the clip's light; else ``seen``, the hand's as the camera
    shows it (:func:`hand_skin`), or the face's) and, where a face was found, the shirt below
    it."""
    if skin is None:
        skin = seen
    if skin is None and face is not None:
        px = np.concatenate([_skin_pixels(f, face) for f in _spread(clip.frames)])
        skin = np.median(px, 0) / np.asarray(REGION_TINT["face"]) if len(px) else None
    people = load_people()
    if skin is None:
        notes.append(f"no skin measured in {clip.name}: the twin's person keeps "
                     f"{next(iter(people))}'s")
        nearest = next(iter(people.values()))
    else:
        nearest = min(people.values(), key=lambda p: float(np.hypot.reduce(
            np.subtract(p.skin_rgb, skin))))
    table = {k: (list(v) if isinstance(v, tuple) else v)
             for k, v in vars(nearest).items() if k != "name"}
    if skin is not None:
        table["skin_rgb"] = list(fit.onto_skin_locus(skin))
    if face is not None:
        shirts = [shirt_colour(f, face) for f in _spread(clip.frames)]
        table["shirt_rgb"] = [int(round(v)) for v in np.median(shirts, 0)]
    return table


def _spread(items, count: int = SKIN_FRAMES) -> list:
    """At most ``count`` of ``items`` evenly spread."""
    idx = np.unique(np.linspace(0, len(items) - 1, min(count, len(items))).round().astype(int))
    return [items[i] for i in idx]


def hand_skin(clip: RealClip) -> np.ndarray | None:
    """The hand's base skin colour (3,) under the clip's light: the median of the pixels inside
    the landmarks' hull that lie on the skin locus (neither clipped nor black), on up to
    SKIN_FRAMES frames, over the hand's tint; None without landmarks or skin pixels."""
    if clip.landmarks is None:
        return None
    found = np.flatnonzero(np.isfinite(clip.landmarks).all((1, 2)))
    px = []
    for k in _spread(found):
        mask = np.zeros(clip.frames[k].shape[:2], np.uint8)
        hull = cv2.convexHull(np.round(clip.landmarks[k]).astype(np.int32))
        cv2.fillConvexPoly(mask, hull, 1)
        p = clip.frames[k][mask.astype(bool)].astype(np.float64)
        px.append(p[skin_locus_mask(p) & (p.max(1) < CLIPPED_DN) & (p.min(1) > BLACK_DN)])
    px = np.concatenate(px) if px else np.zeros((0, 3))
    return np.median(px, 0) / HAND_TINT if len(px) >= MIN_SKIN_PIXELS else None


def check_plate_frames(clip: RealClip, frames: tuple[int, int]) -> None:
    """Refuse ``frames`` (first, last; both included) as a plate unless they lie in the clip
    and its truth shows no hand in any of them."""
    first, last = frames
    if last >= len(clip):
        raise HandsimError(f"--plate-frames {first}:{last}: {clip.name} has {len(clip)} frames "
                           f"(last index {len(clip) - 1})")
    holding = np.flatnonzero(clip.visible[first:last + 1] > 0)
    if len(holding):
        raise HandsimError(f"frames {first}:{last} of {clip.name} hold the hand (frame "
                           f"{first + int(holding[0])}): name hand-free frames")


def write_plate(clip: RealClip, frames: tuple[int, int], folder: Path | None) -> Path:
    """Write the clip's fitted ``frames`` (first, last; both included), checked to be
    hand-free (:func:`check_plate_frames`), as PNGs into the new or empty ``folder``, renamed
    into place when complete."""
    from handsim.eval.formats.outputs import atomic, empty_folder

    check_plate_frames(clip, frames)
    if folder is None:
        raise HandsimError("plate frames need a folder to be written to (plate_dir)")
    folder = empty_folder("the plate folder", folder)
    if folder.exists():
        folder.rmdir()  # empty: the complete folder is renamed into its place
    with atomic(folder) as tmp:
        tmp.mkdir()
        for k in range(frames[0], frames[1] + 1):
            name = tmp / f"{k:06d}.png"
            if not cv2.imwrite(str(name), cv2.cvtColor(clip.frames[k], cv2.COLOR_RGB2BGR)):
                raise HandsimError(f"cannot write the plate frame {name}")
    return folder
