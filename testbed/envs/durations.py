"""How long each action takes in the scene, for the symbolic mode's clock.

The human's: drawn from the recorded demonstrations (`testbed task record`): each trial's
readings run through the state tracker, and an action's duration is the time from the step
before it (or the trial's first frame) to the frame its step was believed in, reach, grasp,
carry and hand back to rest included. An action the recordings never show takes the median of
all recorded durations; a task with no recordings yet takes UNRECORDED_SECONDS for each (and
says so: `source`). How far into an action the hand is seen holding its prop (the reach
before it: `grasp_fraction`, the median over the recorded steps of the first frame whose
reading has the prop in the hand, UNRECORDED_GRASP where none shows it) tells when the arm,
which watches the hand, can first see that the prop is taken.

The arm's: its pick-and-place is the same sequence of timed phases wherever it goes
(`sim.robot.MOVE_SECONDS`): its fingers close on the prop after ARM_GRASP_SECONDS, let it go
after RELEASED_AFTER and the arm is home after MOVE_TOTAL; a move that finds the prop in the
human's hand goes home empty, after ABORTED_TOTAL.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from testbed.errors import BadInput
from testbed.intent.compiled import checked_trials
from testbed.intent.recorded import track
from testbed.intent.task_model import TaskModel
from testbed.sim.robot import (
    ABORTED_TOTAL,
    MOVE_PHASES,
    MOVE_SECONDS,
    MOVE_TOTAL,
    RELEASED_AFTER,
)

UNRECORDED_SECONDS = 5.0
"""A human action's duration where the task has no recorded demonstrations (about a place's)."""

UNRECORDED_GRASP = 0.35
"""The share of an action spent reaching for the prop, where the recordings do not show it."""

ARM_EFFECT_SECONDS = RELEASED_AFTER
ARM_SECONDS = MOVE_TOTAL
ARM_GRASP_SECONDS = sum(MOVE_SECONDS[:MOVE_PHASES.index("close") + 1])


@dataclass(frozen=True)
class ActionDurations:
    """Per model action, the human's recorded durations (s) to draw from; the arm's timing."""

    human: tuple[tuple[float, ...], ...]
    source: str  # "recorded" (n trials) or "unrecorded"
    trials: int = 0
    grasp_fraction: tuple[float, ...] = ()  # per action: the share of it before the prop is seen in hand
    arm_grasp: float = ARM_GRASP_SECONDS
    arm_effect: float = ARM_EFFECT_SECONDS
    arm_total: float = ARM_SECONDS
    arm_aborted: float = ABORTED_TOTAL  # a move that finds the prop in the human's hand goes home empty


_CACHE: dict[tuple, ActionDurations] = {}


def action_durations(model: TaskModel, demonstration: str, props: tuple[str | None, ...]) -> ActionDurations:
    """The durations of `model`'s actions as recorded for `demonstration` (`props`: the prop
    each action takes; cached per process for the same recording file and its modification time)."""
    path = model.data_path(demonstration)
    key = (str(path), path.stat().st_mtime_ns if path.exists() else None, model.name, props)
    if key not in _CACHE:
        _CACHE[key] = _measure(model, demonstration, props)
    return _CACHE[key]


def _measure(model: TaskModel, demonstration: str, props: tuple[str | None, ...]) -> ActionDurations:
    encoder = model.encoder(demonstration)
    task = encoder.task
    try:
        trials = checked_trials(model, demonstration) if model.data_path(demonstration).exists() else []
    except BadInput:  # recorded in another scene: their times are not this scene's
        trials = []
    seen: list[list[float]] = [[] for _ in task.actions]
    grasps: list[list[float]] = [[] for _ in task.actions]
    for trial in trials:
        if not trial.readings:
            continue
        steps, tracker = track(encoder, trial)
        readings = trial.readings
        previous = readings[0].time
        for step, at in zip(steps, tracker.step_times):
            seen[step.action].append(max(0.1, at - previous))
            prop = props[step.action]
            held = next((r.time for r in readings if previous <= r.time <= at and prop is not None
                         and r.held == prop), None)
            if held is not None and at > previous:
                grasps[step.action].append((held - previous) / (at - previous))
            previous = at
    every = [d for ds in seen for d in ds]
    if not every:
        return ActionDurations(tuple((UNRECORDED_SECONDS,) for _ in task.actions), "unrecorded",
                               grasp_fraction=(UNRECORDED_GRASP,) * len(task.actions))
    fallback = (float(np.median(every)),)
    return ActionDurations(tuple(tuple(ds) if ds else fallback for ds in seen), "recorded", len(trials),
                           tuple(float(np.median(g)) if g else UNRECORDED_GRASP for g in grasps))
