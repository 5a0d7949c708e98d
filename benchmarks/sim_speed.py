"""Simulator speed: env steps per second at 640x480 with ground truth, in one and two processes.

    python benchmarks/sim_speed.py [--json] [--scenario quick/001] [--steps 300] [--repeats 5]
                                   [--plate VIDEO_OR_FOLDER [--plate-frames A:B]]

Each figure is the median of ``--repeats`` runs of ``--steps`` steps (the machine is shared and
noisy). Two processes use Gymnasium's async vector env (shared memory, no copy of the batch,
one OpenCV thread per worker); a vector step counts as two env steps. Two independent processes
(one OpenCV thread each, each stepping its own env, as ``handtrack bench --jobs 2`` runs) give
the throughput without the vector env's own cost: their steps/s summed. The same scene without
the arm and hand (``[scene] hand = false``), run in turn with the one-process runs, gives the
floor the rest of a step (physics, room, noise, truth) sets, and so what the hand layer costs.
With ``--plate`` the scenario runs over that plate (read and measured once per env, before the
clock starts). ``--against quick/001`` also runs that scenario in turn with the one-process runs
and gives the ratio of the two (a twin's speed against the quick suite's, in one machine state).
The same scene with the user's other hand raised all the clip (``scene.other_hand = "moving"``,
``other_motion.in_view = 1``; a scenario that has the other hand runs it as it is, and without
it for the one-hand figure), also in turn, gives the two-hand figure and its ratio to one hand.
A fresh process's first ``reset()`` of the scenario, imports included, is timed with an empty
and with a filled compile cache (:mod:`fresh_process`). With ``--json`` the last line is
``{"steps_per_s": ..., "steps_per_s_2proc": ..., "steps_per_s_2indep": ...,
"steps_per_s_no_hand": ..., "steps_per_s_two_hands": ..., "two_hands_ratio": ...,
"first_reset_s_cold": ..., "first_reset_s_warm": ..., "against": ..., "ratio": ...}``.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import multiprocessing
import statistics
import time

import cv2
import gymnasium as gym
import numpy as np
from fresh_process import first_call_seconds

import handsim  # noqa: F401  (registers the env)
from handsim.cli import args
from handsim.errors import HandsimError
from handsim.world.scenario import load_scenario
from handsim.world.settings import OtherMotion


def one_and_two_hands(scenario):
    """(the scene with one hand, the same scene with the other hand too)."""
    if scenario.scene.other_hand != "off":
        one = dataclasses.replace(scenario, other_motion=None,
                                  scene=dataclasses.replace(scenario.scene, other_hand="off"))
        return one, scenario
    two = dataclasses.replace(scenario, other_motion=OtherMotion(in_view=1.0),
                              scene=dataclasses.replace(scenario.scene, other_hand="moving"))
    return scenario, two


def one_process(scenario, steps: int) -> float:
    env = gym.make("handsim/HandTracking-v1", scenario=scenario)
    obs, info = env.reset(seed=0)
    action = np.array([320, 240], np.float32)
    start = time.perf_counter()
    for _ in range(steps):
        obs, _, term, _, info = env.step(action)
        if term:
            env.reset()
    rate = steps / (time.perf_counter() - start)
    env.close()
    return rate


def _worker_env(scenario) -> gym.Env:
    cv2.setNumThreads(1)  # one process per core: OpenCV's own threads would only contend
    return gym.make("handsim/HandTracking-v1", scenario=scenario)


def two_processes(scenario, steps: int) -> float:
    # copy=False: the batch is read from shared memory in place, not copied each step.
    envs = gym.vector.AsyncVectorEnv([functools.partial(_worker_env, scenario)] * 2, copy=False)
    envs.reset(seed=0)
    action = np.full((2, 2), 100, np.float32)
    start = time.perf_counter()
    for _ in range(steps):
        envs.step(action)  # autoreset handles episode ends
    rate = 2 * steps / (time.perf_counter() - start)
    envs.close()
    return rate


def _independent_worker(scenario, steps: int, out) -> None:
    cv2.setNumThreads(1)  # one process per core
    out.put(one_process(scenario, steps))


def independent(scenario, steps: int, n: int = 2) -> float:
    """Summed steps/s of ``n`` processes each stepping its own env at once."""
    ctx = multiprocessing.get_context("spawn")
    out = ctx.Queue()
    procs = [ctx.Process(target=_independent_worker, args=(scenario, steps, out))
             for _ in range(n)]
    for p in procs:
        p.start()
    total = sum(out.get() for _ in procs)
    for p in procs:
        p.join()
    return total


def first_resets(name: str) -> tuple[float, float]:
    """(cold, warm) seconds of a fresh process's imports and first ``reset()`` of ``name``."""
    return first_call_seconds(f"""
import gymnasium as gym
import handsim
env = gym.make("handsim/HandTracking-v1", scenario={name!r})
env.reset(seed=0)
""")


