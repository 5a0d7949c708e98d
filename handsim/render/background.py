"""Office backgrounds, drawn once per episode: wall, door, shelves with books, monitor, picture.

Strong straight edges (door and picture frames, shelf boards, book spines, the monitor's bezel)
are what trips colour-blind feature trackers in real offices (Fogelton 2011), so they are here.
Optionally one of the photographs scikit-image ships replaces the office. The background is
slightly defocused: the webcam focuses on the user.
"""

from __future__ import annotations

import cv2
import numpy as np

from handsim.errors import ScenarioError
from handsim.render import textures

#: Wall paints, sRGB: off-white, beige, light grey, pale green, pale blue.
WALLS = [(226, 222, 212), (214, 200, 176), (200, 202, 204), (200, 214, 196), (196, 208, 220)]
BOOKS = [(150, 40, 40), (40, 70, 130), (50, 110, 60), (200, 170, 60), (90, 60, 40),
         (220, 220, 210), (30, 30, 35), (160, 90, 30), (110, 40, 90), (70, 120, 140)]
#: The wall paint's fine grain (relative std of the fabric weave): faint, as real webcam walls
#: are mostly flat in 8x8 blocks (``handtrack fidelity``'s ``texture_*``; docs/tuning.md).
WALL_WEAVE = 0.01
DEFOCUS_SIGMA = 1.1  # [px] background blur at the user's focus distance
#: Sheets and notes on the wall: always this many, plus up to this many more with clutter.
NOTICES = (3, 4)
NOTE_PAPERS = [(236, 234, 226), (240, 226, 120), (250, 200, 120), (170, 220, 240)]


def office(height: int, width: int, clutter: int, rng: np.random.Generator,
           wall_rgb=None, furnished: bool = True) -> np.ndarray:
    """(h, w, 3) uint8 RGB office behind a seated user: a lit wall of ``wall_rgb`` (None: one
    of WALLS), with a door, shelves, a picture, a desk and notices unless not ``furnished`` (a
    plain wall or backdrop)."""
    wall = np.asarray(WALLS[rng.integers(len(WALLS))], np.float32)
    if wall_rgb is not None:
        wall = np.asarray(wall_rgb, np.float32)
    yy, xx = np.mgrid[0:height, 0:width].astype(np.float32)
    # A ceiling light above and to one side: brighter there, falling off with distance.
    lx = rng.uniform(0.2, 0.8) * width
    fall = 1.08 - 0.22 * np.hypot((xx - lx) / width, yy / height)
    img = (wall[None, None, :] * fall[..., None]).clip(0, 255)
    img *= (textures.fabric(height, width, rng, folds=0.015, weave=WALL_WEAVE)[..., None] / 128.0)
    img = img.clip(0, 255).astype(np.uint8)
    if not furnished:
        return cv2.GaussianBlur(img, (0, 0), DEFOCUS_SIGMA)
    side = rng.integers(2)  # door on the left or the right
    _door(img, width, height, side, rng)
    _shelf(img, width, height, 1 - side, clutter, rng)
    _picture(img, width, height, side, rng)
    _desk_and_monitor(img, width, height, 1 - side, rng)
    _notices(img, width, height, side, clutter, rng)
    return cv2.GaussianBlur(img, (0, 0), DEFOCUS_SIGMA)


def photo(name: str, height: int, width: int) -> np.ndarray:
    """One of ``skimage.data``'s colour photographs, cropped to fill the frame."""
    import skimage.data

    loader = getattr(skimage.data, name, None)
    if loader is None or name.startswith("_"):
        raise ScenarioError(f"'scene.background' photo {name!r} is not in skimage.data; "
                            "try photo:coffee, photo:chelsea, photo:rocket or photo:astronaut")
    img = np.asarray(loader())
    if img.ndim == 2:
        img = np.repeat(img[..., None], 3, axis=2)
    img = img[..., :3].astype(np.uint8)
    scale = max(width / img.shape[1], height / img.shape[0])
    img = cv2.resize(img, (int(np.ceil(img.shape[1] * scale)), int(np.ceil(img.shape[0] * scale))),
                     interpolation=cv2.INTER_AREA)
    y0, x0 = (img.shape[0] - height) // 2, (img.shape[1] - width) // 2
    return cv2.GaussianBlur(np.ascontiguousarray(img[y0:y0 + height, x0:x0 + width]), (0, 0),
                            DEFOCUS_SIGMA)


def _rect(img: np.ndarray, x0: float, y0: float, x1: float, y1: float, colour, thick=-1) -> None:
    cv2.rectangle(img, (int(x0), int(y0)), (int(x1), int(y1)), tuple(map(int, colour)), thick,
                  cv2.LINE_AA)


