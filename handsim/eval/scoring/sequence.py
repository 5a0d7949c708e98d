"""One sequence of the bench: rendered once, every tracker run on it in lockstep, scored.

The simulator costs more than a tracker, so a sequence is rendered once and each frame goes to
all trackers in turn. A user's tracker (a plugin or an import path) that cannot be made, breaks
the protocol or raises is not a crash of the bench: its run on that sequence is recorded as
failed (``failed``: one line saying why; it scores 0 in every metric) and the others go on. A
built-in tracker that raises or breaks the protocol is a bug here, and raises. Every answer is
checked where it is given (:func:`tracker.api.check_result`), and each user's tracker is shown
its own copy of the frame, so that no tracker changes what the others see.

An ``observer`` may watch the run as it goes (the bench's failure strips keep a thumbnail of
each frame and every tracker's output): it is shown each frame with the environment, and each
tracker's result; it never changes a score.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from handsim.errors import HandsimError
from handsim.eval.formats import result_files
from handsim.eval.formats.sequence_ids import sequence_id
from handsim.eval.scoring import resets, score
from handsim.eval.scoring.replay import Replay
from handsim.eval.scoring.trace import Trace
from handsim.render.ground_truth import CRITERIA
from tracker.api import Wrapped, check_result, private_frame

#: Every run is scored by both criteria (:data:`handsim.render.ground_truth.CRITERIA`);
#: ``hull``, what a person judging by eye counts as on the hand, is the bench's default.
DEFAULT_CRITERION = "hull"


class Observer(Protocol):
    """What :func:`run_sequence` shows a watcher: every frame, then every tracker's result."""

    def frame(self, k: int, obs: np.ndarray, info: Mapping[str, Any], env: Any) -> None:
        """Frame ``k`` as the trackers see it, its ``info`` and the environment showing it."""

    def output(self, name: str, k: int, result: Any) -> None:
        """Tracker ``name``'s :class:`tracker.TrackResult` for frame ``k`` (its start box at
        the first frame)."""


def check_trackers(names: Sequence[str], params: Mapping[str, dict] | None = None) -> None:
    """One-line errors for an empty or repeated tracker list, unknown names, bad parameters of
    built-in trackers. (A user's tracker that fails is recorded per run, not refused here.)"""
    import tracker

    if not names:
        raise HandsimError(f"no tracker given; name one or more of {', '.join(tracker.names())}")
    repeated = sorted({n for n in names if list(names).count(n) > 1})
    if repeated:
        raise HandsimError(f"tracker {repeated[0]!r} is named twice; name each tracker once")
    known = tracker.names()
    for n in names:
        if n not in known and not tracker.is_import_path(n):
            raise HandsimError(f"unknown tracker {n!r}; choose from {', '.join(known)}, or give "
                               "an import path such as mypkg.mymod:MyTracker")
        if is_user(n):
            continue
        try:
            tracker.make(n, **(params or {}).get(n, {}))
        except ValueError as exc:
            raise HandsimError(str(exc)) from None


def is_user(name: str) -> bool:
    """A tracker from outside this package: its failures are recorded, not raised."""
    from tracker.registry import is_builtin

    return not is_builtin(name)


def failure(name: str, exc: BaseException) -> str:
    """One line saying how a user's tracker failed."""
    text = " ".join(str(exc).split())
    return text if text.startswith(f"tracker {name}:") else \
        f"tracker {name}: {type(exc).__name__}: {text}"


def second_failure(name: str):
    """``fails(exc, k)`` for VOT's protocol (:class:`~handsim.eval.scoring.resets.ResetRun`):
    the line saying how a user's second instance failed at frame ``k``; None for a built-in
    tracker, whose exception is a bug."""
    if not is_user(name):
        return None
    return lambda exc, k: f"{failure(name, exc)} (its second instance, at frame {k})"


