"""The bench: every tracker on every sequence x seed of a suite, scored, in parallel, resumable.

A sequence is rendered once per seed and all requested trackers run on its frames in lockstep
(the simulator costs more than a tracker), so the unit of work is a sequence x seed; its runs
are written to ``results.json`` as soon as it finishes, atomically, and ``resume`` skips the
runs already there. Scores depend only on the scenario files, the seeds and the trackers'
parameters, never on the number of processes or the executor
(:mod:`~handsim.eval.bench.executors`); ``ms_per_frame`` is a measurement and varies.
Each job also draws, in its worker, a strip and a clip of every run that lost the hand
(:mod:`~handsim.eval.bench.failure_strips`); they are written into ``failures/`` as the job
finishes, so a resumed run keeps them.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Mapping, Sequence
from contextlib import closing
from pathlib import Path

from handsim.errors import HandsimError
from handsim.eval.bench import executors, failure_strips, paper, results, standard
from handsim.eval.bench.results import BOXES, RESULTS
from handsim.eval.bench.workers import DEFAULT_S_PER_FRAME, Job, Watch
from handsim.eval.formats import result_files, strict_json
from handsim.eval.formats.outputs import atomic
from handsim.eval.formats.sequence_ids import sequence_id
from handsim.eval.scoring import stats
from handsim.eval.scoring.sequence import DEFAULT_CRITERION, check_trackers, run_sequence
from handsim.render.ground_truth import CRITERIA
from handsim.world.scenario import MAX_SEED, SUITES, Scenario, load_scenario, scenario_names
from tracker.registry import BENCH


def suite_scenarios(suite: str) -> list[str]:
    """Scenario names of a shipped suite, one shipped scenario (``quick/001``), or the .toml
    files of a folder (or one file)."""
    if suite in SUITES:
        return scenario_names(suite)
    if suite in scenario_names():
        return [suite]
    path = Path(suite)
    if path.is_dir():
        files = sorted(str(p) for p in path.glob("*.toml"))
        if not files:
            raise HandsimError(f"suite folder {suite!r} holds no .toml scenario files")
        return files
    if path.suffix == ".toml" and path.is_file():
        return [str(path)]
    raise HandsimError(f"unknown suite {suite!r}: use {', '.join(SUITES)}, one shipped "
                       "scenario such as quick/001, or a folder of .toml scenario files")


def load_suite(suite: str | Sequence[Scenario]) -> tuple[list, list[Scenario]]:
    """The suite's scenario specs and scenarios (a name, folder or file, or the scenarios
    themselves); two with one name would collide in results."""
    if isinstance(suite, str):
        names = suite_scenarios(suite)
        scenarios = [load_scenario(n) for n in names]
    else:
        names = scenarios = list(suite)
    first: dict[str, str] = {}
    for spec, s in zip(names, scenarios, strict=True):
        if s.name in first:
            raise HandsimError(f"{first[s.name]} and {spec} are both named {s.name!r}; give each "
                               "scenario its own name (the name key, or the file name)")
        first[s.name] = str(spec) if isinstance(spec, str) else s.name
    return names, scenarios


def sequence_entries(scenarios: Sequence[Scenario], seeds: int = 1) -> list[dict]:
    """What the results say of each sequence: name, type, frames, and the seeds it runs with
    (the scenario's seed, then the next ``seeds - 1``)."""
    if seeds < 1:
        raise HandsimError(f"--seeds must be a whole number >= 1, got {seeds}")
    return [{"name": s.name, "type": s.type, "frames": s.frames,
             "seeds": [(s.seed + k) % (MAX_SEED + 1) for k in range(seeds)]} for s in scenarios]


def check_replays(replays: Mapping[str, Path], trackers: Sequence[str],
                  sequences: Sequence[Mapping], out: Path) -> None:
    """One-line errors, before any work, for a result folder named as another tracker, inside
    the ``boxes/`` this run writes, or without a file for a sequence
    (:func:`~handsim.eval.formats.result_files.find`)."""
    for name, folder in replays.items():
        if folder.resolve().is_relative_to((out / BOXES).resolve()):
            raise HandsimError(f"--results {folder} lies inside {out / BOXES}, which this bench "
                               "writes; copy the results elsewhere or give another --out")
        if name in trackers:
            raise HandsimError(f"results {folder} are named {name!r}, as a tracker of this run; "
                               "rename the folder (its name names the tracker)")
        if not folder.is_dir():
            raise HandsimError(f"--results {folder} is not a folder; give a folder of result "
                               "files, one per sequence (SEQ.txt)")
        for s in sequences:
            for seed in s["seeds"]:
                result_files.find(folder, sequence_id(s["name"], seed))


def run_job(job: Job, watch: Watch | None = None
            ) -> tuple[list[dict], dict[str, bytes], dict[str, str]]:
    """One unit of work: a sequence x seed, every tracker in lockstep (picklable for workers);
    ``watch``: a worker's, that times and names each tracker call.

    Its runs, the failure strips and clips of those that lost the hand (file name: bytes),
    and every run's result files (path in ``boxes/``: text); made here, where the frames are,
    and written by the process that holds the results.
    """
    log = failure_strips.FrameLog()
    if watch is not None:
        watch.inner = log  # the watch records each frame's number, then shows it to the log
    traces: dict = {}
    runs = run_sequence(job.spec, list(job.trackers), job.params, job.seed, job.criterion,
                        observer=log if watch is None else watch, watch=watch,
                        replays={name: Path(folder) for name, folder in job.replays},
                        traces=traces, vot=job.vot)
    texts = {}
    for run in runs:
        trace = traces.get(run["tracker"])
        if trace is not None and not run.get("failed"):
            sequence = sequence_id(run["sequence"], run["seed"])
            for path, text in trace.files(sequence).items():
                texts[f"{_folder_name(run['tracker'])}/{path}"] = text
    return runs, failure_strips.pictures(runs, log), texts


def _folder_name(tracker: str) -> str:
    """A tracker's folder in ``boxes/`` (an import path's ``:`` is not a file name)."""
    return tracker.replace(":", ".").replace("/", ".")


def write_texts(out: Path, runs: Sequence[Mapping], texts: Mapping[str, str]) -> None:
    """A finished job's result files, each written atomically under ``out/boxes``, after
    those an earlier run left for its runs are removed (a run that failed writes none)."""
    for run in runs:
        where = result_files.paths(out / BOXES / _folder_name(run["tracker"]),
                                   sequence_id(run["sequence"], run["seed"]))
        for path in (where.boxes, where.times, where.reset):
            path.unlink(missing_ok=True)
    for rel, text in texts.items():
        path = out / BOXES / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic(path) as tmp:
            tmp.write_text(text)


def assemble(suite: str, trackers: Sequence[str], sequences: list[dict], runs: list[dict],
             params: Mapping[str, dict] | None = None,
             criterion: str = DEFAULT_CRITERION, vot: bool = True) -> dict:
    """The results document: runs in a fixed order, per-type sums of Table 2 (each sequence's
    mean over its seeds) and their 95 % intervals (:mod:`handsim.eval.scoring.stats`)."""
    order = {s["name"]: i for i, s in enumerate(sequences)}
    rank = {t: i for i, t in enumerate(trackers)}
    runs = sorted(runs, key=lambda r: (order[r["sequence"]], r.get("seed") or 0,
                                       rank[r["tracker"]]))
    types = sorted({s["type"] for s in sequences})
    by_type = {t: {ty: 0.0 for ty in types} for t in trackers}
    episodes: dict[tuple[str, str], list[int]] = {}  # (tracker, sequence): tracked per seed
    for r in runs:
        episodes.setdefault((r["tracker"], r["sequence"]), []).append(r["tracked_frames"])
    kind = {s["name"]: s["type"] for s in sequences}
    for (t, name), got in episodes.items():
        by_type[t][kind[name]] += sum(got) / len(got)
    by_type = {t: {ty: _number(v) for ty, v in row.items()} for t, row in by_type.items()}
    frames = {ty: sum(s["frames"] for s in sequences if s["type"] == ty) for ty in types}
    doc = {
        "schema_version": results.SCHEMA_VERSION,
        "run": results.identity(suite, trackers, params or {}, sequences, criterion, vot),
        "suite": suite,
        "criterion": criterion,
        "trackers": list(trackers),
        "params": {t: dict((params or {}).get(t, {})) for t in trackers},
        "sequences": sequences,
        "frames_by_type": frames,
        "runs": runs,
        "by_type": by_type,
        "intervals": {t: stats.shares(runs, sequences, t) for t in trackers},
        "paper": {"table1_frames": paper.FRAMES, "table2": paper.TABLE2,
                  "ms_per_frame": paper.MS_PER_FRAME},
    }
    doc["standard"] = standard.by_tracker(doc)
    return doc


def _number(v: float) -> int | float:
    return int(v) if float(v).is_integer() else round(v, 1)


def write_json(path: Path, data: dict) -> None:
    """Write atomically: an interrupted write leaves the previous file whole."""
    with atomic(path) as tmp:
        tmp.write_text(strict_json.dumps(data, indent=1))


def bench(suite: str | Sequence[Scenario] = "quick",
          trackers: Sequence[str] = BENCH,
          jobs: int | None = None, out: Path = Path("results"), resume: bool = False,
          params: Mapping[str, dict] | None = None,
          progress: Callable[[int], None] | None = None, force: bool = False, seeds: int = 1,
          criterion: str = DEFAULT_CRITERION, executor: str = "local",
          address: str | None = None, name: str | None = None,
          time_limit: float | None = None, status: Callable[[str], None] | None = None,
          replays: Mapping[str, Path] | None = None, vot: bool = True) -> dict:
    """Run the bench, writing ``out/results.json`` as sequences finish; returns the results.

    ``suite`` is a suite name, folder or file, or a list of scenarios (then ``name`` names
    it). An ``out`` holding another run's results is refused unless ``force`` (which replaces
    them); ``resume`` keeps the runs already saved for this very run. Every scenario runs with
    ``seeds`` seeds; ``criterion`` (``hull`` or ``mask``) is the one the tables show (runs keep
    both). A user's tracker has ``time_limit`` seconds per run (default: ``DEFAULT_S_PER_FRAME``
    a frame of the sequence), else its run fails; ``status`` is told, as jobs run, which
    sequence and frame each is at. A failed run (``failed``) is run again on ``resume``.
    ``replays`` adds trackers that answer from result files (name: their folder,
    :mod:`~handsim.eval.formats.result_files`), scored as the others; every run's own result
    files are written into ``out/boxes/TRACKER/``. ``vot`` False leaves VOT's reset protocol
    out (each tracker runs alone in its process: for a tracker whose instances share state).
    """
    if criterion not in CRITERIA:
        raise HandsimError(f"--criterion must be one of {', '.join(CRITERIA)}, got {criterion!r}")
    executors.check(executor, address)  # before any file is written
    trackers = list(trackers)
    replays = {t: Path(f) for t, f in (replays or {}).items()}
    if trackers or not replays:
        check_trackers(trackers, params)
    label = suite if isinstance(suite, str) else (name or "scenarios")
    specs, scenarios = load_suite(suite)
    sequences = sequence_entries(scenarios, seeds)
    check_replays(replays, trackers, sequences, out)
    params = {**(params or {}), **{t: {"results": str(f.resolve())} for t, f in replays.items()}}
    trackers += list(replays)
    path = out / RESULTS
    run = results.identity(label, trackers, params, sequences, criterion, vot)
    runs = [r for r in results.previous_runs(path, run, resume, force) if not r.get("failed")]
    out.mkdir(parents=True, exist_ok=True)
    if force:  # the replaced run's pictures must not stand beside the new results
        for stale in (RESULTS, *results.PICTURES):
            (out / stale).unlink(missing_ok=True)
        failure_strips.clear(out)
        shutil.rmtree(out / BOXES, ignore_errors=True)
    done = {(r["sequence"], r.get("seed"), r["tracker"]) for r in runs}
    todo = []
    for spec, s, entry in zip(specs, scenarios, sequences, strict=True):
        for seed in entry["seeds"]:
            missing = [t for t in trackers if (s.name, seed, t) not in done]
            if missing:
                limit = time_limit or s.frames * DEFAULT_S_PER_FRAME
                todo.append(Job(spec, seed, tuple(missing), params, criterion, s.name,
                                s.frames, limit, replays=tuple(
                                    (t, str(f)) for t, f in replays.items() if t in missing),
                                vot=vot))
            elif progress:
                progress(s.frames)
    write_json(path, assemble(label, trackers, sequences, runs, params, criterion, vot))
    # Longest first, so that the last job to finish is a short one.
    todo.sort(key=lambda job: -job.frames)
    with closing(executors.run(run_job, todo, executor, jobs, address, status)) as finished:
        for job, (new, pictures, texts) in finished:
            failure_strips.write(out, new, pictures)
            write_texts(out, new, texts)
            runs += new
            write_json(path, assemble(label, trackers, sequences, runs, params, criterion, vot))
            if progress:
                progress(job.frames)
    return assemble(label, trackers, sequences, runs, params, criterion, vot)
