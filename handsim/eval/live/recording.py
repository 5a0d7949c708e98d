"""Recording a plate (``handtrack record-plate``) and checking that it is one.

A plate is ten seconds or so of the user at their desk with no hand in view. The frames are
written as lossless PNG, as the camera gave them, into a folder named ``.NAME.partial`` that is
renamed to ``NAME`` once complete. The check reads them back fitted to 640x480: a plate needs
one face (every FACE_EVERY-th frame is searched) and no moving hand-sized skin blob away from
the face (a hand in the plate would be an untracked second hand, with no truth).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from handsim.errors import HandsimError
from handsim.io.opencv_paths import opencv_name
from handsim.io.video import fit_frame
from handsim.world.chromaticity import skin_locus_mask
from tracker.face import FaceCascade

#: Every this many frames is searched for the face (near where it was), every CROWD_EVERY-th
#: of those over the whole frame for other faces. The cascade misses a face now and then
#: (glasses, a turned head): a plate needs it in at least FACE_SHARE of the frames searched.
#: It also sees a face in a door or a poster in a frame now and then: a second face counts
#: once two whole-frame searches in a row find it (the second made at the next frame searched).
FACE_EVERY, CROWD_EVERY, FACE_SHARE = 5, 4, 0.5
#: Motion: a pixel whose grey level changed by more than this [DN] since the last frame moved.
MOTION_DN = 18
#: A moving skin blob counts as a hand when its area is at least this share of the face box's
#: (a hand at the face's depth covers 40-60 % of it) and its centre lies outside the face box
#: widened by FACE_MARGIN of its size on each side.
HAND_AREA_OF_FACE, FACE_MARGIN = 0.25, 0.25
#: Skin darker than this [DN] is hair or shadow.
DARK_DN = 40


@dataclass(frozen=True)
class PlateCheck:
    """What a plate's check found; :meth:`warnings` says it in lines."""

    frames: int
    searched: int
    with_face: int
    with_faces: int  # whole-frame searches finding two faces or more, as the one before did
    hand_frames: list[int]  # frames where a hand-sized skin blob moves away from the face

    def warnings(self) -> list[str]:
        out = []
        if self.with_face < FACE_SHARE * self.searched:
            out.append(f"no face in {self.searched - self.with_face} of the {self.searched} "
                       "frames searched: sit facing the camera, in its light")
        if self.with_faces:
            out.append(f"two faces or more in {self.with_faces} frames searched: a plate "
                       "has one user")
        if self.hand_frames:
            shown = ", ".join(map(str, self.hand_frames[:5]))
            out.append(f"a hand-sized skin blob moves in {len(self.hand_frames)} frames "
                       f"(first: {shown}): record again with your hands out of view")
        return out


def record(frames: Iterable[np.ndarray], count: int, out: Path,
           progress: Callable[[int], None] | None = None) -> int:
    """Write up to ``count`` RGB ``frames`` to the new folder ``out`` as PNG; the number
    written. The folder appears only when complete (an interrupted one is left as
    ``.NAME.partial`` and replaced by the next recording)."""
    partial = out.with_name(f".{out.name}.partial")
    if partial.exists():
        for f in partial.iterdir():
            f.unlink()
    partial.mkdir(parents=True, exist_ok=True)
    n = 0
    for frame in frames:
        if n >= count:
            break
        path = partial / f"{n:06d}.png"
        bgr = cv2.cvtColor(frame, cv2.COLOR_RGB2BGR)
        if not cv2.imwrite(opencv_name("plate frame", path), bgr):
            raise HandsimError(f"cannot write {path}: is the disk full?")
        n += 1
        if progress:
            progress(1)
    if n == 0:
        partial.rmdir()
        raise HandsimError("the source gave no frame to record")
    partial.rename(out)
    return n


def read_back(folder: Path) -> Iterator[np.ndarray]:
    """The recorded frames, in order, as RGB."""
    for f in sorted(folder.glob("*.png")):
        bgr = cv2.imread(opencv_name("plate frame", f), cv2.IMREAD_COLOR)
        yield cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


def check(frames: Iterable[np.ndarray]) -> PlateCheck:
    """Faces and moving skin blobs in a plate's RGB ``frames`` (see the module docstring)."""
    cascade = FaceCascade()
    face = None
    searched = with_face = with_faces = 0
    seen_two = False  # the last whole-frame search found two faces: look again at the next
    hands: list[int] = []
    prev = None
    k = -1
    for k, raw in enumerate(frames):
        frame = fit_frame(raw)
        if k % FACE_EVERY == 0:
            found = cascade.find(frame, near=face)
            searched += 1
            with_face += found is not None
            face = found if found is not None else face
            if searched % CROWD_EVERY == 1 or seen_two:
                two = _separate(cascade.find_all(frame)) > 1
                with_faces += two and seen_two
                seen_two = two and not seen_two
        grey = cv2.cvtColor(frame, cv2.COLOR_RGB2GRAY)
        if prev is not None and face is not None and moving_hand(frame, grey, prev, face):
            hands.append(k)
        prev = grey
    return PlateCheck(k + 1, searched, with_face, with_faces, hands)


def _separate(boxes: np.ndarray) -> int:
    """How many of the boxes do not overlap a larger one (one face found at two sizes is one)."""
    order = np.argsort(-(boxes[:, 2] * boxes[:, 3]))
    kept: list[np.ndarray] = []
    for b in boxes[order]:
        c = b[:2] + b[2:] / 2
        if not any(np.all((c >= k[:2]) & (c <= k[:2] + k[2:])) for k in kept):
            kept.append(b)
    return len(kept)


def moving_hand(frame: np.ndarray, grey: np.ndarray, prev: np.ndarray,
                face: np.ndarray) -> bool:
    """Whether a skin-coloured region that moved since ``prev`` is hand-sized and away from the
    ``face`` box."""
    skin = skin_locus_mask(frame) & (grey > DARK_DN)
    moved = cv2.absdiff(grey, prev) > MOTION_DN
    mask = cv2.morphologyEx((skin & moved).astype(np.uint8), cv2.MORPH_OPEN,
                            np.ones((3, 3), np.uint8))
    mask = cv2.dilate(mask, np.ones((7, 7), np.uint8))
    n, _, stats, centres = cv2.connectedComponentsWithStats(mask)
    x, y, w, h = face
    lo = np.array([x - FACE_MARGIN * w, y - FACE_MARGIN * h])
    hi = np.array([x + (1 + FACE_MARGIN) * w, y + (1 + FACE_MARGIN) * h])
    big = stats[1:, cv2.CC_STAT_AREA] >= HAND_AREA_OF_FACE * w * h
    away = ~np.all((centres[1:] >= lo) & (centres[1:] <= hi), axis=1)
    return bool(np.any(big & away))
