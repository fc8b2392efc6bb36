"""Scripted scenarios: `tasks/<task>/scenarios/<name>.yaml`, a seed and a list of steps.

    task: cube_stacking
    seed: 3
    steps:
      - expect: place blue
      - human: place blue
        expect: place green

A step's `human` action is performed by the simulated human, its `robot` action by the arm
(an action with `assist: true`, approved in the browser: `robot: place green`); `expect` is the suggestion the
intention model should then give, and `correction: true` / `false` whether it must be shown
as a correction of a wrong step (checked by `testbed scenario run`). Validated on load like
a task file: unknown actions are an error naming the step.

A scenario folder may also hold bear scenarios (the HBKN experiments, `trials:` instead of
`steps:`, read by `testbed.hbkn.bear_scenario`): `scenario_kind` tells the two apart by the
file's top-level keys. Both kinds name their task the same way (`task_of`).
"""

from __future__ import annotations

from pathlib import Path

import yaml
from pydantic import ConfigDict, Field, TypeAdapter, ValidationError
from pydantic.dataclasses import dataclass

from testbed.errors import BadInput, Problem
from testbed.tasks.lines import locate
from testbed.tasks.loader import load_task
from testbed.tasks.problems import problem_of
from testbed.tasks.spec import Task

_STRICT = ConfigDict(extra="forbid", frozen=True)


@dataclass(config=_STRICT)
class ScenarioStep:
    human: str | None = None
    robot: str | None = None
    expect: str | None = None
    correction: bool | None = None


@dataclass(config=_STRICT)
class ScenarioFile:
    task: str
    seed: int = 0
    description: str = ""
    steps: list[ScenarioStep] = Field(default_factory=list)


@dataclass(frozen=True)
class Scenario:
    path: str
    name: str
    task: Task
    seed: int
    description: str
    steps: tuple[ScenarioStep, ...]


def scenario_kind(path: str | Path) -> str:
    """"bear" for a file whose top level has `trials:` and no `steps:` (a bear scenario),
    else "intention" (whose loader also reports a file that is no scenario at all)."""
    try:
        data = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError):
        return "intention"
    return "bear" if isinstance(data, dict) and "trials" in data and "steps" not in data else "intention"


def task_of(file: Path, name: str) -> Task:
    """The task a scenario file names in its `task:` field: the task file of the folder the
    scenario lies in (`<task>/scenarios/x.yaml` -> `<task>/task.yaml`) when that folder is the
    task named (so a copied task folder runs its own scenarios), else the task by name or path.
    BadInput naming the scenario file and its `task` field when it does not load."""
    ref = name
    sibling = file.parent.parent / "task.yaml"
    if sibling.is_file() and sibling.parent.name == name:
        ref = str(sibling)
    try:
        return load_task(ref)
    except BadInput as err:
        raise BadInput(file, locate(file, [Problem("task", "a task that loads", err.message)])) from None


def load_scenario(path: str | Path) -> Scenario:
    file = Path(path)
    try:
        data = yaml.safe_load(file.read_text())
    except OSError as err:
        raise BadInput(file, Problem("", "a readable scenario file", err.strerror)) from None
    except yaml.YAMLError as err:
        raise BadInput(file, Problem("", "valid YAML", str(getattr(err, "problem", err)))) from None
    if not isinstance(data, dict):
        raise BadInput(file, Problem("", "a mapping with task, seed and steps", type(data).__name__))
    try:
        spec = TypeAdapter(ScenarioFile).validate_python(data)
    except ValidationError as err:
        raise BadInput(file, locate(file, [problem_of(e) for e in err.errors()])) from None
    task = task_of(file, spec.task)
    problems = []
    for k, step in enumerate(spec.steps):
        if step.human is None and step.robot is None and step.expect is None:
            problems.append(Problem(f"steps[{k}]", "a 'human' or 'robot' action and/or an 'expect'ed suggestion"))
        if step.human is not None and step.robot is not None:
            problems.append(Problem(f"steps[{k}]", "one actor a step: 'human' or 'robot'", "both"))
        robot_action = task.actions.get(" ".join(step.robot.split())) if step.robot is not None else None
        if step.robot is not None and (task.robot is None or robot_action is None or not robot_action.assist):
            doable = ", ".join(n for n, a in task.actions.items() if a.assist) or "none"
            problems.append(Problem(f"steps[{k}].robot", f"an action the arm can do (assist: true: {doable}) "
                                    "in a task with a robot arm", repr(step.robot)))
        for key in ("human", "robot", "expect"):
            value = getattr(step, key)
            if value is not None and " ".join(value.split()) not in task.actions:
                problems.append(Problem(f"steps[{k}].{key}", f"an action of task {task.name} "
                                        f"({', '.join(task.actions)})", repr(value)))
    if problems:
        raise BadInput(file, locate(file, problems))
    return Scenario(str(file), file.stem, task, spec.seed, spec.description, tuple(spec.steps))
