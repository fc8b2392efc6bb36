"""What a predictor is given: a compiled model's demonstrated task, and its episodes as the tracker read them.

`predictor_task(model, demonstration)` is the `PredictorTask` of one demonstrated task of a
compiled intention model (its states, actions, successor table, start, goal, the demonstrated
plan, and every demonstrated task's goal and plan). The episodes come from:

- `recorded_episodes`: the trials recorded in the scene, each frame's reading run through the
  state tracker (optionally corrupted first at a seeded rate, as `--perception-noise` does),
  with the time of each step from the trial's first frame;
- `symbolic_episodes`: the symbolic demonstrator's (the plan and the imperfections at their
  rates; or another population's imperfections), a step a second.

Both give lists of `Observed` (state, action, time), the first being the start.
"""

from __future__ import annotations

from testbed.intent.compiled import checked_trials
from testbed.intent.demonstrator import DemonstrationScript, Imperfection, demonstrate
from testbed.intent.reading_noise import ReadingNoise
from testbed.intent.recorded import RecordedTrial
from testbed.intent.state_tracker import StateTracker
from testbed.intent.symbolic import SymbolicTask
from testbed.intent.task_model import TaskModel
from testbed.predict.interface import Episode, Observed, PredictorTask, observations


def predictor_task(model: TaskModel, demonstration: str | None = None, seed: int = 0) -> PredictorTask:
    """The demonstrated task `demonstration` (default: the one the scene learns from) of `model`."""
    demo = model.demonstration(demonstration)
    task = demo.task
    index = {a.name: i for i, a in enumerate(task.actions)}
    others = [d for name, d in model.demonstrations.items() if name != demo.name]
    s = model.settings
    return PredictorTask(
        name=f"{model.name}/{demo.name}", states=tuple(st.name for st in task.states),
        actions=tuple(a.name for a in task.actions), successor=task.successor, start=task.start,
        goal=frozenset(task.goal), stop=task.stop, plan=tuple(index[a] for a in demo.script.plan),
        goals=tuple(frozenset(d.task.goal) for d in (demo, *others)),
        plans=tuple(tuple(index[a] for a in d.script.plan) for d in (demo, *others)), seed=seed,
        settings={"gamma": s.gamma, "l1_penalty": s.l1_penalty, "rule": s.rule, "threshold": s.threshold})


def symbolic_task(task: PredictorTask) -> SymbolicTask:
    """The intent layer's symbolic task behind a predictor's view (for predictors that learn the
    way the paper does: `intent.learn`)."""
    from testbed.intent.mdp import Action, State

    return SymbolicTask(task.name, tuple(State(k + 1, n) for k, n in enumerate(task.states)),
                        tuple(Action(a) for a in task.actions), task.successor, task.start, task.goal, task.stop,
                        {a: a for a in task.actions})


def tracked(model: TaskModel, demonstration: str, trial: RecordedTrial, noise: ReadingNoise | None = None) -> Episode:
    """One recorded trial through the state tracker: its observations with their times."""
    tracker = StateTracker(model.encoder(demonstration))
    t0 = trial.readings[0].time if trial.readings else 0.0
    start: Observed | None = None
    for reading in trial.readings:
        tracker.feed(noise(reading) if noise is not None else reading)
        if start is None and tracker.state is not None:
            start = Observed(tracker.state, None, reading.time - t0)
    task = model.demonstration(demonstration).task
    if trial.actions and trial.actions[-1] == task.actions[task.stop].name:
        tracker.close_trial()
    times = [t - t0 for t in tracker.step_times]
    episode = observations([tuple(s) for s in tracker.steps], times)
    if start is not None and (not episode or episode[0].state != start.state):
        episode = [start, *episode]
    elif start is not None:
        episode[0] = start
    return episode


def recorded_episodes(model: TaskModel, demonstration: str | None = None, noise: float = 0.0,
                      seed: int = 0) -> list[Episode]:
    """The recorded trials of a demonstration as the tracker read them (BadInput where they were
    recorded in another scene), each frame's reading corrupted at `noise` (seeded per trial)."""
    name = model.demonstration(demonstration).name
    out = []
    for trial in checked_trials(model, name):
        garble = None
        if noise > 0:
            garble = ReadingNoise(noise, seed * 100_003 + trial.trial)
            garble.watch((model,), _contents(model))
        out.append(tracked(model, name, trial, garble))
    return out


def _contents(model: TaskModel) -> tuple[str, ...]:
    """What a garbled container may hold: every content the model's content features read."""
    seen: dict[str, None] = {"empty": None}
    for f in model.features:
        if f.kind == "content":
            seen.update(dict.fromkeys(f.reads))
    return tuple(seen)


def symbolic_episodes(model: TaskModel, demonstration: str | None = None, trials: int | None = None,
                      seed: int = 0, imperfections: tuple[Imperfection, ...] | None = None) -> list[Episode]:
    """The symbolic demonstrator's episodes of a demonstration (its imperfections, or those
    given: another population's), a step a second."""
    demo = model.demonstration(demonstration)
    script = demo.script if imperfections is None else DemonstrationScript(demo.script.task, demo.script.plan,
                                                                           imperfections)
    s = model.settings
    episodes = demonstrate(script, trials or s.trials, seed=seed, sampling=s.sampling)
    return [observations([tuple(st) for st in steps], start=demo.task.start) for steps in episodes]
