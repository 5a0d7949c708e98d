"""Hand-mask files: the exact per-frame masks ``handtrack render --masks`` writes for scoring.

(N, H, W) bool masks, bit-packed along x and compressed (``.npz`` with ``bits`` and ``shape``,
and ``other``, the user's other hand, in clips that show it): a 640x480 mask is 38 kB packed.
:class:`MaskWriter` streams them to disk frame by frame (a long clip never sits in memory);
reading keeps them packed and looks up one pixel at a time.
"""

from __future__ import annotations

import io
import shutil
import tempfile
import zipfile
from pathlib import Path

import cv2
import numpy as np

from handsim.errors import HandsimError
from handsim.render.ground_truth import mask_hull


def _member(name: str) -> zipfile.ZipInfo:
    """A zip member with a fixed time stamp: the same masks give the same file, byte for byte."""
    info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
    info.compress_type = zipfile.ZIP_DEFLATED
    return info


class MaskWriter:
    """Writes ``n`` masks of ``(h, w)`` to ``path`` as they come, in ``np.load``'s npz format.

    The packed array is one zip member whose ``.npy`` header states the final shape up front;
    The file is complete only once exactly ``n`` masks were written and :meth:`close` ran;
    callers write it under a temporary name and keep it only then.
    """

    def __init__(self, path: Path, n: int, shape: tuple[int, int], other: bool = False) -> None:
        self.n, self.shape, self.written = n, tuple(shape), 0
        self._zip = zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED)
        self._header = {"descr": "|u1", "fortran_order": False,
                        "shape": (n, shape[0], (shape[1] + 7) // 8)}
        self._bits = self._zip.open(_member("bits.npy"), "w", force_zip64=True)
        np.lib.format.write_array_header_1_0(self._bits, self._header)
        # A zip takes one member at a time: the other hand's bits wait in a temporary file.
        self._other = tempfile.TemporaryFile() if other else None

    def write(self, mask: np.ndarray, other: np.ndarray | None = None) -> None:
        """Add the next frame's hand mask (and the other hand's, if the file holds them)."""
        mask = np.asarray(mask, bool)
        if mask.shape != self.shape or self.written >= self.n:
            raise ValueError(f"mask {self.written}: expected at most {self.n} masks of "
                             f"{self.shape}, got {mask.shape}")
        if (other is None) != (self._other is None):
            raise ValueError("give the other hand's mask with every mask, and only then")
        self._bits.write(np.packbits(mask, axis=-1).tobytes())
        if other is not None:
            self._other.write(np.packbits(np.asarray(other, bool), axis=-1).tobytes())
        self.written += 1

    @property
    def complete(self) -> bool:
        return self.written == self.n

    def close(self) -> None:
        """Finish the file (an incomplete one lacks ``shape`` and will not load)."""
        self._bits.close()
        if self.complete:
            if self._other is not None:
                self._other.seek(0)
                with self._zip.open(_member("other.npy"), "w", force_zip64=True) as member:
                    np.lib.format.write_array_header_1_0(member, self._header)
                    shutil.copyfileobj(self._other, member)
            buf = io.BytesIO()
            np.save(buf, np.array((self.n, *self.shape)))
            self._zip.writestr(_member("shape.npy"), buf.getvalue())
        if self._other is not None:
            self._other.close()
        self._zip.close()


def save_masks(path: Path, masks: list[np.ndarray]) -> None:
    """(N, H, W) bool masks, bit-packed and compressed, in one call."""
    masks = list(masks)
    writer = MaskWriter(path, len(masks), np.shape(masks[0]))
    for m in masks:
        writer.write(m)
    writer.close()


class PackedMasks:
    """Masks as saved, bit-packed along x: one pixel is looked up without unpacking them all
    (a 1000-frame clip would unpack to 300 MB)."""

    def __init__(self, bits: np.ndarray, shape: tuple[int, int, int],
                 other: PackedMasks | None = None) -> None:
        self.bits = bits
        self.shape = shape
        self.other = other  # the user's other hand's masks, in clips that show it
        self._hull_frame: int | None = None
        self._hull: np.ndarray | None = None

    def __len__(self) -> int:
        return self.shape[0]

    def boxes(self) -> np.ndarray:
        """(N, 4) float: each frame's hand box (x, y, w, h) [px] as the truth CSV gives it (the
        hand pixels' bounds), NaN where a mask is empty."""
        rows = self.bits.any(axis=2)  # (N, H)
        cols = np.unpackbits(np.bitwise_or.reduce(self.bits, axis=1), axis=-1)
        cols = cols[:, :self.shape[2]].astype(bool)  # (N, W)
        out = np.full((len(self), 4), np.nan)
        for k in np.flatnonzero(rows.any(axis=1)):
            ys, xs = np.flatnonzero(rows[k]), np.flatnonzero(cols[k])
            out[k] = xs[0], ys[0], xs[-1] - xs[0] + 1, ys[-1] - ys[0] + 1
        return out

    def contains(self, k: int, x: int, y: int) -> bool:
        """Whether pixel (x, y) of frame ``k`` is on the hand (False outside the frame)."""
        h, w = self.shape[1:]
        return bool(0 <= x < w and 0 <= y < h and self.bits[k, y, x >> 3] >> (7 - (x & 7)) & 1)

    def hull_contains(self, k: int, x: int, y: int) -> bool:
        """Whether pixel (x, y) lies inside the convex hull of frame ``k``'s hand (the bench's
        ``hull`` criterion); one frame is unpacked at a time."""
        if self._hull_frame != k:
            mask = np.unpackbits(self.bits[k], axis=-1)[:, :self.shape[2]]
            self._hull_frame = k
            self._hull = mask_hull(mask) if mask.any() else None
        if self._hull is None:
            return False
        return cv2.pointPolygonTest(self._hull, (float(x), float(y)), False) >= 0


def load_masks(path: Path) -> PackedMasks:
    """The masks of ``path``, checked for a consistent shape; one-line errors otherwise."""
    try:
        with np.load(path, allow_pickle=False) as data:
            bits = data["bits"]
            shape = tuple(int(v) for v in data["shape"])
            other = data["other"] if "other" in data.files else None
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile):
        raise HandsimError(f"cannot read masks {path}: write them with handtrack render "
                           "--masks") from None
    packed = (shape[0], shape[1], (shape[2] + 7) // 8) if len(shape) == 3 else None
    if packed is None or any(b is not None and (b.dtype != np.uint8 or b.shape != packed)
                             for b in (bits, other)):
        raise HandsimError(f"masks {path} are inconsistent (bits {bits.shape}, shape {shape}); "
                           "write them again with handtrack render --masks")
    return PackedMasks(bits, shape, None if other is None else PackedMasks(other, shape))


#: [px] how far a mask's box may lie from the truth's box of its frame: both are the same hand
#: pixels' bounds in whole pixels when written together by ``handtrack render``.
BOX_TOLERANCE_PX = 1.0


def check_masks_match(masks: PackedMasks, boxes: np.ndarray, masks_name: str,
                      truth_name: str) -> None:
    """Refuse masks that are not of the clip whose truth ``boxes`` (N, 4) are: another number
    of frames, or a hand elsewhere in a frame whose truth has a box (masks of another clip)."""
    if len(masks) != len(boxes):
        raise HandsimError(f"{masks_name} holds {len(masks)} masks but {truth_name} has "
                           f"{len(boxes)} frames: give the masks rendered with this clip")
    mine = masks.boxes()
    judged = np.isfinite(boxes).all(axis=1)
    off = judged & ~(np.abs(mine - boxes) <= BOX_TOLERANCE_PX).all(axis=1)
    if off.any():
        k = int(np.flatnonzero(off)[0])
        where = "no hand" if np.isnan(mine[k]).any() else \
            f"the hand at {[int(v) for v in mine[k]]}"
        raise HandsimError(f"{masks_name} do not belong to the clip of {truth_name}: frame {k} "
                           f"has {where} in the masks, at {[int(v) for v in boxes[k]]} (x, y, "
                           "w, h) in the truth; give the masks rendered with this clip")
