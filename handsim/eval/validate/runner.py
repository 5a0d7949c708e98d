"""``handtrack validate``'s work: per real clip, its twin, every tracker on both, scored alike.

A clip is read fitted to 640x480 with its truth mapped the same way
(:func:`handsim.eval.twin.clip.read_clip`), its twin made from measurements of the clip only
(:func:`handsim.eval.twin.make.make_twin`) and written to ``twins/NAME.toml``; the trackers run
in lockstep on the real frames (as ``handtrack score`` does), then on the twin's, rendered from
that file with TWIN_SEEDS seeds (the room's texture, noise and the like drawn anew): a real clip
is one draw of its world, and a twin's verdict is its median draw's, each tracker's run with the
median frames until the first loss. Each side starts from its own true box at the first frame
where the real truth sees the whole hand, and on target means the tracker's centroid inside that
frame's keypoint box (real: the truth box, the landmarks' bounds; twin: its 21 keypoints'
bounds), on the frames the real truth judges. A clip's result is saved as soon as it is done
(:mod:`~.store`).
"""

from __future__ import annotations

import shutil
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from handsim.errors import HandsimError
from handsim.eval.formats.landmarks_csv import keypoint_box
from handsim.eval.formats.outputs import atomic
from handsim.eval.scoring import score
from handsim.eval.validate import lockstep, metrics, store, strips
from handsim.eval.validate.clips import ClipSource, file_stem

#: Digits kept of each frame's replay error [hand widths] in a clip's saved result.
ERROR_DIGITS = 4
#: Seeds a twin is rendered with (its own, then the next ones): odd, so a median is one run.
TWIN_SEEDS = 3


@dataclass(frozen=True)
class Plan:
    """One validate run: the clips folder, ``--out``, trackers and their parameters, and the
    plate frames (0-based, both included) named per clip."""

    real: Path
    out: Path
    trackers: tuple[str, ...]
    params: Mapping[str, dict] = field(default_factory=dict)
    plate_frames: Mapping[str, tuple[int, int]] = field(default_factory=dict)
    twin_seeds: int = TWIN_SEEDS

    def identity(self, name: str) -> dict:
        return {**store.identity(self.real, name, self.trackers, self.params,
                                 self.plate_frames.get(name)), "twin_seeds": self.twin_seeds}


def check_plate_frames(visible: np.ndarray, frames: tuple[int, int] | None, name: str) -> None:
    """``--plate-frames`` of clip ``name``: inside the clip, and frames where its truth sees no
    hand (a twin's pixels are the simulator's, never the real hand)."""
    if frames is None:
        return
    lo, hi = frames
    if hi >= len(visible):
        raise HandsimError(f"--plate-frames {name}={lo}:{hi}: the clip has {len(visible)} frames "
                           f"(last index {len(visible) - 1})")
    seen = np.flatnonzero(np.asarray(visible[lo:hi + 1]) > 0) + lo
    if len(seen):
        raise HandsimError(f"--plate-frames {name}={lo}:{hi} hold a hand (the truth sees it in "
                           f"{len(seen)} of them, first frame {seen[0]}); give frames with no "
                           "hand in view")


def _twin_stream(env, thumbs: list, centres: list, k: int = 0
                 ) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """The twin's frames and keypoint boxes, rendered by its ``env`` (made once from its file)
    with its seed plus ``k``; each frame's thumbnail and keypoint centroid kept on the side."""
    from handsim.eval.formats.clip_writer import rollout
    from handsim.world.scenario import MAX_SEED

    for _, obs, info in rollout(env, (env.scenario.seed + k) % (MAX_SEED + 1)):
        kp = np.asarray(info["hand_keypoints"], float)
        centres.append(kp.mean(axis=0))
        thumbs.append(strips.thumbnail(obs))
        yield obs, keypoint_box(kp)


