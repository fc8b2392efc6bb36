"""The predictor interface: anyone's intention model, behind four calls.

A predictor is fitted once on a task and its demonstrations, then follows one episode at a
time and says, after every step the state tracker explains, how likely each of the task's
actions is to be the human's next:

    class MyPredictor(Predictor):
        name = "mine"
        def fit(self, task, episodes): ...         # task: PredictorTask; episodes: lists of Observed
        def reset(self): ...                       # a new episode starts
        def observe(self, state, action, time): ... # action None: no action explains it (the start)
        def predict(self): ...                     # np.ndarray of task.n_actions probabilities

Everything else is derived the same way for every predictor (`suggestion.py`): the suggestion
shown is the most likely action (ties to the lowest index), and it is a correction when the
human's last step was not the action the prediction before that step put first (the IRL
paper's Fig. 10: "remove red" in yellow). `check.py` is the interface's executable
specification. Predictors are pure: numpy (and torch, where one wants it), never the
simulator or the viewer.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np


class Observed(NamedTuple):
    """One observation of an episode: the state the tracker holds, the action that led there
    (None for the first observation of the start state, or a change no action explains) and
    the time it was seen (seconds from the episode's start)."""

    state: int
    action: int | None
    time: float


Episode = Sequence[Observed]


@dataclass(frozen=True, eq=False)
class PredictorTask:
    """What a predictor is fitted on: one demonstrated task of a compiled intention model.

    `successor[s, a]` is the state action `a` leads to from `s` (-1 where its precondition does
    not hold); `goal` the states where the task is done; `stop` the action that ends an
    episode. `plan` is the demonstrated plan (action indices from the start); `goals` and
    `plans` hold every demonstrated task of the model (this one first), for predictors that
    reason about which of them the human is doing. `seed` seeds whatever a predictor draws."""

    name: str
    states: tuple[str, ...]
    actions: tuple[str, ...]
    successor: np.ndarray
    start: int
    goal: frozenset[int]
    stop: int
    plan: tuple[int, ...] = ()
    goals: tuple[frozenset[int], ...] = ()
    plans: tuple[tuple[int, ...], ...] = ()
    seed: int = 0
    #: the model's learning settings (gamma, lambda, rule, threshold) for predictors that learn
    #: the way the paper does
    settings: Mapping[str, object] = field(default_factory=dict)

    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def n_actions(self) -> int:
        return len(self.actions)

    def available(self, state: int) -> np.ndarray:
        """Which actions are possible in `state` (a boolean mask over the actions)."""
        return self.successor[state] >= 0


class Predictor:
    """The interface (subclass it, or write a class with the same four methods and `name`)."""

    name = "predictor"

    def fit(self, task: PredictorTask, episodes: Sequence[Episode]) -> None:
        """Learn from the task's model and its demonstrations as the tracker read them."""
        raise NotImplementedError

    def reset(self) -> None:
        """A new episode starts: forget the one before."""
        raise NotImplementedError

    def observe(self, state: int, action: int | None, time: float) -> None:
        """The tracker holds `state` now, reached by `action` (None: the start, or unexplained)."""
        raise NotImplementedError

    def predict(self) -> np.ndarray:
        """The probability of each of the task's actions being the human's next (sums to 1)."""
        raise NotImplementedError


class StatePredictor(Predictor):
    """A predictor whose answer depends on the current state alone: it remembers nothing else."""

    def reset(self) -> None:
        self.state: int | None = None

    def observe(self, state: int, action: int | None, time: float) -> None:
        self.state = state


def transitions(episode: Episode) -> list[tuple[int, int, int]]:
    """An episode's (state, action, next_state) steps: consecutive observations joined by an action."""
    out = []
    for before, after in zip(episode, episode[1:]):
        if after.action is not None:
            out.append((before.state, after.action, after.state))
    return out


def observations(steps: Sequence[Sequence[int]], times: Sequence[float] | None = None,
                 start: int | None = None) -> list[Observed]:
    """(state, action, next_state) steps (and their times) as an episode of observations: the
    first step's state at time 0, then each step's next state with its action."""
    if not steps:
        return [] if start is None else [Observed(start, None, 0.0)]
    times = list(times) if times is not None else [float(k + 1) for k in range(len(steps))]
    out = [Observed(int(steps[0][0]), None, 0.0)]
    for (s, a, s2), t in zip(steps, times):
        if int(s) != out[-1].state:  # a change no action explains came between
            out.append(Observed(int(s), None, float(t)))
        out.append(Observed(int(s2), int(a), float(t)))
    return out


def one_hot(n: int, k: int) -> np.ndarray:
    out = np.zeros(n)
    out[k] = 1.0
    return out
