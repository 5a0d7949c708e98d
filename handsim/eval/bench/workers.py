"""The bench's worker processes: long-lived spawn processes, one job at a time, each watched.

A job (:class:`Job`) is one sequence x seed with its trackers in lockstep. A worker receives
jobs on its own pipe and answers each with its result or its exception. Before every call of a
tracker it writes, into a small array shared with the main process (its *slot*), which tracker
it calls, at which frame, when the call began and how long that tracker has run so far. When a
worker dies (a tracker's segfault, ``os._exit``, a signal) or a call outlasts its tracker's
time limit, the main process (:mod:`~handsim.eval.bench.executors`) reads the slot to name the
culprit. In a worker SIGINT is ignored, so a ``KeyboardInterrupt`` or ``SystemExit`` there is
the tracker's own doing and counts as its failure.
"""

from __future__ import annotations

import os
import signal
import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass, replace
from multiprocessing import get_context
from typing import Any

#: The slot's fields: tracker index in the job (-1: no tracker call running), frame, when the
#: call began [s, time.monotonic, shared by all processes], that tracker's time before it [s].
TRACKER, FRAME, BEGAN, SPENT = range(4)
SLOT_SIZE = 4
#: [s] how long a worker that closed its pipe may take to end before it is killed
DEATH_S = 5.0
ORPHAN_POLL_S = 0.5  # [s] how often a worker checks that its parent is alive
#: [s per frame] a user tracker's default time limit per run: a tracker at 1 frame a second,
#: 30 times slower than real time, still finishes; one that hangs is stopped within minutes.
DEFAULT_S_PER_FRAME = 1.0


@dataclass(frozen=True)
class Job:
    """One unit of work: a sequence x seed, every tracker in lockstep (picklable)."""

    spec: Any  # the scenario: a name, a path or a Scenario
    seed: int
    trackers: tuple[str, ...]
    params: Mapping[str, dict] | None
    criterion: str
    sequence: str  # its name, as the results and messages say it
    frames: int
    time_limit: float  # [s] a user tracker's time per run (make, init and every update)
    #: (tracker, frame, line): user trackers that ended an earlier attempt at this job.
    gone: tuple[tuple[str, int, str], ...] = ()
    #: (tracker, folder): trackers that answer from their result files in that folder.
    replays: tuple[tuple[str, str], ...] = ()
    vot: bool = True  # VOT's reset protocol beside each run

    def without(self, name: str, frame: int, why: str) -> Job:
        """This job again, ``name`` recorded as failed at ``frame`` (saying ``why``)."""
        return replace(self, gone=(*self.gone, (name, frame, why)))

    def running(self) -> list[str]:
        """The trackers still called in this job."""
        gone = {g[0] for g in self.gone}
        return [t for t in self.trackers if t not in gone]


class TimeLimit(Exception):
    """A user tracker's run outlasted its time limit."""


class Exited(Exception):
    """A user tracker raised SystemExit or KeyboardInterrupt (its failure, not the bench's)."""


def over_time(name: str, limit: float, frame: int) -> str:
    return f"tracker {name}: exceeded the time limit of {limit:g} s at frame {frame}"


