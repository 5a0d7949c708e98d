"""The simulated arm and hand over a live camera, a tracker on the composite, judged exactly.

``handtrack track --source 0 --augment SCENARIO``: the camera's first second is the plate
(:func:`handsim.io.plate.measure_plate`: the user's face, skin, shirt, exposure, noise and
light); then every camera frame is the still part of the next simulated frame, the scenario's
arm and hand are drawn over it, and the tracker runs on the composite. Each frame's CSV row says
where the tracker is and whether that is on the hand, against exact truth; the run ends (the
scenario's last frame, the source's end, or Ctrl-C) with the scenario's score, as the bench
scores a sequence. The user's face is searched for again every FACE_EVERY frames near where it
was, and smoothed, so that ``over_face`` follows a user who moves.
"""

from __future__ import annotations

import csv
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import cv2
import numpy as np

from handsim.errors import HandsimError
from handsim.eval.scoring import score
from handsim.eval.scoring.sequence import DEFAULT_CRITERION
from handsim.io.plate import measure_plate
from handsim.io.video import fit_frame
from handsim.world.scenario import Scenario
from tracker.api import check_result
from tracker.face import FaceCascade
from tracker.live.status import frame_status

#: The camera's first this many seconds are the plate the hand is matched to.
CALIBRATE_S = 1.0
#: The face is searched for every this many frames; each find moves the box this share of
#: the way (an exponential smoothing over ~1 s at 30 fps).
FACE_EVERY, FACE_FOLLOW = 10, 0.3
HEADER = ("frame", "t_ms", "cx", "cy", "x", "y", "w", "h", "lost", "n_points", "true_cx",
          "true_cy", "visible", "on_hand")
#: Truth drawn over the view: the hand's outline, and the verdict's colours (RGB).
TRUTH_COLOUR, ON_COLOUR, OFF_COLOUR = (0, 255, 0), (0, 255, 0), (255, 60, 60)


class LiveFace:
    """The user's face box in a live stream: searched near its last place, smoothed."""

    def __init__(self, box: np.ndarray) -> None:
        self.box = np.asarray(box, float)
        self.cascade = FaceCascade()
        self.k = 0

    def __call__(self, frame: np.ndarray) -> np.ndarray:
        if self.k % FACE_EVERY == 0:
            found = self.cascade.find(frame, near=self.box)
            if found is not None:
                self.box = self.box + FACE_FOLLOW * (found - self.box)
        self.k += 1
        return self.box


def augment(frames: Iterator[np.ndarray], fps: float, name: str, scenario: Scenario,
            out: Path, tracker: str, params: dict | None = None, seed: int | None = None,
            publish: Callable[[np.ndarray, dict], None] | None = None,
            criterion: str = DEFAULT_CRITERION, realtime: bool = False) -> dict:
    """Run ``tracker`` on ``scenario``'s hand over the RGB ``frames`` of source ``name``; write
    the per-frame CSV to ``out`` as it goes; return the run's score (the bench's keys) with
    ``interrupted``. ``publish`` gets each annotated frame and its status
    (:func:`tracker.live.status.frame_status`, with whether the tracker is on the true hand)
    for the live view; ``realtime`` plays a file source at ``fps``."""
    import tracker as registry
    from handsim.env import HandTrackingEnv

    t = registry.make(tracker, **(params or {}))
    calib = []
    for f in frames:
        calib.append(fit_frame(f))
        if len(calib) >= max(int(round(CALIBRATE_S * fps)), 2):
            break
    if len(calib) < 2:
        raise HandsimError(f"{name} gave {len(calib)} frame(s); the first {CALIBRATE_S:g} s are "
                           "the plate the hand is matched to")
    plate = measure_plate(calib, fps, scenario.scene, name)
    env = HandTrackingEnv(scenario, plate=plate)
    face = LiveFace(plate.track.faces[-1])
    n = scenario.frames
    rec = _Record(n)
    seed = scenario.seed if seed is None else seed
    result, start, spent, interrupted = None, None, 0.0, False
    t0 = time.perf_counter()
    with Path(out).open("w", newline="") as fh:
        rows = csv.writer(fh)
        rows.writerow(HEADER)
        try:
            for k, raw in enumerate(frames):
                if k >= n:
                    break
                live = fit_frame(raw)
                env.unwrapped.feed(live, face(live))
                if k == 0:
                    obs, info = env.reset(seed=seed)
                else:
                    action = np.clip(np.nan_to_num(result.centroid if result else (0, 0)),
                                     0, (639, 479)).astype(np.float32)
                    obs, _, _, _, info = env.step(action)
                rec.truth(k, info)
                if start is None and info["hand_visible_fraction"] >= 1.0:
                    start = k  # as the bench starts: the true box, once the hand is whole
                    result = check_result(tracker, t.init(obs, tuple(
                        int(v) for v in info["hand_bbox"])))
                elif start is not None:
                    c0 = time.perf_counter()
                    result = check_result(tracker, t.update(obs))
                    spent += time.perf_counter() - c0
                hit = rec.judge(k, env, result, criterion, start)
                rows.writerow(_row(k, (time.perf_counter() - t0) * 1e3, result, info, hit))
                fh.flush()
                if publish is not None:
                    on_true = None if hit is None else bool(rec.on_hand[k])
                    publish(_annotate(obs, env, result, hit, k, scenario.name),
                            frame_status(k + 1, result, start is None, on_true))
                if realtime:
                    lag = (k + 1) / fps - (time.perf_counter() - t0)
                    if lag > 0:
                        time.sleep(lag)
        except KeyboardInterrupt:
            interrupted = True
    if start is None:
        raise HandsimError(f"{scenario.name} over {name}: the hand was never fully in view, "
                           "so the tracker never started (a longer run, or another scenario)")
    run = rec.score(start, spent)
    return {"sequence": scenario.name, "source": name, "seed": seed, "tracker": tracker,
            "criterion": criterion, **run, "interrupted": interrupted}


