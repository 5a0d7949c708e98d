"""Hand-mask files: the exact per-frame masks ``handtrack render --masks`` writes for scoring.

(N, H, W) bool masks, bit-packed along x and compressed (``.npz``): a 640x480 mask is 38 kB
packed. Reading keeps them packed and looks up one pixel at a time.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from handsim.errors import HandsimError


def save_masks(path: Path, masks: list[np.ndarray]) -> None:
    """(N, H, W) bool masks, bit-packed and compressed."""
    stack = np.asarray(masks, bool)
    np.savez_compressed(path, bits=np.packbits(stack, axis=-1), shape=np.array(stack.shape))


class PackedMasks:
    """Masks as saved, bit-packed along x: one pixel is looked up without unpacking them all
    (a 1000-frame clip would unpack to 300 MB)."""

    def __init__(self, bits: np.ndarray, shape: tuple[int, int, int]) -> None:
        self.bits = bits
        self.shape = shape

    def __len__(self) -> int:
        return self.shape[0]

    def contains(self, k: int, x: int, y: int) -> bool:
        """Whether pixel (x, y) of frame ``k`` is on the hand (False outside the frame)."""
        h, w = self.shape[1:]
        return bool(0 <= x < w and 0 <= y < h and self.bits[k, y, x >> 3] >> (7 - (x & 7)) & 1)


def load_masks(path: Path) -> PackedMasks:
    try:
        with np.load(path) as data:
            return PackedMasks(data["bits"], tuple(int(v) for v in data["shape"]))
    except (OSError, KeyError, ValueError):
        raise HandsimError(f"cannot read masks {path}: write them with handtrack render "
                           "--masks") from None
