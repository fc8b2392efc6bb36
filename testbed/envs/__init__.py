"""Robots that learn to help: Gymnasium and PettingZoo environments from any task file.

    import gymnasium as gym
    import testbed.envs                      # registers testbed/<task>-v0 for the shipped tasks with an arm
    env = gym.make("testbed/cube_stacking-v0", mode="symbolic")   # or mode="physical"
    env = testbed.envs.make("path/to/my_task", mode="symbolic")   # any task folder
    team = testbed.envs.parallel_env("cube_stacking")            # PettingZoo: agents human and robot

The agent is the arm (`assist_env.AssistEnv`): its actions are the task's `assist: true`
actions and `wait`; the simulated human of a population acts beside it. Observations
(`observations.py`), reward and scores (`rewards.py`), the two modes (`symbolic_team.py`,
`physical_team.py`) and the task checks (`team_task.py`) are documented where they live.
Every env's id carries ENV_VERSION, and its spec and every `info` the digest of the task's
rules (`team_task.rules_digest`).
"""

from __future__ import annotations

from testbed.envs.registry import (
    env_id,
    make,
    parallel_env,
    register_shipped,
    registered_ids,
)
from testbed.envs.rules_digest import ENV_VERSION

register_shipped()

__all__ = ["ENV_VERSION", "env_id", "make", "parallel_env", "registered_ids"]
