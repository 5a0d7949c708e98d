"""Writing clips: the video, its ground truth as CSV (:mod:`~handsim.eval.formats.truth_csv`), and
a contact sheet."""

from __future__ import annotations

import contextlib
import csv
from collections.abc import Callable, Iterator
from pathlib import Path

import cv2
import numpy as np

from handsim.errors import HandsimError
from handsim.eval.formats.hands_csv import HANDS_HEADER, hands_rows
from handsim.eval.formats.masks import MaskWriter
from handsim.eval.formats.outputs import atomic
from handsim.eval.formats.truth_csv import KEYPOINT_HEADER, TRUTH_HEADER, keypoint_row, truth_row
from handsim.io.opencv_paths import opencv_name

#: Contact sheet: thumbnails per row, rows, thumbnail width [px].
SHEET_COLS, SHEET_ROWS, THUMB_W = 4, 3, 320


def open_video(path: Path, fps: float, size: tuple[int, int]) -> cv2.VideoWriter:
    """An mp4v writer (OpenCV's wheels carry no H.264 encoder); errors name the problem."""
    writer = cv2.VideoWriter(opencv_name("video", path), cv2.VideoWriter_fourcc(*"mp4v"), fps,
                             size)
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


def rollout(env, seed: int) -> Iterator[tuple[int, np.ndarray, dict]]:
    """(frame index, observation, info) of ``env``'s whole scenario from ``seed``.

    The action each step is the previous frame's true centroid (or the image centre), so the
    clip is the scenario's, whatever tracker may later watch it.
    """
    h, w = env.observation_space.shape[:2]
    obs, info = env.reset(seed=seed)
    for frame in range(env.unwrapped.scenario.frames):
        if frame:
            c = info["hand_centroid"]
            action = c if np.all(np.isfinite(c)) else np.array([w / 2, h / 2])
            obs, _, _, _, info = env.step(np.asarray(action, np.float32))
        yield frame, obs, info


def render_clip(env, seed: int, out: Path, truth: Path, preview: Path | None,
                progress: Callable[[int], None] | None = None, frames_dir: Path | None = None,
                masks: Path | None = None, keypoints: Path | None = None,
                hands: Path | None = None) -> dict:
    """Roll ``env`` through its scenario, writing video, truth CSV and optional contact sheet.

    ``frames_dir`` (a new or empty folder) also receives every frame as a lossless PNG
    (``000000.png`` ...) and ``masks`` the hand masks
    (:class:`handsim.eval.formats.masks.MaskWriter`, streamed), for exact scoring; ``keypoints``
    the 21 hand keypoints per frame (CSV, see
    :data:`~handsim.eval.formats.truth_csv.KEYPOINT_HEADER`), for pose estimators; ``hands``
    both hands' landmarks (:mod:`~handsim.eval.formats.hands_csv`) in a scenario with the
    other hand, whose masks then also go into ``masks`` (its ``other`` array). Every output is
    written under a temporary name and renamed into place once the whole clip is rendered: an
    interrupted render leaves no output at all. The frames are :func:`rollout`'s. A name OpenCV
    cannot take (:mod:`handsim.io.opencv_paths`) is refused before anything is written.
    """
    for what, path in (("video", out), ("frames folder", frames_dir), ("preview", preview)):
        if path is not None:
            opencv_name(what, path)
    scenario = env.unwrapped.scenario
    h, w = env.observation_space.shape[:2]
    shown, picked = sheet_frames(scenario.frames), []
    over_face = 0
    with contextlib.ExitStack() as stack:
        tmp_out = stack.enter_context(atomic(out))
        tmp_truth = stack.enter_context(atomic(truth))
        tmp_frames = stack.enter_context(atomic(frames_dir)) if frames_dir else None
        tmp_masks = stack.enter_context(atomic(masks)) if masks else None
        tmp_kp = stack.enter_context(atomic(keypoints)) if keypoints else None
        two = scenario.scene.other_hand != "off"
        tmp_hands = stack.enter_context(atomic(hands)) if hands and two else None
        rows = _csv(stack, tmp_truth, TRUTH_HEADER)
        kp_rows = _csv(stack, tmp_kp, KEYPOINT_HEADER) if tmp_kp else None
        hand_rows = _csv(stack, tmp_hands, HANDS_HEADER) if tmp_hands else None
        if tmp_frames is not None:
            tmp_frames.mkdir()
        mask_writer = MaskWriter(tmp_masks, scenario.frames, (h, w), two) if masks else None
        writer = open_video(tmp_out, scenario.camera.fps, (w, h))
        try:
            for frame, obs, info in rollout(env, seed):
                bgr = cv2.cvtColor(obs, cv2.COLOR_RGB2BGR)
                writer.write(bgr)
                if tmp_frames is not None:
                    cv2.imwrite(opencv_name("frame", tmp_frames / f"{frame:06d}.png"), bgr)
                if mask_writer is not None:
                    mask_writer.write(env.unwrapped.hand_mask(),
                                      env.unwrapped.other_hand_mask() if two else None)
                rows.writerow(truth_row(frame, info))
                if kp_rows:
                    kp_rows.writerow(keypoint_row(frame, info))
                if hand_rows:
                    hand_rows.writerows(hands_rows(frame, info, scenario.scene.target))
                over_face += info["over_face"]
                if frame in shown:
                    picked.append((frame, obs))
                if progress:
                    progress(1)
        finally:
            writer.release()
            if mask_writer is not None:
                mask_writer.close()
        if preview is not None:
            with atomic(preview) as tmp_preview:
                sheet = cv2.cvtColor(contact_sheet(picked), cv2.COLOR_RGB2BGR)
                if not cv2.imwrite(opencv_name("preview", tmp_preview), sheet):
                    raise HandsimError(f"cannot write contact sheet {preview}: use a .png name")
    return {"frames": scenario.frames, "over_face_frames": over_face,
            "seconds": scenario.frames / scenario.camera.fps}


def _csv(stack: contextlib.ExitStack, path: Path, header: tuple[str, ...]):
    """A CSV writer on ``path``, closed with ``stack``, its header written."""
    rows = csv.writer(stack.enter_context(path.open("w", newline="")))
    rows.writerow(header)
    return rows


__all__ = ["render_clip", "rollout", "contact_sheet"]