class Watch:
    """What a worker's job tells the main process, through ``slot``, as it runs: it makes the
    job's trackers and times each call (``run_sequence(watch=...)``), and as an observer in
    front of ``inner`` it records the frame."""

    def __init__(self, job: Job, slot=None, inner=None) -> None:
        from handsim.eval.scoring.sequence import is_user

        self.job, self.inner = job, inner
        self.slot = slot if slot is not None else [-1.0] * SLOT_SIZE
        self.gone = {name: (frame, why) for name, frame, why in job.gone}
        self.spent = {name: 0.0 for name in job.trackers}
        self.user = {name: is_user(name) for name in job.trackers}
        self.index = {name: i for i, name in enumerate(job.trackers)}
        self.slot[TRACKER], self.slot[FRAME] = -1, 0

    def frame(self, k, obs, info, env) -> None:
        self.slot[FRAME] = k
        if self.inner is not None:
            self.inner.frame(k, obs, info, env)

    def output(self, name, k, result) -> None:
        if self.inner is not None:
            self.inner.output(name, k, result)

    def make(self, name: str, **params):
        """Tracker ``name`` made, and its ``init`` and ``update`` timed (:meth:`call`); the
        tracker object itself, so that what it is stays visible to ``run_sequence``."""
        import tracker

        made = self.call(name, tracker.make, name, **params)
        init, update = made.init, made.update
        made.init = lambda frame, box: self.call(name, init, frame, box)
        made.update = lambda frame: self.call(name, update, frame)
        return made

    def call(self, name: str, fn, *args, **kwargs):
        """``fn(*args)`` as tracker ``name``'s call: timed, named in the slot."""
        slot, began = self.slot, time.monotonic()
        slot[BEGAN], slot[SPENT] = began, self.spent[name]
        slot[TRACKER] = self.index[name]  # last: the main process reads the others after it
        try:
            return fn(*args, **kwargs)
        except (SystemExit, KeyboardInterrupt) as exc:
            if not self.user[name]:
                raise
            said = f" ({exc})" if str(exc) else ""
            raise Exited(f"tracker {name}: raised {type(exc).__name__}{said} at frame "
                         f"{int(slot[FRAME])}") from None
        finally:
            slot[TRACKER] = -1
            self.spent[name] += time.monotonic() - began
            if self.user[name] and self.spent[name] > self.job.time_limit:
                raise TimeLimit(over_time(name, self.job.time_limit, int(slot[FRAME])))


def _serve(conn, slot, parent: int) -> None:
    """A worker's life: jobs from ``conn`` until None or the pipe closes, each answered with
    ``("ok", result)`` or ``("error", exception)``."""
    import cv2

    cv2.setNumThreads(1)  # one process per core: OpenCV's own threads would only contend
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the main process's to handle
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True).start()
    while True:
        try:
            task = conn.recv()
        except (EOFError, OSError):
            return
        if task is None:
            return
        fn, job = task
        try:
            answer = ("ok", fn(job, Watch(job, slot)))
        except BaseException as exc:  # the main process raises it
            answer = ("error", exc)
        try:
            conn.send(answer)
        except Exception as exc:  # an exception that does not pickle: its text does
            conn.send(("error", RuntimeError(f"{type(answer[1]).__name__}: {answer[1]}; "
                                             f"and it cannot be sent: {exc}")))


def _exit_with_parent(parent: int) -> None:
    """End this worker once its parent is gone (killed with SIGKILL, it cannot stop us)."""
    while os.getppid() == parent:
        time.sleep(ORPHAN_POLL_S)
    os._exit(1)


class Worker:
    """A worker process as the main process holds it: its pipe, its slot, its job."""

    def __init__(self) -> None:
        ctx = get_context("spawn")
        self.slot = ctx.RawArray("d", SLOT_SIZE)
        self.slot[TRACKER] = -1
        self.conn, child = ctx.Pipe()
        self.process = ctx.Process(target=_serve, args=(child, self.slot, os.getpid()),
                                   daemon=True)
        self.process.start()
        child.close()
        self.job: Job | None = None

    def send(self, fn, job: Job) -> None:
        self.job = job
        self.slot[TRACKER], self.slot[FRAME] = -1, 0
        self.conn.send((fn, job))

    def calling(self) -> tuple[str | None, int, float]:
        """(the tracker being called or None, the frame, its run time so far [s])."""
        slot = self.slot
        index = int(slot[TRACKER])
        frame, began, spent = int(slot[FRAME]), slot[BEGAN], slot[SPENT]
        if index < 0 or self.job is None or int(slot[TRACKER]) != index:
            return None, frame, 0.0
        return self.job.trackers[index], frame, spent + time.monotonic() - began

    def death(self) -> str:
        """How the process ended, in words (it has closed its pipe: it is ending)."""
        self.process.join(DEATH_S)
        if self.process.exitcode is None:
            self.process.kill()
            self.process.join()
        code = self.process.exitcode
        if code is not None and code < 0:
            try:
                return f"the worker died ({signal.Signals(-code).name})"
            except ValueError:
                return f"the worker died (signal {-code})"
        return f"the worker exited with status {code}"

    def kill(self) -> None:
        if self.process.is_alive():
            self.process.kill()
        self.process.join()
        self.conn.close()
