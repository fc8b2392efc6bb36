"""One episode of a predictor: what it is told, what it answers, and the suggestion derived from it.

`Session` wraps a fitted predictor for an episode. It hands on each observation, keeps the
prediction made just before each step (the suggestion the human then did or did not follow),
and checks every answer: an array of the task's action count, finite, not negative, summing
to 1 (within `SUM_TOLERANCE`). A predictor that raises or answers anything else is a
`PredictorFault` naming it, never a crash of whoever runs it (the scene, `testbed evaluate`).

The suggestion is the most likely action (ties to the lowest index); it is a correction when
the human's last step was not the most likely action of the prediction before it
(`intent.suggest.suggestion_for`), the same for every predictor. A step the arm took is a
step of the team (`by="robot"`): the predictor is told it like any other, and what comes
after it is never a correction, as after the human's own corrective step in Fig. 10.
"""

from __future__ import annotations

import numpy as np

from testbed.intent.suggest import Suggestion, suggestion_for
from testbed.intent.symbolic import SymbolicTask
from testbed.predict.interface import Predictor

#: How far from 1 a prediction's sum may be.
SUM_TOLERANCE = 1e-6


class PredictorFault(Exception):
    """A predictor raised, or answered something that is not a distribution over the actions."""

    def __init__(self, predictor: str, message: str):
        self.predictor, self.detail = predictor, message
        super().__init__(f"predictor {predictor}: {message}")


def checked(name: str, answer, n_actions: int) -> np.ndarray:
    """`answer` as a distribution over `n_actions` actions, or PredictorFault saying what is wrong."""
    try:
        p = np.asarray(answer, dtype=float)
    except (TypeError, ValueError) as err:
        raise PredictorFault(name, f"predict() gave {type(answer).__name__}, not an array of numbers ({err})") from None
    if p.shape != (n_actions,):
        raise PredictorFault(name, f"predict() gave shape {p.shape}, expected ({n_actions},): one probability "
                                   "per action")
    if not np.isfinite(p).all():
        raise PredictorFault(name, f"predict() gave {'NaN' if np.isnan(p).any() else 'an infinite value'}")
    if (p < 0).any():
        raise PredictorFault(name, f"predict() gave a negative probability ({p.min():.3g})")
    if abs(p.sum() - 1.0) > SUM_TOLERANCE:
        raise PredictorFault(name, f"predict() sums to {p.sum():.6g}, expected 1")
    return p


def call(name: str, fn, *args):
    """A predictor's method called, whatever it raises turned into a PredictorFault."""
    try:
        return fn(*args)
    except PredictorFault:
        raise
    except Exception as err:  # noqa: BLE001 - anyone's code: its failure is reported, not fatal
        raise PredictorFault(name, f"{getattr(fn, '__name__', 'call')}() raised {type(err).__name__}: {err}") from err


class Session:
    """A fitted predictor following one episode."""

    def __init__(self, predictor: Predictor, n_actions: int, name: str | None = None):
        self.predictor = predictor
        self.n_actions = n_actions
        self.name = name or getattr(predictor, "name", type(predictor).__name__)
        self.reset()

    def reset(self) -> None:
        call(self.name, self.predictor.reset)
        self.state: int | None = None
        self.before: np.ndarray | None = None  # the prediction before the last step
        self.last_step: tuple[int, int, int] | None = None
        self.last_by: str | None = None  # who took the last step: 'human' or 'robot'

    def observe(self, state: int, action: int | None, time: float, by: str = "human") -> None:
        """Tell the predictor a state (and the action that led there, taken `by` the human or
        the robot arm)."""
        if action is not None and self.state is not None:
            self.before = self.predict()
            self.last_step = (self.state, action, state)
            self.last_by = by
        call(self.name, self.predictor.observe, state, action, time)
        self.state = state

    def predict(self) -> np.ndarray:
        return checked(self.name, call(self.name, self.predictor.predict), self.n_actions)

    @property
    def planned(self) -> int | None:
        """What was suggested before the last step (None before any step)."""
        return None if self.before is None else int(np.argmax(self.before))

    @property
    def correction(self) -> bool:
        """Whether the human's last step left what was suggested before it (never the arm's)."""
        return self.last_step is not None and self.last_by != "robot" and self.last_step[1] != self.planned

    def suggestion(self, task: SymbolicTask) -> Suggestion:
        """What to show now: the most likely action, a correction if the human's last step left
        the plan (a step of the arm's is the team's: checked against nothing)."""
        action = int(np.argmax(self.predict()))
        if self.last_by == "robot":
            return suggestion_for(task, self.state, action)
        return suggestion_for(task, self.state, action, self.last_step, self.planned)
