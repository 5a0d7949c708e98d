"""Drawing people: the torso (static, into the background) and the head (a sprite that sways).

Both are drawn once per episode with OpenCV primitives into RGBA canvases (drawing a colour with
alpha 255 on a 4-channel canvas with LINE_AA leaves the coverage in the alpha channel), shaded as
lit height fields and given skin or fabric texture. A parallel label canvas records what each
pixel is, for the ground truth. Sizes are metres times the pixels-per-metre scale at the
person's depth, from :class:`handsim.world.camera.Camera`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from handsim.render import skin, textures
from handsim.render.fixed import SHIFT, fix, fix_length
from handsim.render.labels import ARM_SKIN, CLOTHING, FACE_SKIN
from handsim.render.shading import apply_shading
from handsim.world.body import NECK_HALF_M, SHOULDER_DROP_M, SHOULDER_HALF_M
from handsim.world.scenario import Person

FACE_HALF_W_RATIO = 0.34  # face width / face height

#: Face skin's mid-scale unevenness (sigma [px], relative amplitude), and stubble (share of
#: pixels, brightness kept), matched to real webcam faces by ``handtrack fidelity``'s
#: ``face_grain`` (docs/tuning.md).
FACE_UNEVENNESS = (2.0, 0.015)
STUBBLE_DENSITY, STUBBLE_DARKEN = 0.2, 0.93
#: Brows and eye whites as mixtures with the skin beside them (their share of hair colour and
#: of white), the eye's opening (half-height, in face half-heights), and the lens's blur of
#: the drawn head [px]: a webcam sees the face's features as soft shapes a little darker than
#: the skin, not at full contrast and sharp (``face_grain``; docs/tuning.md).
BROW_OVER_SKIN, EYE_WHITE_OVER_SKIN, EYE_OPEN = 0.55, 0.6, 0.05
FACE_LENS_SIGMA = 0.9
RELIEF_STRENGTH = 0.7  # opacity of the folds' shadow at its darkest
#: The clothes' fine weave (relative std): at webcam resolution real shirts are as flat at
#: 8 px as the wall (see ``background.WALL_WEAVE``), and a swaying shirt's grain would read as
#: temporal noise in flat blocks (docs/tuning.md).
CLOTH_WEAVE = 0.01


@dataclass(frozen=True)
class Sprite:
    """An RGBA image with a label image; ``origin`` is the anchor (face centre) inside it."""

    rgba: np.ndarray  # (h, w, 4) uint8
    label: np.ndarray  # (h, w) uint8
    origin: tuple[int, int]  # (x, y) px


def fill(canvas: np.ndarray, label: np.ndarray | None, points, colour, value: int) -> None:
    """Filled polygon, anti-aliased in colour, hard in the label image."""
    p = fix(points)
    cv2.fillPoly(canvas, [p], (*map(float, colour), 255.0), cv2.LINE_AA, SHIFT)
    if label is not None:
        cv2.fillPoly(label, [p], value, cv2.LINE_8, SHIFT)


def ellipse_points(cx, cy, ax, ay, angle=0.0, n=48, t0=0.0, t1=2 * math.pi) -> np.ndarray:
    t = np.linspace(t0, t1, n)
    c, s = math.cos(angle), math.sin(angle)
    x, y = ax * np.cos(t), ay * np.sin(t)
    return np.stack([cx + c * x - s * y, cy + s * x + c * y], -1)


def stroke(canvas, points, colour, thickness: float, closed=False) -> None:
    cv2.polylines(canvas, [fix(points)], closed, (*map(float, colour), 255.0),
                  max(1, int(round(thickness))), cv2.LINE_AA, SHIFT)


def face_outline(a: float, b: float) -> np.ndarray:
    """Egg-shaped face: an ellipse whose lower half narrows to the chin (y down)."""
    t = np.linspace(0, 2 * math.pi, 72)
    x, y = a * np.cos(t), b * np.sin(t)
    lower = np.clip(np.sin(t), 0, 1)
    return np.stack([x * (1 - 0.22 * lower**2), y], -1)


def draw_head(person: Person, tone: np.ndarray, s: float, light: np.ndarray,
              rng: np.random.Generator, skin_value: int = FACE_SKIN,
              key: np.ndarray | None = None) -> Sprite:
    """The head at ``s`` px/m: face, ears, eyes, brows, nose shading, mouth, hair, glasses."""
    b = person.face_height_m / 2 * s
    a = b * FACE_HALF_W_RATIO * 2
    long_hair = person.hair_style == "long"
    w = int(3.2 * a) + 8
    h = int(2.9 * b + (1.6 * b if long_hair else 0)) + 8
    ox, oy = w / 2, 1.45 * b + 4
    rgba = np.zeros((h, w, 4), np.uint8)
    label = np.zeros((h, w), np.uint8)
    face_tone = skin.region(tone, "face")
    hair = np.asarray(person.hair_rgb, np.float64)

    def at(points):  # face-relative px to sprite px
        return np.asarray(points) + (ox, oy)

    if long_hair:  # falling behind the face to the shoulders, on both sides of the neck
        side = np.array([[1.02, -0.7], [1.3, 0.2], [1.38, 1.2], [1.32, 1.95], [1.12, 2.25],
                         [0.62, 2.1], [0.5, 0.95]])
        outline = np.vstack([side * (-a, b), (side * (a, b))[::-1]])
        fill(rgba, label, at(outline), hair * 0.8, CLOTHING)
    for side in (-1, 1):  # ears
        fill(rgba, label, at(ellipse_points(side * 0.97 * a, 0.02 * b, 0.17 * a, 0.3 * b)),
             face_tone * 0.93, skin_value)
        stroke(rgba, at(ellipse_points(side * 0.99 * a, 0.02 * b, 0.09 * a, 0.2 * b, n=20,
                                       t0=-1.2, t1=1.2) * (1, 1)), face_tone * 0.7, 1)
    fill(rgba, label, at(face_outline(a, b)), face_tone, skin_value)
    face_alpha = rgba[..., 3].copy()
    for side in (-1, 1):  # cheeks
        cv2.circle(rgba, tuple(fix(at([side * 0.48 * a, 0.32 * b]))), fix_length(0.28 * a),
                   (*skin.region(tone, "cheek"), 255), -1, cv2.LINE_AA, SHIFT)
    # The hair cap: a larger ellipse above the hairline, clipped by the face below it.
    cap = ellipse_points(0, -0.3 * b, 1.1 * a, 0.82 * b, t0=math.pi * 0.94, t1=math.pi * 2.06)
    hairline = np.array([[0.95 * a, -0.25 * b], [0.55 * a, -0.6 * b], [0.0, -0.66 * b],
                         [-0.55 * a, -0.62 * b], [-0.95 * a, -0.25 * b]])
    fill(rgba, label, at(np.vstack([cap, hairline])), hair, CLOTHING)
    if person.hair_style == "bun":
        fill(rgba, label, at(ellipse_points(0, -1.15 * b, 0.42 * a, 0.3 * b)), hair, CLOTHING)
    _features(rgba, person, tone, a, b, at, rng)
    _structure(rgba, person, tone, a, b, at, rng)
    rgb = apply_shading(rgba[..., :3], face_alpha, light, sigma=0.45 * a, strength=0.35, scale=2,
                        key=key)
    textures.apply(rgb, textures.fabric(h, w, rng, folds=0.25), label == CLOTHING)
    rgb = cv2.GaussianBlur(rgb, (0, 0), FACE_LENS_SIGMA)  # the lens: drawn edges are soft
    # Skin detail after the lens blur, as on the hand; plus the face's own mid-scale unevenness.
    textures.apply(rgb, textures.skin_detail(max(h, w), rng)[:h, :w])
    uneven = 1 + FACE_UNEVENNESS[1] * textures.smooth_noise((h, w), FACE_UNEVENNESS[0], rng)
    textures.apply(rgb, textures.to_multiplier(uneven), label == skin_value)
    rgba[..., :3] = rgb
    return Sprite(rgba, label, (int(round(ox)), int(round(oy))))


def _structure(rgba, person: Person, tone, a, b, at, rng) -> None:
    """The soft relief a real face shows a webcam: folds, shadows, stubble.

    Nasolabial folds, shadows under the eyes, the philtrum and the chin crease, each a soft
    darker stroke; for men, stubble over the jaw and the upper lip. Without
    them the face is smooth skin around high-contrast eyes and brows, with a fifth of the
    corners of a real face (see ``FACE_UNEVENNESS``).
    """
    shade = skin.region(tone, "shadow") * 1.55
    strokes = [
        [[side * 0.2 * a, 0.3 * b], [side * 0.33 * a, 0.45 * b], [side * 0.36 * a, 0.6 * b]]
        for side in (-1, 1)
    ]
    for side in (-1, 1):
        strokes.append(ellipse_points(side * 0.42 * a, 0.03 * b, 0.22 * a, 0.07 * b, n=12,
                                      t0=0.15 * math.pi, t1=0.85 * math.pi))
    strokes += [[[0, 0.4 * b], [0, 0.5 * b]],
                [[-0.2 * a, 0.78 * b], [0, 0.75 * b], [0.2 * a, 0.78 * b]]]
    relief = np.zeros_like(rgba)
    for line in strokes:
        stroke(relief, at(line), shade, max(2.0, 0.05 * b))
    # Soft: blurred to about a tenth of the face's half-width before it is laid on the skin.
    relief = cv2.GaussianBlur(relief, (0, 0), max(1.0, 0.08 * a))
    weight = relief[..., 3:4].astype(np.float32) / 255 * RELIEF_STRENGTH
    rgb = rgba[..., :3].astype(np.float32)
    rgba[..., :3] = (rgb * (1 - weight) + relief[..., :3] * weight).astype(np.uint8)
    if person.sex == "male":
        outline = face_outline(a, b)
        lower = np.vstack([outline[outline[:, 1] > 0.25 * b], [[0.0, 0.4 * b]]])
        mask = np.zeros(rgba.shape[:2], np.uint8)
        cv2.fillPoly(mask, [fix(at(lower))], 255, cv2.LINE_AA, SHIFT)
        dots = (rng.random(mask.shape) < STUBBLE_DENSITY) & (mask > 0)
        rgba[dots, :3] = (rgba[dots, :3] * STUBBLE_DARKEN).astype(np.uint8)


def _features(rgba, person: Person, tone, a, b, at, rng) -> None:
    """Eyes, brows, nose, mouth and glasses: the face's corners for a feature tracker."""
    dark = BROW_OVER_SKIN * np.asarray(person.hair_rgb, np.float64) * 0.9 \
        + (1 - BROW_OVER_SKIN) * skin.region(tone, "face")
    white = EYE_WHITE_OVER_SKIN * np.array([232.0, 226.0, 220.0]) \
        + (1 - EYE_WHITE_OVER_SKIN) * skin.region(tone, "shadow")
    eye_y, eye_x = -0.08 * b, 0.42 * a
    for side in (-1, 1):
        cx = side * eye_x
        # Socket shadow, white, iris, pupil, glint, upper lid line.
        fill(rgba, None, at(ellipse_points(cx, eye_y - 0.02 * b, 0.34 * a, 0.12 * b)),
             skin.region(tone, "shadow") * 1.25, 0)
        fill(rgba, None, at(ellipse_points(cx, eye_y, 0.24 * a, EYE_OPEN * b)), white, 0)
        # Iris and pupil as far as the lids leave them open; a small glint.
        for r, colour in ((0.085, person.eye_rgb), (0.04, (15, 12, 12))):
            fill(rgba, None, at(ellipse_points(cx + side * 0.02 * a, eye_y, r * b,
                                               min(r, EYE_OPEN) * b)), colour, 0)
        cv2.circle(rgba, tuple(fix(at([cx + side * 0.05 * a, eye_y - 0.015 * b]))),
                   fix_length(0.012 * b), (220, 220, 220, 255), -1, cv2.LINE_AA, SHIFT)
        stroke(rgba, at(ellipse_points(cx, eye_y + 0.01 * b, 0.26 * a, 0.08 * b, n=16,
                                       t0=math.pi * 1.05, t1=math.pi * 1.95)), (40, 30, 28),
               max(1.5, 0.02 * b))
        brow = ellipse_points(cx, eye_y - 0.08 * b, 0.32 * a, 0.1 * b, n=14, t0=math.pi * 1.1,
                              t1=math.pi * 1.9)
        stroke(rgba, at(brow), dark, max(2.0, 0.045 * b))
    # Nose: a shadowed side, the tip, nostrils.
    shadow = skin.region(tone, "shadow") * 1.3
    stroke(rgba, at([[0.1 * a, 0.0], [0.14 * a, 0.2 * b], [0.17 * a, 0.3 * b]]), shadow,
           max(2.0, 0.06 * a))
    for side in (-1, 1):
        fill(rgba, None, at(ellipse_points(side * 0.1 * a, 0.34 * b, 0.07 * a, 0.035 * b)),
             skin.region(tone, "shadow") * 0.8, 0)
    # Mouth: upper and lower lip and the dark line between.
    lip = np.asarray(person.lip_rgb, np.float64)
    mouth_y = 0.55 * b
    fill(rgba, None, at(ellipse_points(0, mouth_y + 0.03 * b, 0.3 * a, 0.06 * b, t0=0,
                                       t1=math.pi)), lip, 0)
    fill(rgba, None, at(ellipse_points(0, mouth_y + 0.005 * b, 0.32 * a, 0.05 * b,
                                       t0=math.pi, t1=2 * math.pi)), lip * 0.9, 0)
    stroke(rgba, at([[-0.31 * a, mouth_y], [0, mouth_y + 0.012 * b], [0.31 * a, mouth_y]]),
           lip * 0.45, max(1.0, 0.018 * b))
    if person.glasses:
        for side in (-1, 1):
            pts = ellipse_points(side * eye_x, eye_y, 0.4 * a, 0.17 * b, n=28)
            stroke(rgba, at(pts), (30, 30, 34), max(1.5, 0.025 * b), closed=True)
        stroke(rgba, at([[-0.05 * a, eye_y], [0.05 * a, eye_y]]), (30, 30, 34), 1.5)


