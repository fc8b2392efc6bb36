"""What an environment is made from: a task file with an arm, checked as `task validate` checks it.

`load_team_task(path_or_name)` validates the task (stages 1 and 2 of `testbed task validate`:
a task that does not validate is refused with the validator's findings, file, line and field),
takes its intention model that holds the task's `assist: true` actions (a task with none is
refused), and gathers what both modes need:

- the demonstrated task of that model (its goal, its plan) and the population of simulated
  humans (the demonstration's own imperfections, or a population the model declares);
- the arm's actions: the model's actions the task file marks `assist: true` whose motion the
  arm can do, with the prop each acts on (a prop or goal out of the arm's reach is never
  offered);
- how long each action takes in the scene (`durations.py`);
- a digest of the rules: the task files that declare the model, the scene they build and the
  environment's version. It is in the env's spec and in every `info`, so results made under
  other rules cannot be mixed in silently.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from testbed.authoring.validate import validate
from testbed.envs.durations import ActionDurations, action_durations
from testbed.envs.rules_digest import rules_digest
from testbed.errors import BadInput, Problem
from testbed.intent.demonstrator import Imperfection
from testbed.intent.symbolic import SymbolicTask
from testbed.intent.task_model import Demonstration, TaskModel, models_of
from testbed.sim.robot import REACH
from testbed.tasks.loader import load_task
from testbed.tasks.motions import motion
from testbed.tasks.spec import Task


@dataclass(frozen=True, eq=False)
class TeamTask:
    """A task the arm and the simulated human do together."""

    task: Task
    model: TaskModel
    demonstration: Demonstration
    assists: tuple[int, ...]  # the model's action indices the arm can do, in the model's order
    props: tuple[str | None, ...]  # per model action: the prop it acts on (None: stop)
    population: str  # "demonstration" or a declared population's name
    imperfections: tuple[Imperfection, ...]
    durations: ActionDurations
    digest: str

    @property
    def symbolic(self) -> SymbolicTask:
        return self.demonstration.task

    @property
    def name(self) -> str:
        return self.task.name

    @cached_property
    def action_names(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.symbolic.actions)

    @property
    def plan(self) -> dict[int, int]:
        """The demonstrated plan: state -> the plan's action there."""
        return self.demonstration.script.plan_policy()


def load_team_task(task: str | Path, population: str | None = None, digest: str | None = None) -> TeamTask:
    """The task at `task` (a folder, a task.yaml or a shipped task's name), checked and gathered;
    BadInput with the validator's findings, or naming what is missing (or, with `digest`, the
    rules changed since that digest was taken)."""
    report = validate(task)
    findings = [f for stage in report.stages[:2] for f in stage.findings]
    if findings:
        first = findings[0]
        raise BadInput(first.file, [f.problem for f in findings if f.file == first.file])
    spec = load_task(report.path)
    where = spec.path
    if spec.robot is None:
        raise BadInput(where, Problem("robot", "a robot arm (robot: {model: franka_panda/panda.urdf, base: ...}) "
                                               "for an environment whose agent is the arm", "none"))
    for model in models_of(spec):
        names = [a.name for a in model.task.actions]
        assists = tuple(k for k, name in enumerate(names) if _arm_can(spec, name))
        if assists:
            break
    else:
        raise BadInput(where, Problem("actions", "at least one action with assist: true that the arm can do "
                                                 "(a pick-and-place within its reach) in an intention model",
                                      "none"))
    demo = model.demonstration()
    if digest is not None and digest != rules_digest(spec):
        raise BadInput(where, Problem("digest", f"the rules the env id was registered with ({digest})",
                                      f"{rules_digest(spec)}: the task file changed since; import testbed.envs "
                                      "again, or make the env with testbed.envs.make(PATH)"))
    if population is None or population == "demonstration":
        population, imperfections = "demonstration", demo.script.imperfections
    else:
        imperfections = model.population(population)
    props = tuple(spec.actions[name].target if name in spec.actions else None
                  for name in (a.name for a in model.task.actions))
    return TeamTask(spec, model, demo, assists, props, population, tuple(imperfections),
                    action_durations(model, demo.name, props), rules_digest(spec))


def _arm_can(task: Task, name: str) -> bool:
    """An `assist: true` action whose motion the arm can do, its prop and goal within reach."""
    action = task.actions.get(name)
    if action is None or not action.assist or action.target is None or motion(action.motion).arm is None:
        return False
    base = task.robot.base
    props = {p.name: p.position for p in task.props}
    goal = task.places.get(action.to) if motion(action.motion).arm == "to" and action.to else None
    points = [props.get(action.target)] + ([goal] if goal is not None else [])
    return all(xy is not None and math.dist(xy[:2], base[:2]) <= REACH for xy in points)

