"""Colour cues: HandVu's learned RGB lookup and a hue-saturation back-projection.

HandVu (Kolsch, ``LearnedColor.cpp``) learns P(hand | RGB) = f / (f + b) from a foreground (the
box, where a posture-shaped prior is >= 0.7) and a background (three strips beside and above the
box, none below where the arm is), f and b each normalised by their own total, in an RGB cube
whose resolution adapts: bins per channel start at 2 and double, up to 64, while some cell holds
at least 5 % of the samples; a cell with fewer than 5 samples takes the coarser cube's value.
Without HandVu's posture recogniser, the prior here is an ellipse inscribed in the box.

CamShift and MSEPF use OpenCV's hue-saturation histogram back-projection instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

#: HandVu: foreground where the prior is at least this.
PRIOR_FOREGROUND = 0.7
#: HandVu: adaptive resolution, bins per channel and the 5 % / 5-sample rules. Its loop starts
#: at 2 and doubles before its first pass, so the coarsest cube has 4 bins a channel.
MIN_BINS, MAX_BINS = 4, 64
REFINE_FRACTION, MIN_CELL_SAMPLES = 0.05, 5
#: Hue-saturation histogram (OpenCV's camshift sample): bins, and the pixels ignored because
#: hue is meaningless there (low saturation or value).
HS_BINS = (30, 32)
HS_MIN_SAT, HS_MIN_VAL = 30, 32


def elliptical_prior(w: int, h: int) -> np.ndarray:
    """(h, w) float32 prior: 1 at the centre, 0 on the inscribed ellipse, negative outside."""
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    r2 = ((xx + 0.5 - w / 2) / (w / 2)) ** 2 + ((yy + 0.5 - h / 2) / (h / 2)) ** 2
    return 1.0 - r2


def pixels_at(frame: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(N, 3) colours of ``frame`` at (N, 2) positions (x, y), rounded and clipped to it."""
    H, W = frame.shape[:2]
    xi = np.clip(np.round(points[:, 0]).astype(np.intp), 0, W - 1)
    yi = np.clip(np.round(points[:, 1]).astype(np.intp), 0, H - 1)
    return frame[yi, xi]


def _int_box(box, shape) -> tuple[int, int, int, int]:
    x, y, w, h = box
    H, W = shape[:2]
    x0, y0 = int(np.clip(np.floor(x), 0, W - 1)), int(np.clip(np.floor(y), 0, H - 1))
    x1, y1 = int(np.clip(np.ceil(x + w), x0 + 1, W)), int(np.clip(np.ceil(y + h), y0 + 1, H))
    return x0, y0, x1, y1


def background_strips(box, shape) -> list[tuple[int, int, int, int]]:
    """HandVu's reference strips (x0, y0, x1, y1): left, top and right of the box, clipped."""
    x, y, w, h = box
    left, top, right, bottom = x, y, x + w, y + h
    strips = [(left - w, top - h / 2, left - w / 2, bottom),
              (left - w, top - h, right + w, top - h / 2),
              (right + w / 2, top - h / 2, right + w, bottom)]
    out = []
    H, W = shape[:2]
    for x0, y0, x1, y1 in strips:
        a, b = int(max(np.floor(x0), 0)), int(max(np.floor(y0), 0))
        c, d = int(min(np.ceil(x1), W)), int(min(np.ceil(y1), H))
        if c > a and d > b:
            out.append((a, b, c, d))
    return out


@dataclass(frozen=True)
class LearnedColour:
    """P(hand | RGB) in a cube of ``bins`` per channel."""

    bins: int
    table: np.ndarray  # (bins, bins, bins) float32

    def prob(self, rgb: np.ndarray) -> np.ndarray:
        """(...,) probabilities of (..., 3) uint8 RGB values."""
        shift = 8 - int(np.log2(self.bins))
        q = np.asarray(rgb, np.uint8) >> shift
        return self.table[q[..., 0], q[..., 1], q[..., 2]]

    def prob_at(self, frame: np.ndarray, points: np.ndarray) -> np.ndarray:
        """(N,) probabilities at (N, 2) pixel positions (x, y), clipped to the frame."""
        return self.prob(pixels_at(frame, points))