def draw_torso(rgb: np.ndarray, label: np.ndarray, person: Person, tone: np.ndarray,
               face: tuple[float, float], s: float, sleeves: str, light: np.ndarray,
               rng: np.random.Generator, skin_value: int = FACE_SKIN,
               arm_value: int = ARM_SKIN, key: np.ndarray | None = None) -> None:
    """Neck, shirt and the user's left arm (image right) into ``rgb`` and ``label``."""
    fx, fy = face
    hgt, wid = rgb.shape[:2]
    layer = np.zeros((hgt, wid, 4), np.uint8)
    chin = fy + person.face_height_m / 2 * s
    neck_tone = skin.region(tone, "face") * 0.92
    fill(layer, label, [[fx - NECK_HALF_M * s, chin - 0.04 * s],
                        [fx + NECK_HALF_M * s, chin - 0.04 * s],
                        [fx + NECK_HALF_M * 1.15 * s, chin + 0.1 * s],
                        [fx - NECK_HALF_M * 1.15 * s, chin + 0.1 * s]], neck_tone, skin_value)
    shirt = np.asarray(person.shirt_rgb, np.float64)
    sy = fy + SHOULDER_DROP_M * s
    bottom = fy + 1.2 * s
    body = np.vstack([
        [[fx - NECK_HALF_M * 1.2 * s, sy - 0.04 * s]],
        ellipse_points(fx - SHOULDER_HALF_M * s + 0.06 * s, sy + 0.03 * s, 0.06 * s, 0.06 * s,
                       n=10, t0=-math.pi / 2, t1=-math.pi),
        [[fx - (SHOULDER_HALF_M + 0.01) * s, bottom], [fx + (SHOULDER_HALF_M + 0.01) * s, bottom]],
        ellipse_points(fx + SHOULDER_HALF_M * s - 0.06 * s, sy + 0.03 * s, 0.06 * s, 0.06 * s,
                       n=10, t0=0, t1=-math.pi / 2),
        [[fx + NECK_HALF_M * 1.2 * s, sy - 0.04 * s]],
    ])
    fill(layer, label, body, shirt, CLOTHING)
    # Neckline showing skin, then the collar seam.
    neckline = [[fx - NECK_HALF_M * 1.1 * s, sy - 0.04 * s], [fx, sy + 0.05 * s],
                [fx + NECK_HALF_M * 1.1 * s, sy - 0.04 * s]]
    fill(layer, label, neckline, neck_tone * 0.95, skin_value)
    stroke(layer, neckline, shirt * 0.7, max(2, 0.012 * s))
    # The left arm hangs by the body: sleeve, then bare skin below a short sleeve.
    top = np.array([fx + (SHOULDER_HALF_M - 0.03) * s, sy + 0.04 * s])
    elbow = np.array([fx + (SHOULDER_HALF_M + 0.02) * s, sy + 0.32 * s])
    hand = np.array([fx + (SHOULDER_HALF_M - 0.02) * s, sy + 0.62 * s])
    arm_w = 0.085 * s
    cut = top + (elbow - top) * (0.45 if sleeves == "short" else 2.0)
    if sleeves == "short":
        _capsule(layer, label, cut, elbow, arm_w * 0.85, skin.region(tone, "forearm"), arm_value)
        _capsule(layer, label, elbow, hand, arm_w * 0.75, skin.region(tone, "forearm"), arm_value)
        _capsule(layer, label, top, cut, arm_w * 1.05, shirt * 0.92, CLOTHING)
    else:
        _capsule(layer, label, top, elbow, arm_w, shirt * 0.92, CLOTHING)
        _capsule(layer, label, elbow, hand, arm_w * 0.9, shirt * 0.92, CLOTHING)
    shaded = apply_shading(layer[..., :3], layer[..., 3], light, sigma=0.05 * s, strength=0.3,
                           scale=4, key=key)
    textures.apply(shaded, textures.fabric(hgt, wid, rng, weave=CLOTH_WEAVE))
    composite(rgb, shaded, layer[..., 3])


