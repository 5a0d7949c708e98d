"""The bench: every tracker on every sequence of a suite, scored, in parallel, resumable.

A sequence is rendered once and all requested trackers run on its frames in lockstep (the
simulator costs more than a tracker), so the unit of work is a sequence; its (sequence,
tracker) runs are written to ``results.json`` as soon as it finishes, atomically, and
``resume`` skips the pairs already there. Scores depend only on the scenario files, their
seeds and the trackers' parameters, never on the number of processes; ``ms_per_frame`` is a
measurement and varies.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import time
from collections.abc import Callable, Mapping, Sequence
from multiprocessing import get_context
from pathlib import Path

from handsim.errors import HandsimError
from handsim.eval import paper, results
from handsim.eval.outputs import atomic
from handsim.eval.results import RESULTS
from handsim.eval.sequence import check_trackers, run_sequence
from handsim.world.scenario import SUITES, load_scenario, scenario_names

POLL_S = 0.2  # [s] how often the main process looks up from waiting for workers
ORPHAN_POLL_S = 0.5  # [s] how often a worker checks that its parent is alive


def suite_scenarios(suite: str) -> list[str]:
    """Scenario names of a shipped suite, or the .toml files of a folder (or one file)."""
    if suite in SUITES:
        return scenario_names(suite)
    path = Path(suite)
    if path.is_dir():
        files = sorted(str(p) for p in path.glob("*.toml"))
        if not files:
            raise HandsimError(f"suite folder {suite!r} holds no .toml scenario files")
        return files
    if path.suffix == ".toml" and path.is_file():
        return [str(path)]
    raise HandsimError(f"unknown suite {suite!r}: use quick, table1, extra, or a folder of "
                       ".toml scenario files")


def _worker_init(parent: int) -> None:
    import signal
    import threading

    import cv2

    cv2.setNumThreads(1)  # one process per core: OpenCV's own threads would only contend
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the main process's to handle
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True).start()


def _exit_with_parent(parent: int) -> None:
    """End this worker once its parent is gone (killed with SIGKILL, it cannot stop us)."""
    while os.getppid() == parent:
        time.sleep(ORPHAN_POLL_S)
    os._exit(1)


def _run_job(job: tuple) -> tuple[int, list[dict]]:
    name, missing, frames, params = job
    return frames, run_sequence(name, missing, params)


def assemble(suite: str, trackers: Sequence[str], sequences: list[dict], runs: list[dict],
             params: Mapping[str, dict] | None = None) -> dict:
    """The results document: runs in a fixed order and the per-type sums of Table 2."""
    order = {s["name"]: i for i, s in enumerate(sequences)}
    rank = {t: i for i, t in enumerate(trackers)}
    runs = sorted(runs, key=lambda r: (order[r["sequence"]], rank[r["tracker"]]))
    types = sorted({s["type"] for s in sequences})
    by_type = {t: {ty: 0 for ty in types} for t in trackers}
    for r in runs:
        by_type[r["tracker"]][r["type"]] += r["tracked_frames"]
    frames = {ty: sum(s["frames"] for s in sequences if s["type"] == ty) for ty in types}
    return {
        "schema_version": results.SCHEMA_VERSION,
        "run": results.identity(suite, trackers, params or {}, sequences),
        "suite": suite,
        "trackers": list(trackers),
        "params": {t: dict((params or {}).get(t, {})) for t in trackers},
        "sequences": sequences,
        "frames_by_type": frames,
        "runs": runs,
        "by_type": by_type,
        "paper": {"table1_frames": paper.FRAMES, "table2": paper.TABLE2,
                  "ms_per_frame": paper.MS_PER_FRAME},
    }


def write_json(path: Path, data: dict) -> None:
    """Write atomically: an interrupted write leaves the previous file whole."""
    with atomic(path) as tmp:
        tmp.write_text(json.dumps(data, indent=1))


def load_suite(suite: str) -> tuple[list[str], list]:
    """The suite's scenario specs and scenarios; two with one name would collide in results."""
    names = suite_scenarios(suite)
    scenarios = [load_scenario(n) for n in names]
    first: dict[str, str] = {}
    for spec, s in zip(names, scenarios, strict=True):
        if s.name in first:
            raise HandsimError(f"{first[s.name]} and {spec} are both named {s.name!r}; give each "
                               "scenario its own name (the name key, or the file name)")
        first[s.name] = spec
    return names, scenarios


def bench(suite: str = "quick", trackers: Sequence[str] = ("htfoa", "fof", "msepf", "camshift"),
          jobs: int | None = None, out: Path = Path("results"), resume: bool = False,
          params: Mapping[str, dict] | None = None,
          progress: Callable[[int], None] | None = None, force: bool = False) -> dict:
    """Run the bench, writing ``out/results.json`` as sequences finish; returns the results.

    An ``out`` holding another run's results is refused unless ``force`` (which replaces them);
    ``resume`` keeps the runs already saved for this very run.
    """
    trackers = list(trackers)
    check_trackers(trackers, params)
    names, scenarios = load_suite(suite)
    sequences = [{"name": s.name, "type": s.type, "frames": s.frames, "seed": s.seed}
                 for s in scenarios]
    path = out / RESULTS
    run = results.identity(suite, trackers, params or {}, sequences)
    runs = results.previous_runs(path, run, resume, force)
    out.mkdir(parents=True, exist_ok=True)
    if force:  # the replaced run's pictures must not stand beside the new results
        for name in (RESULTS, *results.PICTURES):
            (out / name).unlink(missing_ok=True)
    done = {(r["sequence"], r["tracker"]) for r in runs}
    todo = []
    for name, s in zip(names, scenarios, strict=True):
        missing = [t for t in trackers if (s.name, t) not in done]
        if missing:
            todo.append((name, missing, s.frames))
        elif progress:
            progress(s.frames)
    write_json(path, assemble(suite, trackers, sequences, runs, params))
    jobs = max(1, jobs or os.cpu_count() or 1)
    if jobs == 1 or len(todo) <= 1:
        for name, missing, frames in todo:
            runs += run_sequence(name, missing, params)
            write_json(path, assemble(suite, trackers, sequences, runs, params))
            if progress:
                progress(frames)
    else:
        # Longest first, so that the last sequence to finish is a short one.
        work = [(name, missing, frames, params)
                for name, missing, frames in sorted(todo, key=lambda t: -t[2])]
        pool = get_context("spawn").Pool(jobs, initializer=_worker_init,
                                          initargs=(os.getpid(),))
        try:
            finished = pool.imap_unordered(_run_job, work)
            for _ in work:
                while True:  # a wait with a timeout, so that Ctrl-C gets through at once
                    try:
                        frames, done_runs = finished.next(timeout=POLL_S)
                        break
                    except multiprocessing.TimeoutError:
                        continue
                runs += done_runs
                write_json(path, assemble(suite, trackers, sequences, runs, params))
                if progress:
                    progress(frames)
            pool.close()
        except BaseException:  # Ctrl-C or a failed sequence: stop the workers now
            pool.terminate()
            raise
        finally:
            pool.join()
    return assemble(suite, trackers, sequences, runs, params)
