"""Failure strips: where a tracker lost the hand, as a strip of frames and a short looping clip.

While a sequence runs (:func:`handsim.eval.scoring.sequence.run_sequence`), a :class:`FrameLog`
keeps a half-size JPEG of each frame, the truth (hand centroid, box and the convex hull of its
visible pixels) and every tracker's centroid and box: cheap beside the render, and no frame is
rendered twice. When the sequence is done, :func:`pictures` draws, for each run that lost the
hand, a strip of frames around its first loss (``.jpg``) and a looping clip of it (animated
``.webp``), truth in green and the tracker in magenta; the worker returns their bytes and the
bench writes them into ``failures/`` beside ``results.json`` (:func:`write`). Their pixels are
a function of the sequence, seed and trackers only.
"""

from __future__ import annotations

import io
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

import cv2
import numpy as np

from handsim.eval.formats.outputs import atomic

#: The folder of strips and clips beside results.json, and their suffixes.
FAILURES = "failures"
STRIP, CLIP = ".jpg", ".webp"
#: Frames are kept at half size [px] (an integer downscale, the fast path of INTER_AREA).
LOG_SIZE = (320, 240)
LOG_JPEG_QUALITY = 90  # [0-100] of the kept frames: drawn over and re-encoded once more
#: The strip: frames at these offsets from the first loss, each panel PANEL [px] (6 x 200 px
#: fit a 1280 px page), under a band of LABEL_BAND px naming the run.
STRIP_OFFSETS = (-12, -6, -3, 0, 3, 8)
PANEL = (200, 150)
LABEL_BAND = 22
STRIP_JPEG_QUALITY = 75
#: The clip: every frame from CLIP_BEFORE before the loss to CLIP_AFTER after, at CLIP_SIZE
#: [px], CLIP_MS per frame (a third of real time at 30 fps: the loss is easier to see).
CLIP_BEFORE, CLIP_AFTER = 15, 8
CLIP_SIZE = (240, 180)
CLIP_MS = 100
CLIP_QUALITY = 45  # [0-100] lossy WebP: small files, the overlays stay readable
WEBP_METHOD = 4  # libwebp's speed/size trade-off (0 fast .. 6 small)
#: Colours (RGB): the truth, the tracker, the loss.
TRUTH, TRUTH_BOX, OUTPUT, LOSS = (40, 230, 40), (20, 140, 20), (255, 40, 255), (255, 40, 40)
FONT = cv2.FONT_HERSHEY_SIMPLEX


class FrameLog:
    """What the strips need of one sequence, captured as it runs (an ``Observer``)."""

    def __init__(self) -> None:
        self.jpegs: dict[int, bytes] = {}
        self.truth: dict[int, tuple] = {}  # k: (centroid, box, hull [full-size px] or None)
        self.outputs: dict[str, dict[int, tuple]] = {}  # name: {k: (centroid, box)}

    def frame(self, k: int, obs: np.ndarray, info: Mapping, env) -> None:
        small = cv2.resize(obs, LOG_SIZE, interpolation=cv2.INTER_AREA)
        ok, buf = cv2.imencode(".jpg", cv2.cvtColor(small, cv2.COLOR_RGB2BGR),
                               [cv2.IMWRITE_JPEG_QUALITY, LOG_JPEG_QUALITY])
        self.jpegs[k] = buf.tobytes()
        self.truth[k] = (tuple(info["hand_centroid"]), tuple(int(v) for v in info["hand_bbox"]),
                         env.hand_hull())

    def output(self, name: str, k: int, result) -> None:
        self.outputs.setdefault(name, {})[k] = (tuple(result.centroid), tuple(result.box))

    def image(self, k: int, size: tuple[int, int]) -> np.ndarray:
        """Frame ``k`` (RGB) at ``size`` (w, h) with the truth and nothing else drawn."""
        bgr = cv2.imdecode(np.frombuffer(self.jpegs[k], np.uint8), cv2.IMREAD_COLOR)
        return cv2.resize(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), size,
                          interpolation=cv2.INTER_AREA)


