"""The simulated human beside the arm: a population's demonstrated policy, from any state.

The human follows the demonstrated plan (its action in each state the plan passes), and at
the first arrival at a state where the population has imperfections it does one of them at
its rate (a seeded categorical draw, as the demonstrator's "bernoulli" sampling): the detour's
actions in turn, while each is possible. Off the plan (where the arm or a detour left it) it
takes the shortest way to the goal the model allows (`SymbolicTask.default_policy`).

It goes on from whatever the arm does: while the arm carries out an action, the human plans
from the state that action will lead to, and does that state's action now if it is possible
already and touches another prop (the arm doing its next step, it goes on to the one after),
else waits for the arm. When the arm has done the human's next step, the plan from the new
state is simply the step after it.

Draws are streamed per state from the seed (and each action's duration per action, by the
backend), so that the human alone and the
human beside an arm, with the same seed, make the same choices wherever they arrive at the
same states (relative efficiency compares like with like).
"""

from __future__ import annotations

from collections import deque

import numpy as np

from testbed.envs.team_task import TeamTask


class PopulationHuman:
    def __init__(self, team: TeamTask, seed: int):
        self.team = team
        task = team.symbolic
        self.plan = team.plan
        self.fallback = task.default_policy()
        self.by_state: dict[int, list] = {}
        for imp in team.imperfections:
            self.by_state.setdefault(imp.state, []).append(imp)
        self.reset(seed)

    def reset(self, seed: int, draws: np.ndarray | None = None) -> None:
        """A new episode; `draws`: one uniform draw per state, for the imperfection at its first
        arrival (drawn from `seed` where not given)."""
        self.seed = seed
        self.arrived: set[int] = set()
        self.detour: deque[int] = deque()
        n = self.team.symbolic.n_states
        self._draws = draws if draws is not None else np.random.default_rng([seed, 2]).random(n)  # standalone use

    def _arrive(self, state: int) -> None:
        if state in self.arrived:
            return
        self.arrived.add(state)
        options = self.by_state.get(state)
        if not options:
            return
        u, k, total = self._draws[state], 0, 0.0
        for k, option in enumerate(options):  # the state's one draw against the rates in turn
            total += option.rate
            if u < total:
                break
        else:
            k = len(options)
        if k < len(options):
            task = self.team.symbolic
            self.detour = deque(task.action_index(a) for a in options[k].actions)

    def policy(self, state: int) -> int:
        """The action the human means to do next in `state` (the detour's, the plan's, or the
        shortest way to the goal)."""
        self._arrive(state)
        task = self.team.symbolic
        while self.detour:
            a = self.detour[0]
            if task.successor[state, a] >= 0:
                return a
            self.detour.clear()  # the world moved on: the detour no longer applies
        planned = self.plan.get(state)
        return int(planned if planned is not None else self.fallback[state])

    def choose(self, state: int, arm_action: int | None = None,
               arm_prop: str | None = None) -> tuple[int | None, bool]:
        """What the human starts now in `state` while the arm does `arm_action` on `arm_prop`
        (None: wait), and whether it wanted the arm's prop for something else (a conflict)."""
        task, props = self.team.symbolic, self.team.props
        a = self.policy(state)
        if arm_action is None:
            return a, False
        if a == arm_action:  # the arm is doing my next step: go on from where it will leave the world
            ahead = int(task.successor[state, arm_action])
            if ahead < 0:
                return None, False
            b = self.plan.get(ahead, int(self.fallback[ahead]))
            if b == task.stop or task.successor[state, b] < 0 or props[b] == arm_prop:
                return None, False
            return b, False
        if props[a] is not None and props[a] == arm_prop:
            return None, True
        return a, False

    def took(self, action: int) -> None:
        """The human started `action` (a detour's next action is used up)."""
        if self.detour and self.detour[0] == action:
            self.detour.popleft()