class _Record:
    """The per-frame truth and verdicts a run is scored from."""

    def __init__(self, n: int) -> None:
        self.k = 0
        self.c = np.full((n, 2), np.nan)
        self.true_c = np.full((n, 2), np.nan)
        self.visible, self.over_face, self.speed, self.light = (np.zeros(n) for _ in range(4))
        self.on_hand, self.lost = np.zeros(n, bool), np.zeros(n, bool)
        self.posture: list[str] = []

    def truth(self, k: int, info: dict) -> None:
        self.k = k + 1
        self.true_c[k] = info["hand_centroid"]
        self.visible[k], self.over_face[k] = info["hand_visible_fraction"], info["over_face"]
        self.speed[k] = float(np.hypot(*info["hand_velocity"]))
        self.light[k] = info["light_gain"]
        self.posture.append(info["posture"])

    def judge(self, k: int, env, result, criterion: str, start: int | None) -> bool | None:
        if result is None or start is None:
            return None
        self.c[k], self.lost[k] = result.centroid, result.lost
        hit = True if k == start else bool(env.unwrapped.hand_contains(
            np.asarray(result.centroid, float)[None], criterion)[0])
        self.on_hand[k] = hit
        return hit and not result.lost

    def score(self, start: int, seconds: float) -> dict:
        n = self.k
        return score.score_run(start=start, centroids=self.c[:n], on_hand=self.on_hand[:n],
                               lost=self.lost[:n], truth_centroids=self.true_c[:n],
                               visible=self.visible[:n], over_face=self.over_face[:n],
                               speed=self.speed[:n], posture=self.posture[:n],
                               light=self.light[:n], seconds=seconds)


def _row(k: int, t_ms: float, result, info: dict, hit: bool | None) -> list[str]:
    tc = info["hand_centroid"]
    truth = [f"{v:.2f}" if np.isfinite(v) else "" for v in tc]
    tail = [*truth, f"{info['hand_visible_fraction']:.3f}", "" if hit is None else str(int(hit))]
    if result is None:
        return [str(k), f"{t_ms:.1f}", "", "", "", "", "", "", "1", "0", *tail]
    (cx, cy), (x, y, w, h) = result.centroid, result.box
    return [str(k), f"{t_ms:.1f}", f"{cx:.2f}", f"{cy:.2f}", f"{x:.1f}", f"{y:.1f}", f"{w:.1f}",
            f"{h:.1f}", str(int(result.lost)), str(len(result.points)), *tail]


def _annotate(obs: np.ndarray, env, result, hit: bool | None, k: int, name: str) -> np.ndarray:
    from tracker.live.draw import annotate

    img = annotate(obs, result)
    mask = env.unwrapped.hand_mask().astype(np.uint8)
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    cv2.drawContours(img, contours, -1, TRUTH_COLOUR, 1, cv2.LINE_AA)
    verdict = "waiting for the hand" if hit is None else ("ON the hand" if hit else
                                                          "OFF the hand")
    colour = ON_COLOUR if hit else OFF_COLOUR
    cv2.putText(img, f"{name} #{k}: {verdict}", (8, 40), cv2.FONT_HERSHEY_SIMPLEX, 0.6, colour,
                2, cv2.LINE_AA)
    return img
