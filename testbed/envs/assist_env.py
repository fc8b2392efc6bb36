"""`AssistEnv`: a Gymnasium environment whose agent is the robot arm, beside a simulated human.

The agent's actions are the task's assist actions (those the arm can do, `team_task.py`) and
`wait` (the last). Each `step` is one decision of the arm's: an assist action starts the arm's
move and the env runs until the arm is free again; `wait` lets the scene go on until something
happens (an effect lands, the human finishes an action) or WAIT_SECONDS pass. Meanwhile the
simulated human of the chosen population acts on its own (`population.py`): it starts its next
action as soon as it is free, going on from whatever the arm is doing.

An action the mask does not allow is a no-op that costs REFUSED_COST, never an exception. The
episode ends when the human stops (the task's stop action); it is truncated after
`max_seconds` of the scene's time. `mode="symbolic"` runs the discrete-event model
(`symbolic_team.py`), `mode="physical"` the PyBullet scene with perception
(`physical_team.py`); observations, reward and scores are the same (`observations.py`,
`rewards.py`). `info` carries the action mask, the scores, the task's rules digest and the
env's version.
"""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np

from testbed.envs.baselines import NoHelp, episode
from testbed.envs.observations import ObservationLayout
from testbed.envs.population import PopulationHuman
from testbed.envs.rewards import Scores, step_reward
from testbed.envs.rules_digest import ENV_VERSION
from testbed.envs.symbolic_team import DRAWS, HUMAN, ROBOT, SymbolicTeam, uniform_draws
from testbed.envs.team_task import TeamTask, load_team_task
from testbed.errors import BadInput, Problem

MODES = ("symbolic", "physical")
WAIT_SECONDS = 1.0
"""The longest a `wait` lets the scene run before the arm decides again."""
MAX_SECONDS = 120.0
"""An episode is truncated after this much of the scene's time."""
ALONE_CACHE = 4096
"""How many seeds' human-alone times an env keeps."""


def make_backend(team: TeamTask, mode: str, predictor: str = "irl"):
    if mode == "symbolic":
        return SymbolicTeam(team, predictor)
    if mode == "physical":
        from testbed.envs.physical_team import PhysicalTeam

        return PhysicalTeam(team, predictor)
    raise BadInput("mode", Problem("", f"one of {', '.join(MODES)}", repr(mode)))