def stem(sequence: str, seed, tracker: str) -> str:
    """The file name (without suffix) of a run's strip and clip: one safe path component."""
    safe = f"{sequence}-{seed}-{tracker}".replace("/", "_").replace(":", ".")
    return re.sub(r"[^A-Za-z0-9._=,@+-]", "_", safe)


def lost(run: Mapping) -> bool:
    """A run that lost the hand (a failed run raised instead: its line says why)."""
    return run.get("lost_at") is not None and not run.get("failed")


def _ascii(text: str) -> str:
    return text.encode("ascii", "replace").decode()


def _point(p, scale: float) -> tuple[int, int] | None:
    if p is None or not np.all(np.isfinite(p)):
        return None
    return int(round(p[0] * scale)), int(round(p[1] * scale))


def _box(img: np.ndarray, box, scale: float, colour, width: int) -> None:
    if box is None or not np.all(np.isfinite(box)) or box[2] <= 0 or box[3] <= 0:
        return
    x, y, w, h = (v * scale for v in box)
    cv2.rectangle(img, (int(round(x)), int(round(y))), (int(round(x + w)), int(round(y + h))),
                  colour, width, cv2.LINE_AA)


def draw(img: np.ndarray, log: FrameLog, name: str, k: int, scale: float) -> np.ndarray:
    """Frame ``k``'s truth (hull outline, box, centroid cross) and ``name``'s output (box and
    dot) on ``img`` (the frame at ``scale`` of full size), in place."""
    centroid, box, hull = log.truth[k]
    _box(img, box, scale, TRUTH_BOX, 1)
    if hull is not None:
        pts = np.round(hull.reshape(-1, 2) * scale).astype(np.int32)
        cv2.polylines(img, [pts], True, TRUTH, 1, cv2.LINE_AA)
    c = _point(centroid, scale)
    if c is not None:
        cv2.drawMarker(img, c, TRUTH, cv2.MARKER_CROSS, 9, 2)
    got = log.outputs.get(name, {}).get(k)
    if got is not None:
        _box(img, got[1], scale, OUTPUT, 1)
        p = _point(got[0], scale)
        if p is not None:
            cv2.circle(img, p, 4, (255, 255, 255), -1, cv2.LINE_AA)
            cv2.circle(img, p, 3, OUTPUT, -1, cv2.LINE_AA)
    return img


def _label(img: np.ndarray, text: str, at: tuple[int, int], colour=(255, 255, 255)) -> None:
    """White (or ``colour``) text on a dark backing, readable over any frame."""
    (w, h), base = cv2.getTextSize(text, FONT, 0.4, 1)
    x, y = at
    cv2.rectangle(img, (x - 2, y - h - 3), (x + w + 2, y + base), (0, 0, 0), -1)
    cv2.putText(img, text, (x, y), FONT, 0.4, colour, 1, cv2.LINE_AA)


def _frames(run: Mapping, offsets: Sequence[int], log: FrameLog) -> list[int]:
    """The frames at ``offsets`` from the loss that the run has (from its start), in order."""
    at, first, last = run["lost_at"], run["start"], max(log.jpegs)
    return sorted({min(max(at + d, first), last) for d in offsets})


def title(run: Mapping) -> str:
    return (f"{run['sequence']}  seed {run.get('seed')}  {run['tracker']}: lost at frame "
            f"{run['lost_at']} ({run.get('lost_cause') or 'other'}), tracked "
            f"{run['tracked_frames']} of {run['judged_frames']}")


