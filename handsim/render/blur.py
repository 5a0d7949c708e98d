"""Motion blur: the moving layer smeared along its image motion during the exposure.

Premultiplied colour and coverage are smeared together, so the smeared layer composites over the
frame as a real moving hand's exposure would: a translucent streak where it moved fastest.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from handsim.render.person import composite
from handsim.render.shading import downscale, upscale

#: Halving passes of the motion blur (2**passes taps along the smear); smears up to
#: BLUR_SHORT_PX get two passes; from BLUR_HALF_RES_PX on they are computed at half resolution.
BLUR_PASSES, BLUR_SHORT_PX, BLUR_HALF_RES_PX = 3, 4.0, 8.0
#: Smears shorter than this [px] are within the lens's own softness and are not drawn.
BLUR_MIN_PX = 1.5
#: Motion within atan(0.25) = 14 deg of an image axis is smeared along that axis alone.
AXIS_TOLERANCE = 0.25


def motion_blur(rgb: np.ndarray, alpha: np.ndarray, dx: float, dy: float
                 ) -> tuple[np.ndarray, np.ndarray, tuple[int, int]]:
    """Smear premultiplied colour and alpha along (dx, dy) [px], the motion during the exposure.

    Returns the smeared layers and the whole-pixel offset at which to composite them so that the
    smear is centred on the hand's position at the frame time (where the ground truth is). Near
    axis-aligned motion is a 1-D box filter (``cv2.blur``); other directions use repeated
    halving: each pass averages the layer with a copy shifted by half the previous shift, so n
    passes give 2**n evenly spaced taps. Long smears run at half resolution: the smear erases
    the detail that halving loses.
    """
    length = math.hypot(dx, dy)
    k = int(round(length)) + 1
    if abs(dy) <= AXIS_TOLERANCE * abs(dx):
        return cv2.blur(rgb, (k, 1)), cv2.blur(alpha, (k, 1)), (0, 0)
    if abs(dx) <= AXIS_TOLERANCE * abs(dy):
        return cv2.blur(rgb, (1, k)), cv2.blur(alpha, (1, k)), (0, 0)
    rgba = cv2.merge([rgb, alpha])
    h, w = alpha.shape
    half = length >= BLUR_HALF_RES_PX
    scale = 2 if half else 1
    if half:
        rgba = downscale(rgba, 2)
    size = (rgba.shape[1], rgba.shape[0])
    passes = BLUR_PASSES if length > BLUR_SHORT_PX else 2
    sx, sy = -dx / 2 / scale, -dy / 2 / scale
    for _ in range(passes):
        shifted = cv2.warpAffine(rgba, np.float32([[1, 0, sx], [0, 1, sy]]), size,
                                 flags=cv2.INTER_LINEAR)
        rgba = cv2.addWeighted(rgba, 0.5, shifted, 0.5, 0.0)
        sx, sy = sx / 2, sy / 2
    if half:
        rgba = upscale(rgba, 2, (h, w))
    # The taps span [-(1 - 2**-passes) d, 0]; move their middle back onto the frame time.
    centre = (1 - 2.0**-passes) / 2
    offset = (int(round(dx * centre)), int(round(dy * centre)))
    return cv2.cvtColor(rgba, cv2.COLOR_RGBA2RGB), cv2.extractChannel(rgba, 3), offset


def composite_clipped(frame: np.ndarray, rgb: np.ndarray, alpha: np.ndarray,
                       at: tuple[int, int]) -> None:
    x0, y0 = at
    h, w = alpha.shape
    X0, Y0 = max(x0, 0), max(y0, 0)
    X1, Y1 = min(x0 + w, frame.shape[1]), min(y0 + h, frame.shape[0])
    if X1 > X0 and Y1 > Y0:
        src = np.s_[Y0 - y0:Y1 - y0, X0 - x0:X1 - x0]
        composite(frame[Y0:Y1, X0:X1], rgb[src], alpha[src])