class TeamLoop:
    """What the Gymnasium and the PettingZoo forms share: the backend, the scores, the mask and
    the run to the next decision."""

    def __init__(self, team: TeamTask, mode: str, predictor: str, max_seconds: float):
        self.team, self.mode, self.max_seconds = team, mode, float(max_seconds)
        self.backend = make_backend(team, mode, predictor)
        self.assists = team.assists
        # the mask's two tables: which assist actions each state allows, and which each prop in
        # the human's hand leaves free (the last row: nothing in hand)
        self._possible = team.symbolic.successor[:, list(team.assists)] >= 0
        props = sorted({p for p in team.props if p is not None})
        self._prop_index = {p: k for k, p in enumerate(props)}
        self._free = np.array([[team.props[a] != p for a in team.assists] for p in props]
                              + [[True] * len(team.assists)], dtype=bool)
        # every (state, prop in hand) mask at once, wait included
        self._masks = np.ones((team.symbolic.n_states, len(props) + 1, len(team.assists) + 1), np.int8)
        self._masks[:, :, :-1] = self._possible[:, None, :] & self._free[None, :, :]
        self._only_wait = np.zeros(len(team.assists) + 1, np.int8)
        self._only_wait[-1] = 1
        self.n_robot = len(self.assists) + 1  # the assist actions and wait
        self.n_human = team.symbolic.n_actions + 1  # every action and wait
        self.successor = team.symbolic.successor
        self.props = team.props
        self._alone: dict[int, float] = {}
        self._alone_env: AssistEnv | None = None
        self._alone_team: tuple | None = None
        self._draws: tuple | None = None
        self.predictor = predictor

    def episode_draws(self, seed: int) -> tuple[np.ndarray, np.ndarray]:
        """An episode's uniform draws from its seed: the human's durations (per action, DRAWS
        of them) and its imperfections (one per state); the last seed's are kept (the human
        alone, with the same seed, draws the same)."""
        if self._draws is None or self._draws[0] != seed:
            task = self.team.symbolic
            u = uniform_draws(seed, task.n_actions * DRAWS + task.n_states)
            self._draws = (seed, u[:task.n_actions * DRAWS], u[task.n_actions * DRAWS:])
        return self._draws[1], self._draws[2]

    def reset(self, seed: int, durations: np.ndarray | None = None) -> None:
        self.seed = seed
        self.backend.reset(seed, durations)
        self.scores = Scores()
        self.last_human: int | None = None
        self._conflict_keys: set = set()
        self._counted_lost = 0

    # ------------------------------------------------------------------ masks

    def robot_mask(self) -> np.ndarray:
        """The arm's actions possible now: none while it is busy or reads no state, else the
        assist actions the believed state allows on props not in the human's hand; wait always."""
        b = self.backend
        state = b.state
        if state is None or b.busy(ROBOT):
            return self._only_wait.copy()
        return self._masks[state, self._prop_index.get(b.human_held(), -1)].copy()

    def human_mask(self) -> np.ndarray:
        b = self.backend
        mask = np.zeros(self.n_human, np.int8)
        mask[-1] = 1
        if b.busy(HUMAN) or b.ended:
            return mask
        arm_prop = b.prop_of(ROBOT)
        ok = self.successor[b.true_state] >= 0
        for a in np.nonzero(ok)[0]:
            mask[a] = self.props[a] is None or self.props[a] != arm_prop
        return mask

    # ------------------------------------------------------------------ acting

    def conflict(self, key) -> None:
        if key not in self._conflict_keys:
            self._conflict_keys.add(key)
            self.scores.conflicts += 1

    def robot_acts(self, choice: int) -> None:
        """The agent's choice for the arm: an assist action, or wait (the last); a masked one is
        refused (a no-op)."""
        mask = self.mask
        if not (0 <= int(choice) < self.n_robot) or not mask[int(choice)]:
            self.scores.refused += 1
        elif int(choice) < len(self.assists) and not self.backend.start(ROBOT, self.assists[int(choice)]):
            self.scores.refused += 1

    def human_starts(self, action: int) -> bool:
        if self.backend.start(HUMAN, action):
            self.last_human = action
            return True
        self.conflict(("human", action, round(self.backend.time, 3)))
        return False

    def begin(self, decide) -> None:
        """The episode's first decision point, at time 0: the simulated human (if any) starts."""
        decide()
        self._tally()
        self.mask = self.robot_mask()

    def run(self, decide, until_free: tuple[str, ...]) -> None:
        """Run the scene to the next decision: `decide()` lets the simulated human (if any) act
        whenever it is free; it stops as soon as one of `until_free` is free and either something
        happened or WAIT_SECONDS passed (at once where one of them is free and has nothing going)."""
        b = self.backend
        deadline = b.time + WAIT_SECONDS
        happened = False
        while not b.ended and b.time < self.max_seconds:
            decide()
            free = [by for by in until_free if not b.busy(by)]
            if free and (happened or b.time >= deadline - 1e-9):
                break
            horizon = (deadline if free else self.max_seconds) - b.time
            happened = b.advance(max(horizon, 1e-6)) or happened
            if not any(not b.busy(by) for by in until_free):
                happened = False  # what happens while every decider is busy is no decision point
        self._tally()
        self.mask = self.robot_mask()  # the decision point's: observed, then acted on

    def _tally(self) -> None:
        b, s = self.backend, self.scores
        s.human_steps, s.arm_steps = b.counted[HUMAN], b.counted[ROBOT]
        s.conflicts += b.lost - self._counted_lost
        self._counted_lost = b.lost
        s.corrections = b.corrections
        s.time_s = b.time
        s.success = bool(b.ended and b.true_state in self.team.symbolic.goal)

    # ------------------------------------------------------------------ the human alone

    def time_alone(self, seed: int) -> float:
        """The simulated human's time alone with `seed`, in this mode (cached per seed): the
        same episode draws, the arm always waiting."""
        if seed not in self._alone:
            if self.mode == "symbolic":
                self._alone[seed] = self._symbolic_alone(seed)
            else:
                if self._alone_env is None:
                    self._alone_env = AssistEnv(self.team, mode=self.mode, predictor=self.predictor,
                                                max_seconds=self.max_seconds, observations=("action_mask",),
                                                _alone=True)
                self._alone[seed] = episode(self._alone_env, NoHelp(), seed)["time_s"]
            if len(self._alone) > ALONE_CACHE:
                self._alone.pop(next(iter(self._alone)))
        return self._alone[seed]

    def _symbolic_alone(self, seed: int) -> float:
        """The human alone in the discrete-event model: no observations, no arm, to the end."""
        if self._alone_team is None:
            self._alone_team = (SymbolicTeam(self.team, self.predictor, suggestions=False),
                                PopulationHuman(self.team, 0))
        team, human = self._alone_team
        durations, imperfections = self.episode_draws(seed)
        team.reset(seed, durations)
        human.reset(seed, imperfections)
        while not team.ended and team.time < self.max_seconds:
            if not team.busy(HUMAN):
                choice, _ = human.choose(team.true_state)
                if choice is not None and team.start(HUMAN, choice):
                    human.took(choice)
            team.advance(self.max_seconds - team.time)
        return team.time

    def close(self) -> None:
        self.backend.close()
        if self._alone_env is not None:
            self._alone_env.close()
            self._alone_env = None

    def outcome(self, before: tuple[float, int, int]) -> tuple[float, bool, bool]:
        """After a decision point's run: its reward, and whether the episode ended or was cut."""
        b = self.backend
        terminated = bool(b.ended)
        truncated = bool(not terminated and b.time >= self.max_seconds)
        return step_reward(before, self.scores, terminated), terminated, truncated

    def info(self, mask: np.ndarray, final: bool) -> dict:
        if final and self.scores.time_alone_s is None:
            self.scores.time_alone_s = self.time_alone(self.seed)
        b = self.backend
        suggested = b.suggestion()
        return {"action_mask": mask, "scores": self.scores.to_dict(), "time_s": b.time,
                "suggested": None if suggested is None else self.team.action_names[suggested[0]],
                "correction": bool(suggested is not None and suggested[1]),
                "digest": self.team.digest, "version": ENV_VERSION, "mode": self.mode,
                "task": self.team.name, "population": self.team.population, "seed": self.seed}