def strip(run: Mapping, log: FrameLog) -> np.ndarray:
    """(H, W, 3) RGB: the run's frames around its loss side by side, labelled."""
    w, h = PANEL
    scale = w / 640
    frames = _frames(run, STRIP_OFFSETS, log)
    out = np.full((LABEL_BAND + h, w * len(frames), 3), 24, np.uint8)
    cv2.putText(out, _ascii(title(run)), (6, LABEL_BAND - 7), FONT, 0.45, (235, 235, 235), 1,
                cv2.LINE_AA)
    for i, k in enumerate(frames):
        panel = draw(log.image(k, PANEL), log, run["tracker"], k, scale)
        d = k - run["lost_at"]
        _label(panel, f"frame {k}" + (f" ({d:+d})" if d else " LOST"), (5, 14),
               LOSS if d >= 0 else (255, 255, 255))
        if d == 0:
            cv2.rectangle(panel, (0, 0), (w - 1, h - 1), LOSS, 3)
        out[LABEL_BAND:, i * w:(i + 1) * w] = panel
    return out


def clip(run: Mapping, log: FrameLog) -> list[np.ndarray]:
    """The clip's frames (RGB at CLIP_SIZE), from before the loss to after it, labelled."""
    at = run["lost_at"]
    first, last = max(at - CLIP_BEFORE, run["start"]), min(at + CLIP_AFTER, max(log.jpegs))
    scale = CLIP_SIZE[0] / 640
    out = []
    for k in range(first, last + 1):
        img = draw(log.image(k, CLIP_SIZE), log, run["tracker"], k, scale)
        _label(img, f"{_ascii(run['tracker'])[:24]}  frame {k}", (5, 14))
        if k >= at:
            _label(img, "LOST" if k == at else f"lost +{k - at}", (5, CLIP_SIZE[1] - 6), LOSS)
            cv2.rectangle(img, (0, 0), (CLIP_SIZE[0] - 1, CLIP_SIZE[1] - 1), LOSS, 2)
        out.append(img)
    return out


def encode_jpeg(rgb: np.ndarray, quality: int = STRIP_JPEG_QUALITY) -> bytes:
    ok, buf = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR),
                           [cv2.IMWRITE_JPEG_QUALITY, quality])
    return buf.tobytes()


def encode_webp(frames: Sequence[np.ndarray]) -> bytes:
    """An animated WebP that loops forever (Pillow; deterministic for the same frames)."""
    from PIL import Image

    images = [Image.fromarray(f) for f in frames]
    buf = io.BytesIO()
    images[0].save(buf, "WEBP", save_all=True, append_images=images[1:], duration=CLIP_MS,
                   loop=0, quality=CLIP_QUALITY, method=WEBP_METHOD)
    return buf.getvalue()


def pictures(runs: Sequence[Mapping], log: FrameLog) -> dict[str, bytes]:
    """``{file name: bytes}``: a strip and a clip for each run of ``runs`` that lost the hand."""
    files = {}
    for run in runs:
        if lost(run) and log.jpegs:
            name = stem(run["sequence"], run.get("seed"), run["tracker"])
            files[name + STRIP] = encode_jpeg(strip(run, log))
            files[name + CLIP] = encode_webp(clip(run, log))
    return files


def write(out: Path, runs: Sequence[Mapping], files: Mapping[str, bytes]) -> None:
    """Write a finished job's pictures into ``out/failures`` (each atomically) and remove any
    left there for its runs that did not lose the hand."""
    folder = out / FAILURES
    folder.mkdir(exist_ok=True)
    for name, data in files.items():
        with atomic(folder / name) as tmp:
            tmp.write_bytes(data)
    for run in runs:
        name = stem(run["sequence"], run.get("seed"), run["tracker"])
        for suffix in (STRIP, CLIP):
            if name + suffix not in files:
                (folder / (name + suffix)).unlink(missing_ok=True)


def clear(out: Path) -> None:
    """Remove the strips and clips of a replaced run (``--force``)."""
    folder = out / FAILURES
    if folder.is_dir():
        for path in folder.iterdir():
            if path.suffix in (STRIP, CLIP) and path.is_file():
                path.unlink()