def _histogram(pixels: np.ndarray, bins: int) -> np.ndarray:
    shift = 8 - int(np.log2(bins))
    q = (pixels >> shift).astype(np.intp)
    flat = (q[:, 0] * bins + q[:, 1]) * bins + q[:, 2]
    return np.bincount(flat, minlength=bins**3).reshape(bins, bins, bins).astype(np.float64)


def learn_colour(frame: np.ndarray, box) -> LearnedColour:
    """Learn HandVu's RGB lookup from ``box`` (x, y, w, h) of an RGB ``frame``."""
    x0, y0, x1, y1 = _int_box(box, frame.shape)
    prior = elliptical_prior(x1 - x0, y1 - y0)
    fg = frame[y0:y1, x0:x1][prior >= PRIOR_FOREGROUND]
    bg_parts = [frame[b:d, a:c].reshape(-1, 3) for a, b, c, d in background_strips(box,
                                                                                   frame.shape)]
    bg = np.concatenate(bg_parts) if bg_parts else np.zeros((0, 3), np.uint8)
    bins = MIN_BINS
    while bins < MAX_BINS:
        both = _histogram(np.concatenate([fg, bg]), bins)
        if both.max() < REFINE_FRACTION * max(both.sum(), 1):
            break
        bins *= 2
    table = None
    b = MIN_BINS
    while b <= bins:
        f, g = _histogram(fg, b), _histogram(bg, b)
        fn, gn = f / max(f.sum(), 1), g / max(g.sum(), 1)
        p = np.divide(fn, fn + gn, out=np.zeros_like(fn), where=(fn + gn) > 0)
        sparse = (f + g) < MIN_CELL_SAMPLES
        if table is not None:
            coarse = table.repeat(2, 0).repeat(2, 1).repeat(2, 2)
            p[sparse] = coarse[sparse]
        else:
            p[sparse] = 0.0
        table = p
        b *= 2
    return LearnedColour(bins, table.astype(np.float32))


@dataclass(frozen=True)
class HueSatModel:
    """A hue-saturation histogram of the target, for ``cv2.calcBackProject``."""

    hist: np.ndarray  # (HS_BINS) float32, max 255

    def backproject(self, rgb: np.ndarray) -> np.ndarray:
        """(h, w) uint8 likelihood of each pixel of ``rgb``."""
        hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
        bp = cv2.calcBackProject([hsv], [0, 1], self.hist, [0, 180, 0, 256], 1)
        valid = cv2.inRange(hsv, (0, HS_MIN_SAT, HS_MIN_VAL), (180, 255, 255))
        return cv2.bitwise_and(bp, valid)

    def table(self) -> np.ndarray:
        """(256, 256) uint8: :meth:`backproject`'s value for each (hue, saturation) byte pair
        of a pixel whose value is at least ``HS_MIN_VAL`` (OpenCV's uniform bins: bin
        floor(v x bins / range), a value past the range in none; the bin's count rounded)."""
        out = np.zeros((256, 256), np.uint8)
        hue = np.floor(np.arange(256) * (HS_BINS[0] / 180)).astype(np.intp)
        sat = np.floor(np.arange(256) * (HS_BINS[1] / 256)).astype(np.intp)
        counts = np.clip(np.rint(self.hist), 0, 255).astype(np.uint8)
        has_hue = hue < HS_BINS[0]
        out[has_hue] = counts[hue[has_hue]][:, sat]
        out[:, :HS_MIN_SAT] = 0
        return out

    def prob_at(self, frame: np.ndarray, points: np.ndarray) -> np.ndarray:
        """(N,) likelihood in [0, 1] of the pixels at (N, 2) positions (x, y), clipped to the
        frame: the back-projection of those pixels only."""
        if len(points) == 0:
            return np.zeros(0)
        return self.backproject(pixels_at(frame, points)[:, None, :]).ravel() / 255.0