def main() -> None:
    p = args.Parser(prog="sim_speed.py", description=__doc__.splitlines()[0])
    p.add_argument("--json", action="store_true")
    p.add_argument("--scenario", default="quick/001")
    p.add_argument("--steps", type=args.positive, default=300)
    p.add_argument("--repeats", type=args.positive, default=5)
    p.add_argument("--against", default=None, help="a scenario to compare with, in turn")
    args.plate_options(p)
    a = p.parse_args()
    try:
        scenario, both = one_and_two_hands(args.over_plate(load_scenario(a.scenario), a))
        bare = dataclasses.replace(scenario, scene=dataclasses.replace(scenario.scene,
                                                                       hand=False))
        other = None if a.against is None else load_scenario(a.against)
        one, no_hand, two_hands, against = [], [], [], []
        for _ in range(a.repeats):  # in turn: their ratio is measured in one machine state
            one.append(one_process(scenario, a.steps))
            no_hand.append(one_process(bare, a.steps))
            two_hands.append(one_process(both, a.steps))
            if other is not None:
                against.append(one_process(other, a.steps))
    except HandsimError as exc:  # a bad scenario or plate: one line, before any worker starts
        p.exit(args.EXIT_USER_ERROR, f"{p.prog}: error: {exc}\n")
    two = [two_processes(scenario, a.steps) for _ in range(a.repeats)]
    indep = [independent(scenario, a.steps) for _ in range(a.repeats)]
    r1, r2, r3 = statistics.median(one), statistics.median(two), statistics.median(indep)
    r0 = statistics.median(no_hand)
    over = f" over {a.plate}" if a.plate else ""
    print(f"scenario {a.scenario}{over}, {a.steps} steps x {a.repeats} runs, median")
    print(f"1 process : {r1:7.1f} steps/s  ({1000 / r1:.2f} ms/step)  runs: "
          + ", ".join(f"{v:.0f}" for v in one))
    print(f"2 process : {r2:7.1f} steps/s  ({r2 / r1:.2f}x)  runs: "
          + ", ".join(f"{v:.0f}" for v in two))
    print(f"2 independent: {r3:7.1f} steps/s  ({r3 / r1:.2f}x)  runs: "
          + ", ".join(f"{v:.0f}" for v in indep))
    print(f"no hand   : {r0:7.1f} steps/s  (the arm and hand cost {1000 / r1 - 1000 / r0:.2f} "
          "ms of a step)  runs: " + ", ".join(f"{v:.0f}" for v in no_hand))
    rt = statistics.median(two_hands)
    two_ratio = statistics.median(x / y for x, y in zip(two_hands, one, strict=True))
    print(f"two hands : {rt:7.1f} steps/s  ({two_ratio:.2f}x one hand, median of the runs' "
          "ratios)  runs: " + ", ".join(f"{v:.0f}" for v in two_hands))
    figures = {"steps_per_s": round(r1, 1), "steps_per_s_2proc": round(r2, 1),
               "steps_per_s_2indep": round(r3, 1), "steps_per_s_no_hand": round(r0, 1),
               "steps_per_s_two_hands": round(rt, 1), "two_hands_ratio": round(two_ratio, 3)}
    cold, warm = first_resets(a.scenario)
    print(f"first reset in a fresh process: {cold:.2f} s with an empty compile cache, "
          f"{warm:.2f} s with a filled one (imports included)")
    figures.update(first_reset_s_cold=round(cold, 2), first_reset_s_warm=round(warm, 2))
    if against:
        ra = statistics.median(against)
        ratio = statistics.median(x / y for x, y in zip(one, against, strict=True))
        print(f"against   : {ra:7.1f} steps/s on {a.against}; ratio {ratio:.2f}x (median of "
              "the runs' ratios)")
        figures.update(against=a.against, against_steps_per_s=round(ra, 1),
                       ratio=round(ratio, 3))
    if a.json:
        print(json.dumps(figures))


if __name__ == "__main__":
    main()
