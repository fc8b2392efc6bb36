"""Benchmark the environments' speed: symbolic env steps per second, and the physical mode's
real-time factor beside the headless loop's, measured side by side in one process on one core.

    .venv/bin/python tools/bench/bench_envs.py [--task cube_stacking] [--symbolic-steps 50000] [--physical-episodes 2]

- `symbolic`: `AssistEnv(task, mode="symbolic", observations=("state",))`, a seeded policy
  drawing among the masked actions by a precomputed table (so the policy costs next to
  nothing), resets without a seed (as a vector env resets), the human-alone time scored at every
  episode's end as in training: env steps (resets included in the time) per wall second;
- `physical`: the same env in physical mode with `state` observations and the no-help policy
  (the scene, the camera, perception and the intention model all run), simulated seconds per
  wall second, resets included (each seed's human-alone run, which scores relative efficiency
  once per seed for every policy evaluated on it, is timed apart); beside it `headless_loop`: `testbed scenario run` of the IRL paper's Fig. 10
  (`run_scenario`, the loop with perception as it runs today), so the ratio
  `physical_vs_headless` says whether the env costs anything over the loop it drives.
Prints one JSON object, the machine included. Not a test.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from testbed.machine import describe_machine  # noqa: E402


def _one_core() -> None:
    import cv2
    import torch

    torch.set_num_threads(1)
    cv2.setNumThreads(1)


def symbolic(task: str, steps: int) -> dict:
    from testbed.envs.assist_env import AssistEnv

    env = AssistEnv(task, mode="symbolic", observations=("state",))
    env.reset(seed=0)
    picks = np.random.default_rng(0).random(steps + 1000)
    done, k, episodes = True, 0, 0
    started = time.perf_counter()
    while k < steps:
        if done:
            env.reset()
            episodes += 1
        allowed = np.flatnonzero(env.action_masks())
        _, _, term, trunc, _ = env.step(int(allowed[int(picks[k] * len(allowed))]))
        done = term or trunc
        k += 1
    wall = time.perf_counter() - started
    return {"env_steps": k, "episodes": episodes, "wall_s": round(wall, 3), "steps_per_s": round(k / wall)}


def physical(task: str, episodes: int) -> dict:
    from testbed.envs.assist_env import AssistEnv

    env = AssistEnv(task, mode="physical", observations=("state",))
    simulated = wall = alone = 0.0
    for seed in range(episodes):
        started = time.perf_counter()
        env.loop.time_alone(seed)  # the human alone, once per seed (an evaluation shares it between policies)
        alone += time.perf_counter() - started
        started = time.perf_counter()
        env.reset(seed=seed)
        done = False
        while not done:
            _, _, term, trunc, info = env.step(env.wait_action)
            done = term or trunc
        wall += time.perf_counter() - started
        simulated += info["time_s"]
    env.close()
    return {"episodes": episodes, "simulated_s": round(simulated, 1), "wall_s": round(wall, 1),
            "real_time_factor": round(simulated / wall, 2), "human_alone_wall_s": round(alone, 1)}


def headless_loop() -> dict:
    from testbed.app.scenario_runner import run_scenario
    from testbed.tasks.scenario import load_scenario

    scenario = load_scenario(ROOT / "tasks/cube_stacking/scenarios/fig10.yaml")
    started = time.perf_counter()
    result = run_scenario(scenario)
    wall = time.perf_counter() - started
    return {"scenario": "cube_stacking/fig10", "passed": result.passed, "simulated_s": round(result.simulated_s, 1),
            "wall_s": round(wall, 1), "real_time_factor": round(result.simulated_s / wall, 2)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="cube_stacking")
    parser.add_argument("--symbolic-steps", type=int, default=50_000)
    parser.add_argument("--physical-episodes", type=int, default=2)
    args = parser.parse_args()
    _one_core()
    out = {"task": args.task, "symbolic": symbolic(args.task, args.symbolic_steps)}
    if args.physical_episodes:
        out["headless_loop"] = headless_loop()
        out["physical"] = physical(args.task, args.physical_episodes)
        out["physical_vs_headless"] = round(out["physical"]["real_time_factor"]
                                            / out["headless_loop"]["real_time_factor"], 2)
    out["machine"] = describe_machine()
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
