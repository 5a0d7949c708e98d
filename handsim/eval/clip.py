"""Writing clips: the video, its ground truth as CSV (:mod:`~.truthfile`), and a contact sheet."""

from __future__ import annotations

import csv
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np

from handsim.errors import HandsimError
from handsim.eval.masks import save_masks
from handsim.eval.truthfile import TRUTH_HEADER, truth_row

#: Contact sheet: thumbnails per row, rows, thumbnail width [px].
SHEET_COLS, SHEET_ROWS, THUMB_W = 4, 3, 320


def open_video(path: Path, fps: float, size: tuple[int, int]) -> cv2.VideoWriter:
    """An mp4v writer (OpenCV's wheels carry no H.264 encoder); errors name the problem."""
    if not path.parent.exists():
        raise HandsimError(f"cannot write {path}: folder {path.parent} does not exist")
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, size)
    if not writer.isOpened():
        raise HandsimError(f"cannot write video {path}: use a .mp4 name in a writable folder")
    return writer


def contact_sheet(frames: list[tuple[int, np.ndarray]]) -> np.ndarray:
    """A grid of labelled RGB thumbnails."""
    thumbs = []
    for index, img in frames:
        h = int(round(img.shape[0] * THUMB_W / img.shape[1]))
        t = cv2.resize(img, (THUMB_W, h), interpolation=cv2.INTER_AREA)
        cv2.putText(t, f"#{index}", (6, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.55, (255, 255, 0), 1,
                    cv2.LINE_AA)
        thumbs.append(t)
    blank = np.zeros_like(thumbs[0])
    while len(thumbs) % SHEET_COLS:
        thumbs.append(blank)
    rows = [np.hstack(thumbs[i:i + SHEET_COLS]) for i in range(0, len(thumbs), SHEET_COLS)]
    return np.vstack(rows)


def sheet_frames(n_frames: int) -> set[int]:
    """Frame indices shown on the contact sheet: evenly spaced over the clip."""
    k = SHEET_COLS * SHEET_ROWS
    return {int(round(i * (n_frames - 1) / max(k - 1, 1))) for i in range(min(k, n_frames))}


def render_clip(env, seed: int, out: Path, truth: Path, preview: Path | None,
                progress: Callable[[int], None] | None = None, frames_dir: Path | None = None,
                masks: Path | None = None) -> dict:
    """Roll ``env`` through its scenario, writing video, truth CSV and optional contact sheet.

    ``frames_dir`` also receives every frame as a lossless PNG (``000000.png`` ...) and
    ``masks`` the hand masks (:func:`handsim.eval.masks.save_masks`), for exact scoring.

    The action each step is the previous frame's true centroid (or the image centre), so the
    clip is the scenario's, whatever tracker may later watch it.
    """
    scenario = env.unwrapped.scenario
    for p in (truth, preview, masks, frames_dir):
        if p is not None and not p.parent.exists():
            raise HandsimError(f"cannot write {p}: folder {p.parent} does not exist")
    if frames_dir is not None:
        frames_dir.mkdir(exist_ok=True)
    hand_masks = []
    writer = open_video(out, scenario.camera.fps, (env.observation_space.shape[1],
                                                   env.observation_space.shape[0]))
    shown, picked = sheet_frames(scenario.frames), []
    over_face = 0
    try:
        with truth.open("w", newline="") as fh:
            rows = csv.writer(fh)
            rows.writerow(TRUTH_HEADER)
            obs, info = env.reset(seed=seed)
            for frame in range(scenario.frames):
                if frame:
                    c = info["hand_centroid"]
                    action = c if np.all(np.isfinite(c)) else np.array([320.0, 240.0])
                    obs, _, _, _, info = env.step(action.astype(np.float32))
                bgr = cv2.cvtColor(obs, cv2.COLOR_RGB2BGR)
                writer.write(bgr)
                if frames_dir is not None:
                    cv2.imwrite(str(frames_dir / f"{frame:06d}.png"), bgr)
                if masks is not None:
                    hand_masks.append(env.unwrapped.ground_truth()[0])
                rows.writerow(truth_row(frame, info))
                fh.flush()
                over_face += info["over_face"]
                if frame in shown:
                    picked.append((frame, obs))
                if progress:
                    progress(1)
    finally:
        writer.release()
    if masks is not None:
        save_masks(masks, hand_masks)
    if preview is not None:
        if not cv2.imwrite(str(preview), cv2.cvtColor(contact_sheet(picked), cv2.COLOR_RGB2BGR)):
            raise HandsimError(f"cannot write contact sheet {preview}: use a .png name")
    return {"frames": scenario.frames, "over_face_frames": over_face,
            "seconds": scenario.frames / scenario.camera.fps}


__all__ = ["render_clip", "contact_sheet"]
