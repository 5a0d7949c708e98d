"""The export: every sequence of a suite (a scenario at a seed) rendered and written as a dataset
layout (:mod:`~handsim.eval.datasets.layouts`), one job a sequence, in parallel, resumable.

A sequence begins where the bench starts its trackers: at the first frame whose hand is fully
visible, whose box is line 1 of the truth; the frames before it are not written. The boxes are
the environment's ``hand_bbox``. The root's manifest (:data:`MANIFEST`: suite, seeds, layout,
image format, sequences) is written first; an output folder that holds anything but an export
of this very run is refused. Each sequence is written into a hidden folder beside its name and
renamed when whole, so a finished sequence is complete and an interrupted one is redone (the
workers are killed on Ctrl-C, their hidden folders removed by the next run); with ``resume``
the finished ones are kept. The list files of the set are written last. Files depend only on
the suite, the seeds, the layout and the image format, never on the number of processes.
"""

from __future__ import annotations

import contextlib
import functools
import json
import math
import os
import shutil
from collections.abc import Callable, Iterator, Sequence
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from handsim.errors import HandsimError
from handsim.eval.bench import executors
from handsim.eval.bench.runner import load_suite, sequence_entries
from handsim.eval.bench.workers import Job, Watch
from handsim.eval.datasets.layouts import IMAGES, LAYOUTS, Layout, SequenceTruth, lines
from handsim.eval.formats import strict_json
from handsim.eval.formats.clip_writer import rollout
from handsim.eval.formats.outputs import atomic, partial_name
from handsim.eval.formats.sequence_ids import sequence_id, sequence_ids
from handsim.eval.scoring import score
from handsim.eval.scoring.sequence import DEFAULT_CRITERION
from handsim.io.opencv_paths import opencv_name
from handsim.world.scenario import Scenario

MANIFEST = "handsim_export.json"  # the root's record of the run that wrote it
MANIFEST_VERSION = 1
JPEG_QUALITY = 95  # [0-100] cv2.imwrite's quality: no visible loss beside the sensor's noise
PARTIAL = ".partial-"  # in the hidden name of a file or folder still being written


@dataclass(frozen=True)
class Plan:
    """An export checked and ready to run: where, how, its jobs and those already done."""

    root: Path
    layout: Layout
    image: str
    manifest: dict
    jobs: tuple[Job, ...]
    done: frozenset[str]  # the sequences already whole in ``root`` (resumed)

    @property
    def frames(self) -> int:
        """Simulator frames of every sequence (the progress bar's total)."""
        return sum(j.frames for j in self.jobs)


def plan(suite: str | Sequence[Scenario], fmt: str, out: Path, seeds: int = 1,
         image: str = "jpg", resume: bool = False, name: str | None = None) -> Plan:
    """The export of ``suite`` (a name, folder or file, or scenarios named ``name``) at
    ``seeds`` seeds as layout ``fmt`` into folder ``out``, checked before any file is written;
    ``resume`` keeps the sequences of this run already whole in ``out``."""
    if fmt not in LAYOUTS:
        raise HandsimError(f"--format must be one of {', '.join(LAYOUTS)}, got {fmt!r}")
    layout = LAYOUTS[fmt]
    if image not in IMAGES:
        raise HandsimError(f"--image must be one of {', '.join(IMAGES)}, got {image!r}")
    if image not in layout.images:
        raise HandsimError(f"{layout.title}'s frames are {' or '.join(layout.images)} (its "
                           f"toolkit reads no other); leave out --image {image}, or choose "
                           "another --format")
    opencv_name("--out", out)
    label = suite if isinstance(suite, str) else (name or "scenarios")
    specs, scenarios = load_suite(suite)
    entries = sequence_entries(scenarios, seeds)
    pairs = [(s.name, seed) for s, e in zip(scenarios, entries, strict=True) for seed in e["seeds"]]
    sequence_ids(pairs)  # two scenarios whose sequences would share a folder: refused
    # A bench job without trackers: the executors' workers run it as they run the bench's.
    jobs = tuple(Job(spec=spec, seed=seed, trackers=(), params=None,
                     criterion=DEFAULT_CRITERION, sequence=sequence_id(s.name, seed),
                     frames=s.frames, time_limit=math.inf)
                 for spec, s, e in zip(specs, scenarios, entries, strict=True)
                 for seed in e["seeds"])
    manifest = {"handsim_export": MANIFEST_VERSION, "suite": label, "seeds": seeds,
                "format": fmt, "image": image,
                "sequences": [{"id": j.sequence, "scenario": s, "seed": seed, "frames": j.frames}
                              for j, (s, seed) in zip(jobs, pairs, strict=True)]}
    done = _check_folder(Path(out), layout, manifest, resume)
    return Plan(Path(out), layout, image, manifest, jobs, done)


