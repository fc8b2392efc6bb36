"""The arm's baseline policies, for the benchmark (`tools/eval_assist.py`) and for comparison.

Each is `act(observation, info) -> action index` with `reset(seed)`:

- `NoHelp`: always `wait` (relative efficiency 1 by definition: the team is the human alone);
- `RandomMasked`: a seeded uniform draw among the actions the mask allows (`wait` included);
- `FollowSuggestion`: the suggestion-following arm of today's scene: it does the predicted next
  step (`info["suggested"]`, the predictor's suggestion to the human) when that is one of its
  assist actions and the mask allows it, and waits otherwise;
- `MaskedPPO`: a policy trained with sb3-contrib's MaskablePPO (`tools/train_assist.py`),
  deterministic, the mask applied.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


class NoHelp:
    name = "no help"

    def reset(self, seed: int) -> None:
        pass

    def act(self, observation: dict, info: dict) -> int:
        return len(info["action_mask"]) - 1


class RandomMasked:
    name = "random (masked)"

    def __init__(self, seed: int = 0):
        self.reset(seed)

    def reset(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def act(self, observation: dict, info: dict) -> int:
        allowed = np.flatnonzero(info["action_mask"])
        return int(allowed[self.rng.integers(len(allowed))])


class FollowSuggestion:
    name = "suggestion-following"

    def reset(self, seed: int) -> None:
        pass

    def act(self, observation: dict, info: dict) -> int:
        names, mask = info["action_names"], info["action_mask"]
        suggested = info.get("suggested")
        if suggested in names[:-1] and mask[names.index(suggested)]:
            return names.index(suggested)
        return len(names) - 1


class MaskedPPO:
    name = "MaskablePPO"

    def __init__(self, path: str | Path, keys: tuple[str, ...] = ("state",)):
        from sb3_contrib import MaskablePPO

        self.model = MaskablePPO.load(str(path), device="cpu")
        self.keys = keys

    def reset(self, seed: int) -> None:
        pass

    def act(self, observation: dict, info: dict) -> int:
        obs = {k: observation[k] for k in self.keys}
        action, _ = self.model.predict(obs, action_masks=np.asarray(info["action_mask"], bool), deterministic=True)
        return int(action)


def episode(env, policy, seed: int) -> dict:
    """One episode of `policy` on `env` with `seed`: the final info's scores, and its steps."""
    policy.reset(seed)
    observation, info = env.reset(seed=seed)
    total, done, steps = 0.0, False, 0
    while not done:
        observation, reward, terminated, truncated, info = env.step(policy.act(observation, info))
        total += reward
        steps += 1
        done = terminated or truncated
    return {**info["scores"], "return": total, "env_steps": steps, "seed": seed, "digest": info["digest"]}