def median_run(runs: Sequence[Mapping]) -> Mapping:
    """Of one tracker's runs on a twin's seeds, the one with the median frames until the first
    loss (the earliest-listed among equals)."""
    order = sorted(range(len(runs)), key=lambda i: (runs[i]["tracked"], i))
    return runs[order[(len(runs) - 1) // 2]]


def _side(tracks: Mapping[str, lockstep.Track], boxes: np.ndarray, judged: np.ndarray,
          start: int) -> dict[str, dict]:
    return {name: metrics.run_metrics(metrics.on_target(t.centroids, t.lost, boxes), judged,
                                      start) for name, t in tracks.items()}


def _write(out: Path, rel: str, data: bytes) -> str:
    """``data`` written atomically to ``out / rel``; ``rel`` (paths in results are ``--out``'s
    own, so a moved folder still holds its pictures)."""
    path = out / rel
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic(path) as tmp:
        tmp.write_bytes(data)
    return rel


def _twin(src: ClipSource, clip, plate_frames: tuple[int, int] | None, out: Path):
    """The clip's twin, and the file it is written to (``twins/NAME.toml``; its plate, if
    any, beside it in ``twins/NAME.plate``)."""
    from handsim.eval.twin import make as twin_make
    from handsim.eval.twin.writer import write_twin

    toml = out / store.TWINS / f"{src.name}.toml"
    toml.parent.mkdir(parents=True, exist_ok=True)
    plate_dir = toml.with_suffix(".plate")
    if plate_dir.is_dir():  # left by a run of this clip that did not finish
        shutil.rmtree(plate_dir)
    twin = twin_make.make_twin(clip, plate_frames=plate_frames, plate_dir=plate_dir)
    write_twin(twin, toml, {"the clip": Path(src.source), "its truth": src.truth})
    return twin, toml


def run_clip(src: ClipSource, plan: Plan, step: Callable[[], None] | None = None) -> dict:
    """Make ``src``'s twin, run every tracker on both, score, save; the clip's result."""
    from handsim.eval.formats.landmarks_csv import find_landmarks
    from handsim.eval.twin import clip as twin_clip

    seconds: dict[str, float] = {}
    t0 = time.perf_counter()
    clip = twin_clip.read_clip(src.source, src.truth,
                               find_landmarks(src.source, src.truth))
    seconds["read"] = time.perf_counter() - t0
    plate_frames = plan.plate_frames.get(src.name)
    check_plate_frames(clip.visible, plate_frames, src.name)
    start = score.start_frame(clip.visible)
    if start is None:
        raise HandsimError(f"{src.truth}: the hand is never fully visible (no row with visible 1"
                           " and a box), so there is nowhere to start a tracker")
    t0 = time.perf_counter()
    twin, toml = _twin(src, clip, plate_frames, plan.out)
    seconds["twin"] = time.perf_counter() - t0
    n = len(clip.frames)
    judged = score.judged_frames(clip.visible, clip.centroid)
    t0 = time.perf_counter()
    real, _ = lockstep.run(zip(clip.frames, clip.box, strict=True), start, plan.trackers,
                           plan.params, f"{src.name} (real)", step)
    seconds["real_trackers"] = time.perf_counter() - t0
    from handsim.env import HandTrackingEnv
    from handsim.world.scenario import load_scenario

    t0, spent, seeded = time.perf_counter(), 0.0, []
    env = HandTrackingEnv(load_scenario(toml))  # its plate, if any, read once for every seed
    for k in range(plan.twin_seeds):  # the first seed's pictures and centroids are kept
        thumbs: list[bytes] = []
        centres: list[np.ndarray] = []
        tracks, boxes = lockstep.run(_twin_stream(env, thumbs, centres, k), start,
                                     plan.trackers, plan.params, f"{toml} (twin)", step)
        spent += sum(t.seconds for t in tracks.values())
        if len(boxes) != n:
            raise RuntimeError(f"{toml} renders {len(boxes)} frames, its clip has {n}")
        seeded.append((tracks, boxes, thumbs, centres, _side(tracks, boxes, judged, start)))
    seconds["twin_render"] = time.perf_counter() - t0 - spent
    seconds["twin_trackers"] = spent
    twin_tracks, twin_boxes, thumbs, centres, _ = seeded[0]
    real_runs = _side(real, clip.box, judged, start)
    twin_runs = {t: median_run([s[4][t] for s in seeded]) for t in plan.trackers}
    pairs = [{"clip": src.name, "tracker": t, "frames": n,
              "window": metrics.window(n),
              **{f"real_{k}": v for k, v in real_runs[t].items()},
              **{f"twin_{k}": v for k, v in twin_runs[t].items()}} for t in plan.trackers]
    errors = metrics.replay_errors(np.array(centres), clip.centroid, clip.box, judged)
    pictures = _strips(src.name, plan, clip, thumbs, twin_boxes, real, twin_tracks, pairs,
                       judged, start)
    record = {"schema_version": store.SCHEMA_VERSION, "identity": plan.identity(src.name),
              "clip": src.name, "source": src.source, "truth": str(src.truth),
              "twin": toml.relative_to(plan.out).as_posix(), "frames": n, "start": start,
              "judged_frames": int(np.count_nonzero(judged[start:])),
              "replay_error_hw": metrics.median(errors),
              "replay_errors_hw": [round(float(v), ERROR_DIGITS) for v in errors],
              "notes": list(twin.notes), "seconds": {k: round(v, 3) for k, v in seconds.items()},
              "strips": pictures, "pairs": pairs}
    store.write_json(store.clip_path(plan.out, src.name), record)
    return record


def _strips(name: str, plan: Plan, clip, thumbs: Sequence[bytes], twin_boxes: np.ndarray,
            real: Mapping, twin: Mapping, pairs: Sequence[Mapping], judged: np.ndarray,
            start: int) -> dict[str, str]:
    """Write the clip's strip and each losing pair's; their paths by tracker (``clip``: the
    clip's own)."""
    folder = f"{store.STRIPS}/{name}"
    out = {"clip": _write(plan.out, f"{folder}/clip.jpg", strips.clip_strip(
        clip.frames, thumbs, clip.box, twin_boxes, judged, start))}
    for p in pairs:
        t = p["tracker"]
        data = strips.pair_strip(clip.frames, thumbs,
                                 {"boxes": clip.box, "centroids": real[t].centroids},
                                 {"boxes": twin_boxes, "centroids": twin[t].centroids},
                                 p["real_lost_at"], p["twin_lost_at"])
        if data is not None:
            out[t] = _write(plan.out, f"{folder}/{file_stem(t)}.jpg", data)
    return out


def assemble(plan: Plan, records: Sequence[Mapping]) -> dict:
    """The run's ``validate.json``: the totals (:func:`metrics.summary`) over every clip, each
    clip's summary, every pair, and the seconds each stage took."""
    pairs = [p for r in records for p in r["pairs"]]
    errors = [v for r in records for v in r["replay_errors_hw"]]
    stages: dict[str, float] = {}
    for r in records:
        for k, v in r["seconds"].items():
            stages[k] = round(stages.get(k, 0.0) + v, 3)
    clips = [{k: v for k, v in r.items() if k not in ("pairs", "replay_errors_hw", "identity")}
             for r in records]
    return {"schema_version": store.SCHEMA_VERSION, "real": str(plan.real),
            "trackers": list(plan.trackers),
            "params": {t: dict(plan.params.get(t, {})) for t in plan.trackers},
            "window": {"min_frames": metrics.WINDOW_MIN_FRAMES, "share": metrics.WINDOW_SHARE},
            **metrics.summary(pairs, errors), "seconds": stages, "clips": clips, "pairs": pairs}


def validate(plan: Plan, clips: Sequence[ClipSource], resume: bool = False,
             force: bool = False, progress: Callable[[int], None] | None = None,
             status: Callable[[str], None] | None = None) -> dict:
    """Every clip of ``clips`` (those saved by this run kept with ``resume``), then
    ``validate.json``; returns it. ``progress`` is told of every frame done (each clip's
    frames twice: real, then twin), ``status`` of the clip at work."""
    store.prepare(plan.out, resume, force)
    records = []
    for src in clips:
        saved = store.read_clip_result(store.clip_path(plan.out, src.name),
                                       plan.identity(src.name)) if resume else None
        if saved is not None:
            records.append(saved)
            if progress:
                progress((1 + plan.twin_seeds) * saved["frames"])
            continue
        if status:
            status(src.name)
        records.append(run_clip(src, plan, (lambda: progress(1)) if progress else None))
    doc = assemble(plan, records)
    store.write_json(plan.out / store.VALIDATE_JSON, doc)
    return doc