def run_sequence(scenario, trackers: Sequence[str], params: Mapping[str, dict] | None = None,
                 seed: int | None = None, criterion: str = DEFAULT_CRITERION,
                 observer: Observer | None = None, watch=None,
                 replays: Mapping[str, Path] | None = None,
                 traces: dict | None = None, vot: bool = True) -> list[dict]:
    """Render one sequence (a scenario name, path or object; ``seed`` default: the scenario's)
    and score each tracker on it; one run dict per tracker. ``observer`` watches it run;
    ``watch`` (a bench worker's :class:`handsim.eval.bench.workers.Watch`) makes the trackers,
    timing each call, and names the user trackers (``gone``: frame, line) that failed by ending
    an earlier attempt at this sequence: they are not run again. ``replays`` names trackers
    that answer from their result files (name: the folder holding them,
    :mod:`~handsim.eval.scoring.replay`); a file that does not fit the sequence raises
    :class:`HandsimError`. ``traces``, when given, receives each tracker's :class:`Trace`.
    ``vot`` False leaves VOT's reset protocol out (no second instances, no VOT figures).

    Each run is scored by both criteria (``criteria``: ``hull`` and ``mask``); its top-level
    ``tracked_frames``, ``judged_frames``, ``on_hand_fraction``, ``lost_at`` and
    ``lost_cause`` are those of ``criterion``. Beside them, the overlap figures
    (:mod:`~handsim.eval.scoring.overlap`) and VOT's reset protocol
    (:mod:`~handsim.eval.scoring.resets`: every tracker runs it in lockstep, a second instance
    taking over from its first failure; a replay has it only from a VOT result file). Where the
    environment tells of the user's other hand (``info["other_hand_bbox"]``) and the hands
    cross, a run also holds the crossing counts (:data:`~handsim.eval.scoring.score.CROSSING_KEYS`),
    by each criterion too.
    """
    import tracker
    from handsim.env import HandTrackingEnv

    env = HandTrackingEnv(scenario)
    sc = env.scenario
    seed = sc.seed if seed is None else seed
    n = sc.frames
    replays = dict(replays or {})
    made, failed = {}, {}
    make = tracker.make if watch is None else watch.make

    def build(name: str):
        if name in replays:
            return Replay(result_files.find(replays[name], sequence_id(sc.name, seed)), name)
        return make(name, **(params or {}).get(name, {}))

    for name in trackers:
        if watch is not None and name in watch.gone:
            failed[name] = watch.gone[name]
            continue
        try:
            made[name] = build(name)
        except Exception as exc:
            if not is_user(name) or name in replays:
                raise
            failed[name] = (0, failure(name, exc))
    # A user's tracker gets its own read-only copy of each frame (a Wrapped one makes it
    # itself), so that what it draws cannot change what the others see, nor their scores.
    private = {name for name, t in made.items()
               if is_user(name) and not isinstance(t, (Wrapped, Replay))}

    def guard(name: str, k: int, call, *args):
        return _guard(made, failed, name, k, call, *args, strict=name in replays)

    def second(name: str) -> dict:
        """How VOT's protocol makes and checks ``name``'s second instance: a user's that
        fails ends the protocol only (its frames from there score as never answered, the
        line saying why in ``vot_failed``); the run itself goes on."""
        return {"make": lambda: build(name), "check": lambda r: check_result(name, r),
                "fails": second_failure(name)}

    truth = np.full((n, 2), np.nan)
    visible, over_face, speed, light = (np.zeros(n) for _ in range(4))
    posture: list[str] = []
    # The target's and the other hand's boxes, for overlaps and crossings; ``other`` stays
    # None when the environment tells of no other hand.
    boxes, other = np.zeros((n, 4), np.int64), None
    out = {name: Trace(n) for name in trackers}
    frame_size = (0, 0)
    start = None
    action = np.zeros(2, np.float32)
    obs, info = env.reset(seed=seed)
    for k in range(n):
        if k:
            obs, _, _, _, info = env.step(action)
        frame_size = (obs.shape[1], obs.shape[0])
        truth[k] = info["hand_centroid"]
        visible[k], over_face[k] = info["hand_visible_fraction"], info["over_face"]
        speed[k], light[k] = float(np.hypot(*info["hand_velocity"])), info["light_gain"]
        posture.append(info["posture"])
        boxes[k] = info["hand_bbox"]
        if info.get("other_hand_bbox") is not None:
            other = np.zeros((n, 4), np.int64) if other is None else other
            other[k] = info["other_hand_bbox"]
        if observer is not None:
            observer.frame(k, obs, info, env)
        box = tuple(int(v) for v in info["hand_bbox"])
        if start is None:
            if score.fully_visible(visible[k]):
                start = k
                for name, t in list(made.items()):
                    if name in replays:
                        t.load(n - start)
                    shown = private_frame(obs) if name in private else obs
                    r = guard(name, k, t.init, shown, box)
                    if r is not None:
                        if observer is not None:
                            observer.output(name, k, r)
                        out[name].begin(k, truth[k], boxes[k])
                        if vot and name not in replays:
                            out[name].protocol(n, k, frame_size, **second(name))
            continue
        judged = bool(visible[k] > 0 and np.isfinite(truth[k]).all())
        for name, t in list(made.items()):
            t0 = time.perf_counter()
            shown = private_frame(obs) if name in private else obs
            r = guard(name, k, t.update, shown)
            spent = t.seconds() if name in replays else time.perf_counter() - t0
            if r is None:
                continue
            out[name].answer(k, r, spent)
            if observer is not None:
                observer.output(name, k, r)
            if name in made and out[name].reset is not None:
                reshown = private_frame(obs) if name in private else obs
                out[name].reset.step(k, reshown, out[name].scored(k), boxes[k], judged,
                                     bool(score.fully_visible(visible[k])), box)
        names = list(made)
        points = np.array([out[name].c[k] for name in names]).reshape(-1, 2)
        for c in CRITERIA:
            for name, hit in zip(names, env.hand_contains(points, c), strict=True):
                out[name].on[c][k] = hit
    if start is None:
        raise HandsimError(f"{sc.name}: the hand is never fully visible, nothing to track")
    judged = score.judged_frames(visible, truth)
    runs = []
    for name in trackers:
        o = out[name]
        failed_at = failed[name][0] if name in failed else None
        log = None if not vot else _reset_log(o, made.get(name), name in replays, failed_at,
                                              start, score.fully_visible(visible), judged)
        by = {c: score.score_run(start=start, centroids=o.c, on_hand=o.on[c], lost=o.lost,
                                 truth_centroids=truth, visible=visible, over_face=over_face,
                                 speed=speed, posture=posture, light=light, seconds=o.seconds,
                                 frame_size=frame_size, failed_at=failed_at, hand_boxes=boxes,
                                 other_boxes=other, answer_boxes=o.box, reset=log)
              for c in CRITERIA}
        keys = (*score.CRITERION_KEYS, *score.CROSSING_KEYS)
        run = {"sequence": sc.name, "seed": seed, "type": sc.type, "tracker": name,
               **by[criterion],
               "criteria": {c: {k: by[c][k] for k in keys if k in by[c]} for c in CRITERIA}}
        if name in failed:
            run["failed"] = failed[name][1]
        elif o.reset is not None and o.reset.why:
            run["vot_failed"] = o.reset.why
        runs.append(run)
        if traces is not None:
            o.start, o.reset_codes = start, log
            traces[name] = o
    return runs


