"""Real and twin side by side, as JPEG strips for the report.

A pair's strip shows the real frame at the real loss beside the twin's frame at that frame (and
the twin's own loss, where it is elsewhere), each with the target box (green) and the tracker's
answer (red cross); a clip's strip puts real frames over the twin's at a few frames across the
clip. The twin's frames are kept as small JPEGs while it renders (:func:`thumbnail`), so a long
clip costs little memory.
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np

#: Panel size [px]: half the 640x480 frame, and JPEG quality of thumbnails and strips.
PANEL_W, PANEL_H, JPEG_QUALITY = 320, 240, 85
#: Frames a clip's strip shows, spread over its judged frames.
CLIP_PANELS = 4
BOX_RGB, ANSWER_RGB, TEXT_RGB = (40, 220, 60), (255, 40, 40), (255, 255, 0)


def _encode(rgb: np.ndarray) -> bytes:
    ok, buf = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR),
                           [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
    if not ok:
        raise RuntimeError("OpenCV could not encode a JPEG")
    return buf.tobytes()


def thumbnail(rgb: np.ndarray) -> bytes:
    """A frame as a PANEL_W x PANEL_H JPEG."""
    return _encode(cv2.resize(rgb, (PANEL_W, PANEL_H), interpolation=cv2.INTER_AREA))


def _decode(jpeg: bytes) -> np.ndarray:
    bgr = cv2.imdecode(np.frombuffer(jpeg, np.uint8), cv2.IMREAD_COLOR)
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


def panel(frame: np.ndarray | bytes, label: str, box: np.ndarray | None = None,
          answer: np.ndarray | None = None) -> np.ndarray:
    """One labelled panel: a 640x480 frame (or a thumbnail's JPEG) with ``box`` (x, y, w, h)
    and ``answer`` (x, y) drawn, both in 640x480 pixels."""
    img = _decode(frame) if isinstance(frame, bytes) else \
        cv2.resize(frame, (PANEL_W, PANEL_H), interpolation=cv2.INTER_AREA)
    img = np.ascontiguousarray(img)
    s = PANEL_W / 640.0
    if box is not None and np.isfinite(box).all():
        x, y, w, h = (np.asarray(box, float) * s).round().astype(int)
        cv2.rectangle(img, (x, y), (x + w, y + h), BOX_RGB, 1, cv2.LINE_AA)
    if answer is not None and np.isfinite(answer).all():
        cx, cy = (np.asarray(answer, float) * s).round().astype(int)
        cv2.drawMarker(img, (cx, cy), ANSWER_RGB, cv2.MARKER_CROSS, 14, 2, cv2.LINE_AA)
    cv2.putText(img, label, (6, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, TEXT_RGB, 1, cv2.LINE_AA)
    return img


def pair_strip(real_frames: Sequence[np.ndarray], twin_thumbs: Sequence[bytes],
               real: dict, twin: dict, real_lost_at: int | None,
               twin_lost_at: int | None) -> bytes | None:
    """The strip of one tracker on one clip (None when neither run lost the hand). ``real`` and
    ``twin``: ``boxes`` (N, 4) and ``centroids`` (N, 2) of that side."""
    at = real_lost_at if real_lost_at is not None else twin_lost_at
    if at is None:
        return None
    real_tag = "real loss" if real_lost_at is not None else "real (kept)"
    panels = [panel(real_frames[at], f"{real_tag} #{at}", real["boxes"][at],
                    real["centroids"][at]),
              panel(twin_thumbs[at], f"twin #{at}", twin["boxes"][at], twin["centroids"][at])]
    if twin_lost_at is not None and twin_lost_at != at:
        panels.append(panel(twin_thumbs[twin_lost_at], f"twin loss #{twin_lost_at}",
                            twin["boxes"][twin_lost_at], twin["centroids"][twin_lost_at]))
    return _encode(np.hstack(panels))


def clip_strip(real_frames: Sequence[np.ndarray], twin_thumbs: Sequence[bytes],
               real_boxes: np.ndarray, twin_boxes: np.ndarray, judged: np.ndarray,
               start: int) -> bytes:
    """Real frames (top) over the twin's (bottom) at CLIP_PANELS judged frames from ``start``,
    each with its target box."""
    frames = np.flatnonzero(np.asarray(judged, bool)[start:]) + start
    picks = frames[np.linspace(0, len(frames) - 1, min(CLIP_PANELS, len(frames))).round()
                   .astype(int)]
    top = [panel(real_frames[k], f"real #{k}", real_boxes[k]) for k in picks]
    bottom = [panel(twin_thumbs[k], f"twin #{k}", twin_boxes[k]) for k in picks]
    return _encode(np.vstack([np.hstack(top), np.hstack(bottom)]))
