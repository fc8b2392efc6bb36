"""Train the arm with sb3-contrib's MaskablePPO in symbolic mode (a tool, not a test).

    .venv/bin/python tools/train_assist.py cube_sorting --steps 200000 --out runs/ppo_cube_sorting.zip

The env is `testbed.envs`' AssistEnv of the task in symbolic mode with `state` observations
(the model state, the human's last and current action, the arm's own, the mask); the mask is
passed to MaskablePPO through the env's `action_masks()`. The seeds: `--seed` seeds the
policy's initialisation and the env's episode seeds. Prints one JSON object (the training
time, the machine, the greedy policy's mean scores over `--eval-seeds` symbolic episodes) and
writes the model to `--out` (with `.json` beside it: the task's rules digest, the env version,
the arguments), which `tools/eval_assist.py --policy` and `testbed.envs.baselines.MaskedPPO` read.
Needs the `[rl]` extra (`pip install -e '.[rl]'`; the test extra includes it).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from testbed.envs.assist_env import AssistEnv  # noqa: E402
from testbed.envs.baselines import MaskedPPO, episode  # noqa: E402
from testbed.machine import describe_machine  # noqa: E402


def train(task: str, steps: int, out: Path, seed: int = 0, population: str | None = None,
          n_envs: int = 4, eval_seeds: int = 50) -> dict:
    import torch
    from sb3_contrib import MaskablePPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    torch.set_num_threads(1)

    def one(k: int):
        def build():
            env = AssistEnv(task, mode="symbolic", population=population, observations=("state",))
            env.reset(seed=seed * 1000 + k)
            return env
        return build

    venv = DummyVecEnv([one(k) for k in range(n_envs)])
    model = MaskablePPO("MultiInputPolicy", venv, seed=seed, n_steps=256, batch_size=256, gamma=0.99,
                        learning_rate=3e-4, ent_coef=0.01, verbose=0, device="cpu")
    started = time.perf_counter()
    model.learn(total_timesteps=steps)
    seconds = time.perf_counter() - started
    out.parent.mkdir(parents=True, exist_ok=True)
    model.save(str(out))
    env = AssistEnv(task, mode="symbolic", population=population)
    meta = {"task": task, "population": env.team.population, "digest": env.team.digest, "steps": steps,
            "seed": seed, "n_envs": n_envs, "observations": ["state"], "train_seconds": round(seconds, 1)}
    out.with_suffix(".json").write_text(json.dumps(meta, indent=1) + "\n")
    policy = MaskedPPO(out)
    rows = [episode(env, policy, 10_000 + s) for s in range(eval_seeds)]
    env.close()
    return {**meta, "machine": describe_machine(), "steps_per_s": round(steps / seconds),
            "symbolic_eval": {k: float(np.mean([r[k] for r in rows])) for k in
                              ("success", "relative_efficiency", "arm_share", "conflicts")}}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("task")
    parser.add_argument("--steps", type=int, default=200_000)
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--population", default=None)
    parser.add_argument("--envs", type=int, default=4)
    parser.add_argument("--eval-seeds", type=int, default=50)
    args = parser.parse_args()
    out = args.out or Path("runs") / f"ppo_{Path(args.task).name}.zip"
    print(json.dumps(train(args.task, args.steps, out, args.seed, args.population, args.envs, args.eval_seeds),
                     indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
