"""Tracking a camera, a network stream, a video file or a folder, writing the trajectory as it goes.

One CSV row per frame, ``frame,t_ms,cx,cy,x,y,w,h,lost,n_points``, flushed as it is written so
that an interrupted run keeps every row it produced. ``t_ms`` is the frame's time: wall clock
since the first frame for a camera or a stream, frame number / fps for files. With a live view,
files play at their own frame rate (without one they run as fast as the tracker goes). While
the tracker waits for a hand (``init="auto"``) the position fields are empty and ``lost`` is 1.
"""

from __future__ import annotations

import csv
import os
import time
from dataclasses import dataclass
from pathlib import Path

import cv2

import tracker as registry
from tracker.api import MIN_FRAME_PX, check_box, check_result
from tracker.live.autostart import AutoStart
from tracker.live.capture import opencv_name
from tracker.live.draw import annotate
from tracker.live.sources import SourceError, open_source
from tracker.live.status import frame_status
from tracker.live.stream import Reconnect

HEADER = ("frame", "t_ms", "cx", "cy", "x", "y", "w", "h", "lost", "n_points")


@dataclass(frozen=True)
class Summary:
    source: str
    frames: int
    tracked: int
    ms_per_frame: float
    interrupted: bool
    ended: str = "source ended"  # why the frames stopped, when not interrupted

    def line(self) -> str:
        end = "interrupted" if self.interrupted else self.ended
        return (f"{self.frames} frames ({end}), {self.tracked} tracked, "
                f"{self.ms_per_frame:.2f} ms/frame tracker time")


def _row(frame: int, t_ms: float, result, waiting: bool) -> list[str]:
    if waiting or result is None:
        return [str(frame), f"{t_ms:.1f}", "", "", "", "", "", "", "1", "0"]
    cx, cy = result.centroid
    x, y, w, h = result.box
    return [str(frame), f"{t_ms:.1f}", f"{cx:.2f}", f"{cy:.2f}", f"{x:.1f}", f"{y:.1f}",
            f"{w:.1f}", f"{h:.1f}", str(int(result.lost)), str(len(result.points))]


def track(source: str, out: Path, tracker: str = registry.DEFAULT, init: str | tuple = "auto",
          video: Path | None = None, view: object = None, params: dict | None = None,
          announce=print, reconnect: Reconnect | None = None) -> Summary:
    """Run ``tracker`` on ``source``; ``view`` is a :class:`tracker.live.view.ViewServer` or None.

    Raises ``SourceError`` or ``ValueError`` (one line each) before any file is created. The
    CSV is written in place as frames come (to be read while running); the annotated video
    under a temporary name, renamed to ``video`` when the run ends. A stream that drops is
    reopened as ``reconnect`` says, each attempt announced (and shown on the view's page).
    """
    t = registry.make(tracker, **(params or {}))

    def say(line: str) -> None:
        announce(line)
        if view is not None:
            view.update(note=line)

    src = open_source(source, reconnect, say)
    partial = None
    try:
        announce(src.describe())
        if view is not None:
            view.update(tracker=tracker, source=src.describe())
        size = src.size
        if min(size) < MIN_FRAME_PX:
            raise SourceError(f"{src.name} is {size[0]}x{size[1]}: trackers need frames of at "
                              f"least {MIN_FRAME_PX}x{MIN_FRAME_PX} px")
        start_box = None
        if init != "auto":
            start_box = check_box(init, (size[1], size[0], 3))
        for p in (out, video):
            if p is not None and not Path(p).parent.exists():
                raise SourceError(f"cannot write {p}: folder {Path(p).parent} does not exist")
        writer = None
        if video is not None:
            partial = _partial_name(Path(video))
            writer = cv2.VideoWriter(opencv_name(partial), cv2.VideoWriter_fourcc(*"mp4v"),
                                     src.fps, size)
            if not writer.isOpened():
                raise SourceError(f"cannot write video {video}: use a .mp4 name")
        auto = AutoStart(size, src.fps) if init == "auto" else None
        summary = _loop(src, t, tracker, out, auto, start_box, writer, view)
        if partial is not None:  # whole up to the last frame tracked, interrupted or not
            partial.replace(video)
        return summary
    finally:
        src.close()
        if partial is not None:
            partial.unlink(missing_ok=True)


def _partial_name(path: Path) -> Path:
    """Where the annotated video is written until it is complete (OpenCV needs the suffix)."""
    return path.with_name(f".{path.stem}.partial-{os.getpid()}{path.suffix}")


def _loop(src, t, name: str, out: Path, auto, start_box, writer, view) -> Summary:
    frames = tracked = 0
    spent = 0.0
    interrupted = False
    waiting = auto is not None
    result = None
    t0 = time.perf_counter()
    try:
        with Path(out).open("w", newline="") as fh:
            rows = csv.writer(fh)
            rows.writerow(HEADER)
            fh.flush()
            try:
                for frame in src.frames():
                    if frame.shape[:2] != (src.size[1], src.size[0]):
                        raise SourceError(f"frame {frames} is {frame.shape[1]}x"
                                          f"{frame.shape[0]}, the source started at "
                                          f"{src.size[0]}x{src.size[1]}")
                    t_ms = ((time.perf_counter() - t0) * 1e3 if src.live
                            else frames / src.fps * 1e3)
                    c0 = time.perf_counter()
                    if waiting:
                        if auto.update(frame):
                            result, waiting = check_result(name, t.init(frame, auto.box)), False
                    elif result is None:
                        result = check_result(name, t.init(frame, start_box))
                    else:
                        result = check_result(name, t.update(frame))
                        if result.lost and auto is not None and not t.recovers:
                            auto.reset()
                            waiting = True
                    spent += time.perf_counter() - c0
                    tracked += int(not waiting and not result.lost)
                    rows.writerow(_row(frames, t_ms, result, waiting))
                    fh.flush()
                    frames += 1
                    if writer is not None or view is not None:
                        img = annotate(frame, None if waiting else result,
                                       auto.box if waiting else None,
                                       f"#{frames - 1} {'waiting' if waiting else ''}")
                        if writer is not None:
                            writer.write(cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
                        if view is not None:
                            view.publish(img, **frame_status(frames, result, waiting))
                            if not src.live:  # play files at their own pace
                                lag = frames / src.fps - (time.perf_counter() - t0)
                                if lag > 0:
                                    time.sleep(lag)
            except KeyboardInterrupt:
                interrupted = True
    finally:
        if writer is not None:
            writer.release()
    return Summary(src.name, frames, tracked, spent / max(frames, 1) * 1e3, interrupted,
                   src.ended)


def parse_init(text: str) -> str | tuple[float, float, float, float]:
    """``auto`` or ``x,y,w,h``; ``ValueError`` otherwise."""
    if text == "auto":
        return "auto"
    parts = text.split(",")
    try:
        box = tuple(float(p) for p in parts)
    except ValueError:
        box = ()
    if len(box) != 4:
        raise ValueError(f"--init must be 'auto' or x,y,w,h in pixels, got {text!r}")
    return box


__all__ = ["track", "parse_init", "Summary", "HEADER"]
