"""Where the bench's jobs run: in this process, a pool of watched worker processes, or Ray.

A job (:class:`~handsim.eval.bench.workers.Job`) is one sequence x seed with all its trackers
in lockstep; every executor yields ``(job, result)`` as jobs finish, in any order, and the bench
writes results as they come. The scores never depend on the executor (each job is a pure
function of its arguments, and a tracker's scores do not depend on its company).

- ``local``: up to ``jobs`` spawn workers (:mod:`~handsim.eval.bench.workers`), never more
  than there are jobs, longest jobs first. Jobs of built-in trackers only run in this process
  when ``jobs`` is 1; a user's tracker always runs in a worker, so that nothing it does can
  take the bench down. A worker that dies, or a user tracker's call that outlasts its time
  limit (the worker is killed), fails that tracker's run with one line, and the job runs
  again without it in a new worker. Ctrl-C and SIGTERM kill the workers at once.
- ``ray``: the same jobs as Ray tasks, on ``ray.init(address)`` (a running cluster) or a
  local Ray of ``jobs`` CPUs. Ray is an optional extra: ``pip install -e '.[ray]'``. A Ray
  worker that dies fails the runs of that job's user trackers.
"""

from __future__ import annotations

import os
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from multiprocessing.connection import wait

from handsim.errors import HandsimError
from handsim.eval.bench.workers import Job, Watch, Worker, over_time

EXECUTORS = ("local", "ray")
POLL_S = 0.2  # [s] how often the main process looks up from waiting for workers
Fn = Callable[[Job, Watch | None], object]
Status = Callable[[str], None]


def _has_user(jobs: Sequence[Job]) -> bool:
    from handsim.eval.scoring.sequence import is_user

    return any(is_user(t) for j in jobs for t in j.trackers)


def run_local(fn: Fn, jobs: Sequence[Job], processes: int, status: Status | None = None
              ) -> Iterator[tuple[Job, object]]:
    processes = min(processes, len(jobs))
    if processes == 1 and not _has_user(jobs):
        for job in jobs:
            yield job, fn(job, None)
        return
    if jobs:
        yield from _pool(fn, jobs, processes, status)


def _pool(fn: Fn, jobs: Sequence[Job], processes: int, status: Status | None
          ) -> Iterator[tuple[Job, object]]:
    pending, idle, busy = deque(jobs), [], []
    try:
        while pending or busy:
            while pending and len(busy) < processes:
                w = idle.pop() if idle else Worker()
                if not w.process.is_alive():  # ended while idle (a tracker's leftover thread)
                    w.kill()
                    continue
                w.send(fn, pending.popleft())
                busy.append(w)
            ready = set(wait([w.conn for w in busy] + [w.process.sentinel for w in busy],
                             timeout=POLL_S))
            for w in list(busy):
                if w.conn in ready or w.process.sentinel in ready:
                    try:
                        kind, answer = w.conn.recv()
                    except (EOFError, OSError):  # it died: the tracker it was calling failed
                        busy.remove(w)
                        pending.appendleft(_culprit(w, w.death()))
                        w.kill()
                        continue
                    busy.remove(w)
                    idle.append(w)
                    if kind == "error":
                        raise answer
                    yield w.job, answer
                else:
                    name, frame, spent = w.calling()
                    if name is not None and _is_user(name) and spent > w.job.time_limit:
                        w.kill()
                        busy.remove(w)
                        pending.appendleft(w.job.without(
                            name, frame, over_time(name, w.job.time_limit, frame)))
            if status is not None:
                status(", ".join(f"{w.job.sequence} f{w.calling()[1]}/{w.job.frames}"
                                 for w in busy))
    finally:  # done, Ctrl-C, SIGTERM or a failed job: no worker outlives the bench
        for w in busy + idle:
            w.kill()


def _is_user(name: str) -> bool:
    from handsim.eval.scoring.sequence import is_user

    return is_user(name)


def _culprit(w: Worker, death: str) -> Job:
    """The job of dead worker ``w`` again, without the user tracker it was calling (or, dead
    between calls, without every user tracker in it); a built-in tracker's death is a bug."""
    job = w.job
    name, frame, _ = w.calling()
    where = f"at frame {frame} of {job.sequence}"
    if name is not None and _is_user(name):
        return job.without(name, frame, f"tracker {name}: {death} {where}")
    users = [t for t in job.running() if _is_user(t)]
    if name is not None or not users:
        raise RuntimeError(f"a bench worker running {', '.join(job.running())} on "
                           f"{job.sequence} (seed {job.seed}): {death} {where}")
    for t in users:
        job = job.without(t, frame, f"tracker {t}: {death} {where}, between tracker calls")
    return job


def _import_ray():
    try:
        import ray
    except ImportError:
        raise HandsimError("--executor ray needs Ray: pip install -e '.[ray]' (or pip install "
                           "'handsim[ray]')") from None
    return ray


def run_ray(fn: Fn, jobs: Sequence[Job], processes: int, address: str | None
            ) -> Iterator[tuple[Job, object]]:
    ray = _import_ray()
    started = not ray.is_initialized()
    if started:
        try:
            if address:
                ray.init(address=address, log_to_driver=False)
            else:
                ray.init(num_cpus=processes, log_to_driver=False, include_dashboard=False)
        except (ConnectionError, RuntimeError, ValueError) as exc:
            raise HandsimError(f"cannot reach a Ray cluster at {address or 'a new local one'}: "
                               f"{' '.join(str(exc).split())[:200]}; start one with ray start "
                               "--head, or leave out --address") from None
    task = ray.remote(num_cpus=1, max_retries=0)(_ray_job)
    pending = {task.remote(fn, j): j for j in jobs}
    try:
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1, timeout=POLL_S)
            for ref in done:
                job = pending.pop(ref)
                try:
                    result = ray.get(ref)
                except ray.exceptions.RayError as exc:
                    again = _ray_died(job, exc)
                    pending[task.remote(fn, again)] = again
                    continue
                yield job, result
    except BaseException:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise
    finally:
        if started:
            ray.shutdown()


def _ray_died(job: Job, exc: BaseException) -> Job:
    """``job`` again without its user trackers, after its Ray worker died running it."""
    users = [t for t in job.running() if _is_user(t)]
    if not users or isinstance(exc, HandsimError):
        raise exc
    why = f"the Ray worker died ({type(exc).__name__}) running {job.sequence}"
    for t in users:
        job = job.without(t, 0, f"tracker {t}: {why}")
    return job


def _ray_job(fn, job):
    import cv2

    cv2.setNumThreads(1)
    return fn(job, Watch(job))


def check(executor: str, address: str | None) -> None:
    """One-line errors for an unknown executor, or an address without Ray."""
    if executor not in EXECUTORS:
        raise HandsimError(f"unknown executor {executor!r}; choose {' or '.join(EXECUTORS)}")
    if address and executor != "ray":
        raise HandsimError("--address is for --executor ray")


def run(fn: Fn, jobs: Sequence[Job], executor: str = "local", processes: int | None = None,
        address: str | None = None, status: Status | None = None
        ) -> Iterator[tuple[Job, object]]:
    """``(job, fn(job, watch))`` for every job, as they finish, on ``executor``; ``status``
    is told, as jobs run, which sequence and frame each running job is at."""
    check(executor, address)
    processes = max(1, processes or os.cpu_count() or 1)
    if executor == "ray":
        return run_ray(fn, jobs, processes, address)
    return run_local(fn, jobs, processes, status)