def _reset_log(o: Trace, made, replayed: bool, failed_at: int | None, start: int,
               fully: np.ndarray, judged: np.ndarray):
    """(codes, boxes) of the run's reset protocol: the replay's VOT file (or None), the worst
    a tracker can do for a failed run, else the protocol run in lockstep."""
    if replayed:
        if made is None or made.reset is None:
            return None
        codes, got = made.reset
        full = resets.ResetLog(len(fully))
        full.codes[start:], full.boxes[start:] = codes, got
        return full.codes, full.boxes
    if failed_at is not None or o.reset is None:
        return resets.worst(start, fully, judged)
    log = o.reset.finish(fully, judged)
    return log.codes, log.boxes


def _guard(made: dict, failed: dict, name: str, frame: int, call, *args, strict: bool = False):
    """``call(*args)``, its answer checked (:func:`tracker.api.check_result`), or None with
    ``name`` moved from ``made`` to ``failed`` if a user's tracker raises or answers out of
    protocol (a built-in tracker's exception is a bug and propagates, as does any of a
    ``strict`` one: a replay's file that does not fit)."""
    try:
        return check_result(name, call(*args))
    except Exception as exc:
        if not is_user(name) or strict:
            raise
        del made[name]
        failed[name] = (frame, failure(name, exc))
        return None
