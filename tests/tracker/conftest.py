"""Synthetic clips with known answers: a textured hand shape over a plain background."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

SKIN = np.array([205, 150, 120], np.float32)
BACKGROUND = (120, 165, 200)  # a plain pale-blue wall, as bright as the skin


def _texture(seed: int, shape=(480, 640)) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = cv2.GaussianBlur(rng.normal(0, 1, shape).astype(np.float32), (0, 0), 1.5)
    return t / t.std() * 22


class Synthetic:
    """Frames of a hand (palm and four fingers) whose texture moves with it."""

    def __init__(self, size=(480, 640)) -> None:
        self.size = size
        self.hand_tex = _texture(0, (size[0] * 2, size[1] * 2))
        self.static_tex = _texture(1, size)

    def hand_mask(self, cx: float, cy: float) -> np.ndarray:
        m = np.zeros(self.size, np.uint8)
        cv2.ellipse(m, (int(round(cx)), int(round(cy))), (45, 55), 0, 0, 360, 255, -1)
        for k in range(4):
            cv2.line(m, (int(cx - 30 + 20 * k), int(cy - 40)),
                     (int(cx - 34 + 22 * k), int(cy - 100)), 255, 16)
        return m > 0

    def frame(self, cx: float, cy: float, distractor=None, skin=None
              ) -> tuple[np.ndarray, np.ndarray]:
        """RGB frame and hand mask; ``distractor`` (x0, y0, x1, y1) is a static skin patch;
        ``skin`` the hand's colour (default SKIN)."""
        h, w = self.size
        img = np.empty((h, w, 3), np.uint8)
        img[:] = BACKGROUND
        if distractor is not None:
            x0, y0, x1, y1 = distractor
            patch = SKIN[None, None] * 0.97 + self.static_tex[y0:y1, x0:x1, None]
            img[y0:y1, x0:x1] = np.clip(patch, 0, 255).astype(np.uint8)
        mask = self.hand_mask(cx, cy)
        shift = np.float32([[1, 0, cx - w / 2], [0, 1, cy - h / 2]])  # texture rides along
        tex = cv2.warpAffine(self.hand_tex, shift, (w, h), flags=cv2.INTER_LINEAR,
                             borderMode=cv2.BORDER_REFLECT)
        tone = SKIN if skin is None else np.asarray(skin, np.float32)
        col = np.clip(tone[None, None] + tex[..., None], 0, 255).astype(np.uint8)
        img[mask] = col[mask]
        return img, mask

    @staticmethod
    def box(mask: np.ndarray) -> tuple[int, int, int, int]:
        ys, xs = np.nonzero(mask)
        return int(xs.min()), int(ys.min()), int(xs.max() - xs.min() + 1), \
            int(ys.max() - ys.min() + 1)


@pytest.fixture(scope="session")
def synthetic() -> Synthetic:
    return Synthetic()
