"""A symbolic task model: states, actions with preconditions and effects, a goal, wording.

The coffee-making and cube-stacking models (`coffee.py`, `stacking.py`) are instances. A
task gives the MDP its state and action sets and its availability mask (an action is
available in a state iff it has an effect there), the nominal MDP (each effect taken with
probability 1, the prior for pairs the demonstrations never show), and the default policy
a robot is pre-programmed with (section 3.2: "Usually, robots are pre-programmed by default
policies"): the shortest way to the goal. The demonstrated policy overrides it where the
demonstrations show the state.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
import scipy.sparse as sp

from testbed.errors import BadInput, Problem
from testbed.intent.constants import GAMMA
from testbed.intent.episodes import Step
from testbed.intent.mdp import MDP, Action, State, action_index, state_index


@dataclass(frozen=True, eq=False)
class SymbolicTask:
    """A deterministic task model.

    `effects[(s, a)] = s'` lists every possible action (the key is the precondition) and its
    effect, by state and action index. `stop` is the action that ends a trial (a self-loop);
    `goal` the states where the task is done; `wording[action name]` the text a suggestion
    shows ("place the blue cube").
    """

    name: str
    states: tuple[State, ...]
    actions: tuple[Action, ...]
    effects: Mapping[tuple[int, int], int]
    start: int
    goal: frozenset[int]
    stop: int
    wording: Mapping[str, str]
    description: str = ""
    _available: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        problems: list[Problem] = []
        n_s, n_a = len(self.states), len(self.actions)
        for (s, a), s2 in self.effects.items():
            if not (0 <= s < n_s and 0 <= a < n_a and 0 <= s2 < n_s):
                problems.append(Problem(f"effects[{s}, {a}]", "state and action indices in range", str(s2)))
            elif a == self.stop and s2 != s:
                problems.append(Problem(f"effects[{s}, {a}]", "stop leaves the state unchanged", str(s2)))
        if not 0 <= self.start < n_s:
            problems.append(Problem("start", "a state index", str(self.start)))
        if not self.goal or any(not 0 <= g < n_s for g in self.goal):
            problems.append(Problem("goal", "a non-empty set of state indices", str(sorted(self.goal))))
        missing = [a.name for a in self.actions if a.name not in self.wording]
        if missing:
            problems.append(Problem("wording", "a suggestion text for every action", f"missing {missing}"))
        available = np.zeros((n_s, n_a), dtype=bool)
        for (s, a) in self.effects:
            if 0 <= s < n_s and 0 <= a < n_a:
                available[s, a] = True
        for s in np.nonzero(~available.any(axis=1))[0]:
            problems.append(Problem(f"states[{s}]", "at least one possible action", "none"))
        if problems:
            raise BadInput(f"task {self.name}", problems)
        available.setflags(write=False)
        object.__setattr__(self, "effects", MappingProxyType(dict(self.effects)))
        object.__setattr__(self, "wording", MappingProxyType(dict(self.wording)))
        object.__setattr__(self, "_available", available)

    # --- names -----------------------------------------------------------------------------
    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def n_actions(self) -> int:
        return len(self.actions)

    @property
    def available(self) -> np.ndarray:
        """S x A: whether each action's precondition holds in each state."""
        return self._available

    def action_index(self, name: str) -> int:
        return action_index(self.actions, name, f"task {self.name}")

    def state_index(self, key: int | str) -> int:
        """A state's index from its paper number (int) or its name (str)."""
        return state_index(self.states, key, f"task {self.name}")

    def action_names(self, policy) -> list[str]:
        return [self.actions[int(a)].name for a in policy]

    # --- dynamics --------------------------------------------------------------------------
    def step(self, state: int, action: int) -> int:
        """The effect of `action` in `state`; KeyError if its precondition does not hold."""
        try:
            return self.effects[(state, action)]
        except KeyError:
            raise KeyError(f"task {self.name}: {self.actions[action].name!r} is not possible in "
                           f"state {self.states[state].number} ({self.states[state].name})") from None

    def run(self, actions: Sequence[int | str], start: int | None = None) -> list[Step]:
        """The steps of an action sequence (indices or names) from `start` (default: the task's)."""
        s = self.start if start is None else start
        out = []
        for a in actions:
            ai = self.action_index(a) if isinstance(a, str) else int(a)
            s2 = self.step(s, ai)
            out.append(Step(s, ai, s2))
            s = s2
        return out

    def nominal_mdp(self, gamma: float = GAMMA) -> MDP:
        """The MDP whose every possible action has its effect with probability 1."""
        mats = []
        for a in range(self.n_actions):
            rows = [s for (s, b) in self.effects if b == a]
            cols = [self.effects[(s, a)] for s in rows]
            mats.append(sp.csr_array((np.ones(len(rows)), (rows, cols)), shape=(self.n_states, self.n_states)))
        return MDP.build(mats, gamma, self.available, self.states, self.actions, source=f"task {self.name}")

    def default_policy(self) -> np.ndarray:
        """The pre-programmed policy: the first action of a shortest path to the goal.

        At a goal state: stop. Ties between equally short paths: the lowest action index
        (stop excluded). A state from which the goal cannot be reached heads the shortest
        way to a state where stop is possible, and stops there.
        """
        policy = np.full(self.n_states, -1, dtype=int)
        to_goal = self._distances(self.goal)
        stoppable = {s for s in range(self.n_states) if self.available[s, self.stop]}
        to_stop = self._distances(stoppable) if stoppable else np.full(self.n_states, np.inf)
        for s in range(self.n_states):
            if s in self.goal and self.available[s, self.stop]:
                policy[s] = self.stop
                continue
            dist = to_goal if np.isfinite(to_goal[s]) else to_stop
            if not np.isfinite(dist[s]) or (dist is to_stop and s in stoppable):
                policy[s] = self.stop if self.available[s, self.stop] else int(np.argmax(self.available[s]))
                continue
            best, choice = np.inf, -1
            for a in range(self.n_actions):
                if a == self.stop or not self.available[s, a]:
                    continue
                d = dist[self.effects[(s, a)]]
                if d < best:
                    best, choice = d, a
            policy[s] = choice
        return policy

    def _distances(self, targets) -> np.ndarray:
        """Fewest steps from each state to a state in `targets` (inf where unreachable)."""
        preds: dict[int, list[int]] = {s: [] for s in range(self.n_states)}
        for (s, a), s2 in self.effects.items():
            if s2 != s:
                preds[s2].append(s)
        dist = np.full(self.n_states, np.inf)
        queue = deque()
        for t in targets:
            dist[t] = 0
            queue.append(t)
        while queue:
            t = queue.popleft()
            for p in preds[t]:
                if not np.isfinite(dist[p]):
                    dist[p] = dist[t] + 1
                    queue.append(p)
        return dist