def _hs_hist(rgb: np.ndarray, mask: np.ndarray | None) -> np.ndarray:
    hsv = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2HSV)
    valid = cv2.inRange(hsv, (0, HS_MIN_SAT, HS_MIN_VAL), (180, 255, 255))
    if mask is not None:
        valid = cv2.bitwise_and(valid, mask)
    return cv2.calcHist([hsv], [0, 1], valid, list(HS_BINS), [0, 180, 0, 256])


def _strips_hist(frame: np.ndarray, box, like: np.ndarray) -> np.ndarray:
    """The hue-saturation histogram of HandVu's background strips of ``box``."""
    return sum((_hs_hist(frame[y:d, x:c], None) for x, y, c, d in background_strips(box,
                                                                                 frame.shape)),
               start=np.zeros_like(like))


def learn_hue_sat(frame: np.ndarray, box) -> HueSatModel:
    """Hue-saturation ratio histogram f / (f + b) of ``box``, scaled to 255.

    f from the elliptical core of the box, b from HandVu's background strips (each normalised
    by its total), so that colours common around the hand back-project low.
    """
    x0, y0, x1, y1 = _int_box(box, frame.shape)
    core = (elliptical_prior(x1 - x0, y1 - y0) >= PRIOR_FOREGROUND).astype(np.uint8)
    f = _hs_hist(frame[y0:y1, x0:x1], core)
    b = _strips_hist(frame, box, f)
    return HueSatModel(hue_sat_ratio(f, b))


def hue_sat_ratio(f: np.ndarray, b: np.ndarray) -> np.ndarray:
    """f / (f + b) of two hue-saturation histograms, each normalised by its total, x 255."""
    fn, bn = f / max(float(f.sum()), 1.0), b / max(float(b.sum()), 1.0)
    ratio = np.divide(fn, fn + bn, out=np.zeros_like(fn), where=(fn + bn) > 0)
    return (ratio * 255).astype(np.float32)


def learn_hue_sat_at(frame: np.ndarray, points: np.ndarray, radius: int, box) -> HueSatModel:
    """The ratio histogram of pixels within ``radius`` of (N, 2) ``points`` (features the flock
    agrees are on the hand) against HandVu's background strips of ``box``: what the hand looks
    like now, from the hand's own pixels only."""
    x0, y0, x1, y1 = _int_box(box, frame.shape)
    mask = np.zeros((y1 - y0, x1 - x0), np.uint8)
    xy = np.round(np.asarray(points) - (x0, y0)).astype(np.intp)
    inside = (xy >= 0).all(axis=1) & (xy[:, 0] < x1 - x0) & (xy[:, 1] < y1 - y0)
    mask[xy[inside, 1], xy[inside, 0]] = 255
    disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * radius + 1, 2 * radius + 1))
    mask = cv2.dilate(mask, disc)
    f = _hs_hist(frame[y0:y1, x0:x1], mask)
    b = _strips_hist(frame, box, f)
    # Spread over the neighbouring bins (the colour a drifting light gives the hand next),
    # its peak kept at the ratio's.
    ratio = hue_sat_ratio(f, b)
    spread = cv2.GaussianBlur(ratio, (3, 3), 0)
    return HueSatModel(spread * np.float32(ratio.max() / max(float(spread.max()), 1e-9)))


def blend(model: HueSatModel, new: HueSatModel, rate: float) -> HueSatModel:
    """(1 - rate) x model + rate x new: a colour model that follows slow changes of light and
    white balance while a single frame cannot replace it."""
    return HueSatModel(((1 - rate) * model.hist + rate * new.hist).astype(np.float32))