def run(p: Plan, jobs: int | None = None, progress: Callable[[int], None] | None = None,
        status: Callable[[str], None] | None = None) -> dict:
    """Write the export ``p`` with up to ``jobs`` processes (default: all cores); ``progress``
    is told the simulator frames of each sequence as it is done, ``status`` where the running
    ones are. Returns ``sequences``, ``frames`` (written) and ``root``."""
    p.root.mkdir(exist_ok=True)
    with atomic(p.root / MANIFEST) as tmp:
        tmp.write_text(strict_json.dumps(p.manifest, indent=1) + "\n")
    (p.root / p.layout.sequences).mkdir(exist_ok=True)
    _clear_partials(p.root, p.layout)
    written = {}
    for job in p.jobs:
        if job.sequence in p.done:
            written[job.sequence] = count_frames(p.root, p.layout, job.sequence, p.image)
            if progress:
                progress(job.frames)
    todo = sorted((j for j in p.jobs if j.sequence not in p.done), key=lambda j: -j.frames)
    fn = functools.partial(write_sequence, root=str(p.root), fmt=p.layout.name, image=p.image)
    with closing(executors.run(fn, todo, "local", jobs, None, status)) as finished:
        for job, frames in finished:
            written[job.sequence] = frames
            if progress:
                progress(job.frames)
    ids = [j.sequence for j in p.jobs]
    if p.layout.listing:
        with atomic(p.root / p.layout.listing) as tmp:
            tmp.write_text(lines(ids))
    return {"sequences": len(ids), "frames": sum(written.values()), "root": p.root}


def write_sequence(job: Job, watch: Watch | None = None, *, root: str, fmt: str,
                   image: str) -> int:
    """Render ``job``'s sequence and write it whole as layout ``fmt`` under ``root``
    (picklable for the workers; ``watch``: a worker's, told each frame). Returns the number
    of frames written."""
    from handsim.env import HandTrackingEnv

    layout = LAYOUTS[fmt]
    env = HandTrackingEnv(job.spec)
    sc = env.scenario
    with _whole_folder(Path(root, layout.sequences, job.sequence)) as tmp:
        (tmp / layout.frames_folder()).mkdir(exist_ok=True)
        boxes, visible, start, size = [], [], None, None
        for k, obs, info in rollout(env, job.seed):
            if watch is not None:
                watch.frame(k, obs, info, env)
            if start is None:
                if not score.fully_visible(info["hand_visible_fraction"]):
                    continue
                start, size = k, (obs.shape[1], obs.shape[0])
            write_frame(tmp / layout.frame_name(k - start + 1, image), obs, image)
            boxes.append(info["hand_bbox"])
            visible.append(info["hand_visible_fraction"])
        if start is None:
            raise HandsimError(f"{sc.name}: the hand is never fully visible, nothing to track")
        truth = SequenceTruth(job.sequence, np.array(boxes, np.int64), np.array(visible, float),
                              size, sc.camera.fps, {"scenario": sc.name, "type": sc.type,
                                                    "seed": job.seed, "first_frame": start})
        for name, text in layout.annotate(truth, image).items():
            (tmp / name).write_text(text)
    return len(visible)


def write_frame(path: Path, rgb: np.ndarray, image: str) -> None:
    """An RGB frame as a JPEG (quality :data:`JPEG_QUALITY`) or a lossless PNG."""
    params = [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY] if image == "jpg" else []
    if not cv2.imwrite(opencv_name("frame", path), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), params):
        raise HandsimError(f"cannot write {path}")


