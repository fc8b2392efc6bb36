"""Wrong steps, generated from the model: the unit tests a collaborator is run through.

Not written by hand: from every state the demonstrated plan passes through, every action the
model allows there other than the plan's is one wrong step (`suite`). For each, symbolically
(the states are the model's, exact):

- the human follows the plan up to that state, then takes the wrong step: is the suggestion
  after it flagged as a correction (the step was not the one suggested before it)? Over the
  suite, the share flagged is the predictor's **correction recall**;
- **recovery**: from there a human who does whatever is suggested (the most likely action,
  applied to the model; an impossible suggestion ends it) reaches the goal and stops, or not,
  within `STEP_LIMIT` steps past the shortest way: the **success rate**, and the **extra
  steps** taken beyond the shortest way back the model allows (stop included). A wrong step
  after which the goal cannot be reached at all (the model allows a dead end) counts for
  recall but not for recovery;
- on the plain plan, where nothing goes wrong, every step flagged as a correction is a
  **false alarm**.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from testbed.predict.interface import PredictorTask
from testbed.predict.session import Session
from testbed.predict.task_view import symbolic_task

#: How many steps past the shortest way back a following human may take before giving up.
STEP_LIMIT = 20


@dataclass(frozen=True)
class WrongStep:
    """After `done` plan steps, in `state`, the human takes `action` instead of the plan's `planned`."""

    done: int
    state: int
    planned: int
    action: int

    @property
    def key(self) -> str:
        return f"{self.done}:{self.action}"


def suite(task: PredictorTask) -> list[WrongStep]:
    """Every wrong step the model allows from the states the demonstrated plan passes through."""
    out, s = [], task.start
    for k, planned in enumerate(task.plan):
        out += [WrongStep(k, s, planned, int(a)) for a in np.nonzero(task.available(s))[0] if a != planned]
        s = int(task.successor[s, planned])
    return out


def _follow_plan(session: Session, task: PredictorTask, steps: int) -> int:
    """Reset, observe the start and the plan's first `steps` actions; the state reached."""
    session.reset()
    s = task.start
    session.observe(s, None, 0.0)
    for k in range(steps):
        a = task.plan[k]
        s = int(task.successor[s, a])
        session.observe(s, a, float(k + 1))
    return s


def plain(session: Session, task: PredictorTask) -> dict:
    """The plain plan: how many of its steps were flagged as corrections (false alarms)."""
    session.reset()
    s = task.start
    session.observe(s, None, 0.0)
    alarms = 0
    for k, a in enumerate(task.plan):
        s = int(task.successor[s, a])
        session.observe(s, a, float(k + 1))
        alarms += int(session.correction)
    return {"steps": len(task.plan), "false_alarms": alarms}


def wrong(session: Session, task: PredictorTask, case: WrongStep, to_goal: np.ndarray) -> dict:
    """One wrong step: flagged or not, and whether following the suggestions recovers."""
    _follow_plan(session, task, case.done)
    s = int(task.successor[case.state, case.action])
    t = float(case.done + 1)
    session.observe(s, case.action, t)
    flagged = bool(session.correction)
    shortest = to_goal[s]
    if not np.isfinite(shortest):
        return {"case": case.key, "flagged": flagged, "recoverable": False, "recovered": None, "extra_steps": None}
    shortest = int(shortest) + 1  # and the stop
    taken, recovered = 0, False
    while taken < shortest + STEP_LIMIT:
        a = int(np.argmax(session.predict()))
        taken += 1
        if a == task.stop:
            recovered = s in task.goal
            break
        s2 = int(task.successor[s, a])
        if s2 < 0:
            break  # it suggested what the model does not allow here
        t += 1.0
        session.observe(s2, a, t)
        s = s2
    return {"case": case.key, "flagged": flagged, "recoverable": True, "recovered": recovered,
            "extra_steps": taken - shortest if recovered else None}


def run_suite(session: Session, task: PredictorTask) -> list[dict]:
    """The plain plan's row, then one row per wrong step of the suite."""
    to_goal = symbolic_task(task).distances(task.goal)
    return [{"kind": "plain", **plain(session, task)}] + [
        {"kind": "wrong", **wrong(session, task, case, to_goal)} for case in suite(task)]
