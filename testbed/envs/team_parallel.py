"""`TeamParallelEnv`: the PettingZoo form, the agents `human` and `robot` over the same world.

For training human models as well as robots: the human agent chooses among all the model's
actions and `wait` (the last), the robot among the assist actions and `wait`, both at every
decision point (when either is free and something happened, or WAIT_SECONDS passed); an agent
that is busy has only `wait` in its mask. The dynamics, the two modes, the rewards (shared by
the team) and the scores are those of `AssistEnv` (`assist_env.TeamLoop`); the human's
observation is the world as it is (the model state, its own hand), the robot's what it reads
(in physical mode, perception's). The relative efficiency compares the team with the task's
simulated population human alone, with the same seed.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from testbed.envs.assist_env import MAX_SECONDS, MODES, TeamLoop
from testbed.envs.observations import ObservationLayout
from testbed.envs.symbolic_team import HUMAN, ROBOT
from testbed.envs.team_task import TeamTask, load_team_task
from testbed.errors import BadInput, Problem

AGENTS = (HUMAN, ROBOT)


class TeamParallelEnv(ParallelEnv):
    metadata = {"name": "testbed_team_v0", "render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, task: str | Path | TeamTask = "cube_stacking", mode: str = "symbolic",
                 population: str | None = None, predictor: str = "irl", render_mode: str | None = None,
                 observations: tuple[str, ...] | None = None, max_seconds: float = MAX_SECONDS):
        if mode not in MODES:
            raise BadInput("mode", Problem("", f"one of {', '.join(MODES)}", repr(mode)))
        self.team = task if isinstance(task, TeamTask) else load_team_task(task, population)
        self.mode, self.render_mode = mode, render_mode
        self.loop = TeamLoop(self.team, mode, predictor, max_seconds)
        keys = tuple(observations) if observations is not None else ("state", "reading", "action_mask")
        shape = self.loop.backend.frame_shape() if mode == "physical" else None
        n = {HUMAN: self.loop.n_human, ROBOT: self.loop.n_robot}
        self.layouts = {agent: ObservationLayout(self.team, n[agent], keys, shape) for agent in AGENTS}
        self.possible_agents = list(AGENTS)
        self.agents: list[str] = []
        self.observation_spaces = {a: self.layouts[a].space for a in AGENTS}
        self.action_spaces = {a: spaces.Discrete(n[a]) for a in AGENTS}
        names = self.team.action_names
        self.action_names = {HUMAN: tuple(names) + ("wait",),
                             ROBOT: tuple(names[a] for a in self.team.assists) + ("wait",)}

    def observation_space(self, agent: str):
        return self.observation_spaces[agent]

    def action_space(self, agent: str):
        return self.action_spaces[agent]

    # ------------------------------------------------------------------ pettingzoo

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None or not hasattr(self, "_rng"):
            self._rng = np.random.default_rng(seed)
        episode_seed = int(seed) if seed is not None else int(self._rng.integers(2**31 - 1))
        durations, _ = self.loop.episode_draws(episode_seed)
        self.loop.reset(episode_seed, durations)
        self.agents = list(AGENTS)
        self.loop.begin(lambda: None)
        self._masks()
        return self._observe(), self._infos(False)

    def step(self, actions: dict):
        loop = self.loop
        s = loop.scores
        before = s.counts()
        loop.robot_acts(int(actions.get(ROBOT, loop.n_robot - 1)))
        choice = int(actions.get(HUMAN, loop.n_human - 1))
        if not (0 <= choice < loop.n_human) or not self.human_mask[choice]:
            s.refused += 1
        elif choice < loop.n_human - 1:
            loop.human_starts(choice)
        loop.run(lambda: None, AGENTS)
        self._masks()
        reward, terminated, truncated = loop.outcome(before)
        obs, infos = self._observe(), self._infos(terminated or truncated)
        rewards = {a: float(reward) for a in self.agents}
        terms = {a: terminated for a in self.agents}
        truncs = {a: truncated for a in self.agents}
        if terminated or truncated:
            self.agents = []
        return obs, rewards, terms, truncs, infos

    def render(self):
        return self.loop.backend.render() if self.render_mode == "rgb_array" else None

    def close(self) -> None:
        self.loop.close()

    def state(self) -> np.ndarray:
        """The world as it is: the human's observation vector."""
        return self._observe()[HUMAN]["state"] if "state" in self.layouts[HUMAN].keys else np.zeros(0)

    # ------------------------------------------------------------------ inside

    def _masks(self) -> None:
        self.human_mask = self.loop.human_mask()

    def _observe(self) -> dict:
        b, loop = self.loop.backend, self.loop
        frame = b.frame() if "rgb" in self.layouts[ROBOT].keys else None
        truth = b.true_state
        held = b.prop_of(HUMAN) if b.busy(HUMAN) else None
        return {
            HUMAN: self.layouts[HUMAN].build(truth, loop.last_human, b.action_of(HUMAN), b.action_of(ROBOT), held,
                                             self.human_mask, frame),
            ROBOT: self.layouts[ROBOT].build(b.state, loop.last_human, b.action_of(HUMAN), b.action_of(ROBOT),
                                             b.human_held(), loop.mask, frame),
        }

    def _infos(self, final: bool) -> dict:
        common = self.loop.info(self.loop.mask, final)
        return {HUMAN: {**common, "action_mask": self.human_mask, "action_names": self.action_names[HUMAN]},
                ROBOT: {**common, "action_names": self.action_names[ROBOT]}}