class AssistEnv(gym.Env):
    """The arm as the agent (see the module's docstring)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, task: str | Path | TeamTask = "cube_stacking", mode: str = "symbolic",
                 population: str | None = None, predictor: str = "irl", render_mode: str | None = None,
                 observations: tuple[str, ...] | None = None, max_seconds: float = MAX_SECONDS,
                 digest: str | None = None, _alone: bool = False):
        if mode not in MODES:
            raise BadInput("mode", Problem("", f"one of {', '.join(MODES)}", repr(mode)))
        if render_mode not in (None, "rgb_array"):
            raise BadInput("render_mode", Problem("", "rgb_array or None", repr(render_mode)))
        self.team = task if isinstance(task, TeamTask) else load_team_task(task, population, digest)
        self.mode, self.render_mode, self._is_alone = mode, render_mode, _alone
        self.loop = TeamLoop(self.team, mode, predictor, max_seconds)
        self.human = PopulationHuman(self.team, 0)
        keys = tuple(observations) if observations is not None else (
            ("state", "reading", "action_mask") + (("rgb",) if mode == "physical" else ()))
        self.layout = ObservationLayout(self.team, self.loop.n_robot, keys, self.loop.backend.frame_shape()
                                        if mode == "physical" else None)
        self.observation_space = self.layout.space
        self.action_space = gym.spaces.Discrete(self.loop.n_robot)
        self.action_names = tuple(self.team.action_names[a] for a in self.team.assists) + ("wait",)
        self.wait_action = self.loop.n_robot - 1
        self._episode_seed = None

    # ------------------------------------------------------------------ gymnasium

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None or self._np_random is None:
            super().reset(seed=seed)
        episode_seed = int(seed) if seed is not None else int(self.np_random.integers(2**31 - 1))
        durations, imperfections = self.loop.episode_draws(episode_seed)
        self.loop.reset(episode_seed, durations)
        self.human.reset(episode_seed, imperfections)
        self.loop.begin(self._human_acts)
        return self._observe(), self._info(False)

    def step(self, action):
        loop = self.loop
        before = loop.scores.counts()
        loop.robot_acts(int(action))
        loop.run(self._human_acts, (ROBOT,))
        reward, terminated, truncated = loop.outcome(before)
        return self._observe(), reward, terminated, truncated, self._info(terminated or truncated)

    def action_masks(self) -> np.ndarray:
        """The actions possible now (sb3-contrib's MaskablePPO reads this)."""
        return self.loop.mask.astype(bool)

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return self.loop.backend.render()

    def close(self) -> None:
        self.loop.close()

    # ------------------------------------------------------------------ inside

    def _human_acts(self) -> None:
        b, loop = self.loop.backend, self.loop
        if b.busy(HUMAN) or b.ended:
            return
        arm = b.action_of(ROBOT)
        choice, conflict = self.human.choose(b.true_state, arm, b.prop_of(ROBOT))
        if conflict:
            loop.conflict(("arm", arm, b.arm_started()))
        if choice is not None and loop.human_starts(choice):
            self.human.took(choice)

    def _observe(self) -> dict:
        b, loop = self.loop.backend, self.loop
        mask = loop.mask
        return self.layout.build(b.state, loop.last_human, b.action_of(HUMAN), b.action_of(ROBOT), b.human_held(),
                                 mask, b.frame() if "rgb" in self.layout.keys else None)

    def _info(self, final: bool) -> dict:
        info = self.loop.info(self.loop.mask, final and not self._is_alone)
        info["action_names"] = self.action_names
        return info