def _capsule(canvas, label, a, b, width, colour, value) -> None:
    p, q = tuple(fix(a)), tuple(fix(b))
    cv2.line(canvas, p, q, (*map(float, colour), 255.0), max(1, int(round(width))), cv2.LINE_AA,
             SHIFT)
    if label is not None:
        cv2.line(label, p, q, value, max(1, int(round(width))), cv2.LINE_8, SHIFT)


def composite(dst: np.ndarray, rgb: np.ndarray, alpha: np.ndarray) -> None:
    """Composite premultiplied colour ``rgb`` with coverage ``alpha`` over ``dst`` in place.

    Drawing (r, g, b, 255) with LINE_AA on a zero RGBA canvas leaves premultiplied colour: an
    edge pixel of coverage c holds (c r, c g, c b, c 255).
    """
    inv = cv2.cvtColor(cv2.bitwise_not(alpha), cv2.COLOR_GRAY2RGB)
    cv2.multiply(dst, inv, dst=dst, scale=1 / 255)
    cv2.add(dst, rgb, dst=dst)


def paste_sprite(rgb: np.ndarray, label: np.ndarray | None, sprite: Sprite,
                 at: tuple[int, int]) -> None:
    """Composite ``sprite`` with its origin at pixel ``at``, clipped to the image."""
    x0, y0 = at[0] - sprite.origin[0], at[1] - sprite.origin[1]
    h, w = sprite.label.shape
    X0, Y0 = max(x0, 0), max(y0, 0)
    X1, Y1 = min(x0 + w, rgb.shape[1]), min(y0 + h, rgb.shape[0])
    if X1 <= X0 or Y1 <= Y0:
        return
    src = np.s_[Y0 - y0:Y1 - y0, X0 - x0:X1 - x0]
    composite(rgb[Y0:Y1, X0:X1], sprite.rgba[src][..., :3], sprite.rgba[src][..., 3])
    if label is not None:
        sl = sprite.label[src]
        np.copyto(label[Y0:Y1, X0:X1], sl, where=sl > 0)