def _door(img, w, h, side, rng) -> None:
    x0 = rng.uniform(0.0, 0.06) * w if side == 0 else rng.uniform(0.78, 0.84) * w
    x1 = x0 + 0.17 * w
    colour = np.array([(150, 110, 75), (235, 232, 225), (120, 85, 60)][rng.integers(3)])
    _rect(img, x0 - 6, 0.02 * h, x1 + 6, h, colour * 0.8)
    _rect(img, x0, 0.04 * h, x1, h, colour)
    for y in (0.12, 0.5):  # recessed panels
        _rect(img, x0 + 10, y * h, x1 - 10, (y + 0.3) * h, colour * 0.88, 2)
    hx = x1 - 14 if side == 0 else x0 + 14
    cv2.circle(img, (int(hx), int(0.56 * h)), 5, (180, 175, 160), -1, cv2.LINE_AA)


def _shelf(img, w, h, side, clutter, rng) -> None:
    x0 = rng.uniform(0.0, 0.04) * w if side == 0 else rng.uniform(0.74, 0.8) * w
    x1 = x0 + 0.22 * w
    board = np.array((120, 90, 60)) if rng.random() < 0.5 else np.array((230, 228, 222))
    for level in range(2):
        y = (0.22 + 0.26 * level) * h
        _rect(img, x0, y, x1, y + 7, board)
        _rect(img, x0, y + 7, x1, y + 10, board * 0.6)
        x = x0 + 4
        for _ in range(max(1, clutter)):
            bw = rng.uniform(7, 16)
            bh = rng.uniform(0.1, 0.17) * h
            if x + bw > x1 - 4:
                break
            colour = np.asarray(BOOKS[rng.integers(len(BOOKS))]) * rng.uniform(0.8, 1.05)
            _rect(img, x, y - bh, x + bw, y, colour)
            _rect(img, x + 2, y - bh * 0.8, x + bw - 2, y - bh * 0.7, colour * 0.7)
            x += bw + rng.uniform(0, 3)


def _picture(img, w, h, side, rng) -> None:
    cx = rng.uniform(0.3, 0.38) * w if side == 0 else rng.uniform(0.62, 0.7) * w
    cy = rng.uniform(0.08, 0.16) * h
    pw, ph = 0.1 * w, 0.09 * h
    _rect(img, cx - pw, cy - ph, cx + pw, cy + ph, (40, 32, 28))
    art = rng.integers(60, 220, 3)
    _rect(img, cx - pw + 6, cy - ph + 6, cx + pw - 6, cy + ph - 6, art)
    cv2.circle(img, (int(cx), int(cy)), int(ph * 0.5), tuple(int(v) for v in 255 - art), -1,
               cv2.LINE_AA)


def _notices(img, w, h, side, clutter, rng) -> None:
    """Printed sheets and sticky notes pinned to the wall, their text lines as short dark
    dashes: the small corners a real office wall is full of (``handtrack fidelity``'s corner
    density; docs/tuning.md)."""
    for _ in range(NOTICES[0] + min(clutter, NOTICES[1])):
        sw, sh = rng.uniform(0.04, 0.07) * w, rng.uniform(0.06, 0.1) * h
        x0 = rng.uniform(0.22, 0.7) * w if rng.random() < 0.6 else rng.uniform(0.02, 0.95) * w
        y0 = rng.uniform(0.03, 0.55) * h
        paper = np.array(NOTE_PAPERS[rng.integers(len(NOTE_PAPERS))]) * rng.uniform(0.9, 1.0)
        _rect(img, x0, y0, x0 + sw, y0 + sh, paper)
        y = y0 + 0.15 * sh
        while y < y0 + 0.88 * sh:
            x = x0 + 0.1 * sw
            while x < x0 + 0.85 * sw:
                dash = rng.uniform(0.08, 0.3) * sw
                cv2.line(img, (int(x), int(y)), (int(min(x + dash, x0 + 0.9 * sw)), int(y)),
                         tuple(int(v) for v in paper * 0.35), 1, cv2.LINE_AA)
                x += dash + rng.uniform(0.04, 0.08) * sw
            y += rng.uniform(0.09, 0.14) * sh


def _desk_and_monitor(img, w, h, side, rng) -> None:
    top = rng.uniform(0.78, 0.84) * h
    desk = np.array((150, 120, 85)) if rng.random() < 0.6 else np.array((200, 200, 195))
    _rect(img, 0, top, w, h, desk)
    grain = textures.wood(int(h - top) + 1, w, rng)
    textures.apply(img[int(top):], grain[: h - int(top)])
    mx = rng.uniform(0.02, 0.08) * w if side == 0 else rng.uniform(0.7, 0.76) * w
    _rect(img, mx, top - 0.25 * h, mx + 0.24 * w, top - 0.02 * h, (25, 25, 28))
    _rect(img, mx + 6, top - 0.25 * h + 6, mx + 0.24 * w - 6, top - 0.05 * h, (40, 48, 62))
    _rect(img, mx + 0.1 * w, top - 0.02 * h, mx + 0.14 * w, top, (30, 30, 32))