def count_frames(root: Path, layout: Layout, sequence: str, image: str) -> int:
    """The frames a finished sequence folder holds."""
    folder = root / layout.sequences / sequence / layout.frames_folder()
    return sum(1 for _ in folder.glob(f"*.{image}"))


def how_to_load(fmt: str, root: Path) -> str:
    """How a user's toolkit reads the export at ``root``, said in a few words."""
    if fmt == "got10k":
        return f"got10k.datasets.GOT10k({str(root)!r}, subset='val')"
    if fmt == "vot":
        return (f"vot-toolkit's vot.dataset.load_dataset({str(root)!r}), or as a workspace's "
                "sequences folder")
    return (f"each {root}/SEQ/img with {root}/SEQ/groundtruth_rect.txt (handtrack score "
            f"--video {root}/SEQ/img --truth {root}/SEQ/groundtruth_rect.txt)")


@contextlib.contextmanager
def _whole_folder(final: Path) -> Iterator[Path]:
    """A hidden folder to fill, renamed to ``final`` (replacing an earlier one) when the
    block ends normally, removed when it raises."""
    tmp, old = partial_name(final), partial_name(final.with_name(final.name + "-old"))
    for stale in (tmp, old):
        if stale.exists():
            shutil.rmtree(stale)
    tmp.mkdir()
    try:
        yield tmp
        if final.exists():
            os.replace(final, old)
        os.replace(tmp, final)
        if old.exists():
            shutil.rmtree(old)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)


def _is_partial(name: str) -> bool:
    return name.startswith(".") and PARTIAL in name


def _folders(layout: Layout) -> list[Path]:
    """The folders under the root that an export writes into (the root first)."""
    return [Path("."), *([Path(layout.sequences)] if layout.sequences else [])]


def _clear_partials(root: Path, layout: Layout) -> None:
    """Remove what an interrupted export left half written (hidden, never renamed)."""
    for folder in _folders(layout):
        for path in (root / folder).iterdir():
            if _is_partial(path.name):
                shutil.rmtree(path) if path.is_dir() else path.unlink()


def _read_manifest(path: Path) -> dict | None:
    try:
        data = json.loads(path.read_bytes().decode("utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None
    return data if isinstance(data, dict) and data.get("handsim_export") else None


def _difference(old: dict, new: dict) -> str:
    for key in ("suite", "seeds", "format", "image"):
        if old.get(key) != new.get(key):
            return f"{key} {old.get(key)!r}, not {new.get(key)!r}"
    return "other sequences"


def _strangers(root: Path, layout: Layout, ids: Sequence[str]) -> list[Path]:
    """What ``root`` holds that an export of these sequences does not write."""
    own = {Path(MANIFEST), *(Path(layout.sequences, i) for i in ids), *_folders(layout)[1:]}
    if layout.listing:
        own.add(Path(layout.listing))
    return [path.relative_to(root) for folder in _folders(layout) if (root / folder).is_dir()
            for path in sorted((root / folder).iterdir())
            if path.relative_to(root) not in own and not _is_partial(path.name)]


def _check_folder(root: Path, layout: Layout, manifest: dict, resume: bool) -> frozenset[str]:
    """Refuse ``root`` unless it is new, empty or an export of this run; the sequences already
    whole in it when resuming."""
    if not root.is_dir() or not any(root.iterdir()):
        return frozenset()
    old = _read_manifest(root / MANIFEST)
    if old is None:
        names = sorted(p.name for p in root.iterdir())
        held = names[0] + (", ..." if len(names) > 1 else "")
        raise HandsimError(f"--out {root} already holds files ({held}) and no handsim export; "
                           "give a new or empty folder")
    if old != manifest:
        raise HandsimError(f"--out {root} holds another export ({_difference(old, manifest)}); "
                           "give a new or empty folder")
    ids = [s["id"] for s in manifest["sequences"]]
    strangers = _strangers(root, layout, ids)
    if strangers:
        raise HandsimError(f"--out {root} holds {strangers[0]}, which this export does not "
                           "write; move it away, or give a new or empty folder")
    if not resume:
        return frozenset()
    return frozenset(i for i in ids if (root / layout.sequences / i / layout.truth).is_file())
