"""Where the bench's jobs run: in this process, a local process pool, or a Ray cluster.

A job is one sequence x seed with all its trackers in lockstep; every executor yields
``(job, runs)`` as jobs finish, in any order, and the bench writes results as they come. The
scores never depend on the executor (each job is a pure function of its arguments).

- ``local``: a spawn pool of ``jobs`` processes (one: this process), longest jobs first.
  Workers ignore Ctrl-C (the main process stops them at once) and exit when the main process
  dies.
- ``ray``: the same jobs as Ray tasks, on ``ray.init(address)`` (a running cluster) or a
  local Ray of ``jobs`` CPUs. Ray is an optional extra: ``pip install -e '.[ray]'``.
"""

from __future__ import annotations

import multiprocessing
import os
import time
from collections.abc import Callable, Iterator, Sequence
from multiprocessing import get_context

from handsim.errors import HandsimError

EXECUTORS = ("local", "ray")
POLL_S = 0.2  # [s] how often the main process looks up from waiting for workers
ORPHAN_POLL_S = 0.5  # [s] how often a worker checks that its parent is alive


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


def _call(work: tuple) -> tuple[tuple, list[dict]]:
    fn, job = work
    return job, fn(job)


def run_local(fn: Callable[[tuple], list[dict]], jobs: Sequence[tuple], processes: int
              ) -> Iterator[tuple[tuple, list[dict]]]:
    if processes == 1 or len(jobs) <= 1:
        for job in jobs:
            yield job, fn(job)
        return
    pool = get_context("spawn").Pool(processes, initializer=_worker_init,
                                      initargs=(os.getpid(),))
    try:
        finished = pool.imap_unordered(_call, [(fn, j) for j in jobs])
        for _ in jobs:
            while True:  # a wait with a timeout, so that Ctrl-C gets through at once
                try:
                    yield finished.next(timeout=POLL_S)
                    break
                except multiprocessing.TimeoutError:
                    continue
        pool.close()
    except BaseException:  # Ctrl-C or a failed job: stop the workers now
        pool.terminate()
        raise
    finally:
        pool.join()


def _import_ray():
    try:
        import ray
    except ImportError:
        raise HandsimError("--executor ray needs Ray: pip install -e '.[ray]' (or pip install "
                           "'handsim[ray]')") from None
    return ray


def run_ray(fn: Callable[[tuple], list[dict]], jobs: Sequence[tuple], processes: int,
            address: str | None) -> Iterator[tuple[tuple, list[dict]]]:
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
    task = ray.remote(num_cpus=1)(_ray_job)
    pending = {task.remote(fn, j): j for j in jobs}
    try:
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1, timeout=POLL_S)
            for ref in done:
                job = pending.pop(ref)
                yield job, ray.get(ref)
    except BaseException:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise
    finally:
        if started:
            ray.shutdown()


def _ray_job(fn, job):
    import cv2

    cv2.setNumThreads(1)
    return fn(job)


def check(executor: str, address: str | None) -> None:
    """One-line errors for an unknown executor, or an address without Ray."""
    if executor not in EXECUTORS:
        raise HandsimError(f"unknown executor {executor!r}; choose {' or '.join(EXECUTORS)}")
    if address and executor != "ray":
        raise HandsimError("--address is for --executor ray")


def run(fn: Callable[[tuple], list[dict]], jobs: Sequence[tuple], executor: str = "local",
        processes: int | None = None, address: str | None = None
        ) -> Iterator[tuple[tuple, list[dict]]]:
    """``(job, fn(job))`` for every job, as they finish, on ``executor``."""
    check(executor, address)
    processes = max(1, processes or os.cpu_count() or 1)
    if executor == "ray":
        return run_ray(fn, jobs, processes, address)
    return run_local(fn, jobs, processes)
