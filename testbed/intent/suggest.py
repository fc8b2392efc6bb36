"""The suggestion the robot shows: the policy's action in the current state, in words.

Section 4: "The robot work is to monitor the task process, predict human intention and
remind human what action s/he should take by display a text on a screen." The text comes
from the task's wording table (`SymbolicTask.wording`: action name -> text). When the human's
last step was not the action the policy suggested in the state before it, the human left the
plan: the suggestion is then a correction (`off_plan`, shown highlighted like Fig. 10's
"command in yellow") and says what the plan expected.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from testbed.intent.episodes import Step
from testbed.intent.symbolic import SymbolicTask


@dataclass(frozen=True)
class Suggestion:
    """What to show for `state`: the suggested `action`, its `text`; `off_plan` when the
    human's last step left the plan, with `expected` (what the plan had suggested) and
    `correction` (a sentence saying so)."""

    state: int
    state_name: str
    action: int
    action_name: str
    text: str
    off_plan: bool = False
    expected: str | None = None
    correction: str | None = None

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def suggest(task: SymbolicTask, policy: Sequence[int] | np.ndarray, state: int,
            last_step: Step | Sequence[int] | None = None) -> Suggestion:
    """The suggestion for `state` under `policy`, checked against the human's `last_step`."""
    policy = np.asarray(policy, dtype=int)
    planned = None if last_step is None else int(policy[int(last_step[0])])
    return suggestion_for(task, state, int(policy[state]), last_step, planned)


def suggestion_for(task: SymbolicTask, state: int, action: int, last_step: Step | Sequence[int] | None = None,
                   planned: int | None = None) -> Suggestion:
    """The suggestion of `action` in `state`; a correction when the human's `last_step` was not
    the action `planned` for it (what was suggested in the state before it). Every predictor's
    suggestion is derived this way, its most likely action standing for `action`."""
    name = task.actions[action].name
    text = task.wording[name]
    off_plan = False
    expected = correction = None
    if last_step is not None and planned is not None:
        done = int(last_step[1])
        if done != planned:
            off_plan = True
            expected = task.wording[task.actions[planned].name]
            did = task.wording[task.actions[done].name]
            correction = f"that step left the plan (you did: {did}; the plan was: {expected}); now: {text}"
    return Suggestion(state, task.states[state].name, action, name, text, off_plan, expected, correction)
