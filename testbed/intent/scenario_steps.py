"""A scripted scenario's actions walked through the task's intention models, before it runs.

A scenario that asks for an action a model forbids is refused by the model, with its message
(DESIGN.md: whether an action is allowed is the model's `when:` alone): each human or arm step
is applied, in order, to every model that has the action, from the model's start; the first
step whose precondition fails in the state the steps before it lead to is reported, with the
conditions of its `when:` that fail there.
"""

from __future__ import annotations

from collections.abc import Sequence

from testbed.errors import BadInput, Problem
from testbed.intent.task_model import TaskModel, models_of
from testbed.tasks.lines import locate
from testbed.tasks.scenario import Scenario


def forbidden_steps(models: Sequence[TaskModel], steps: Sequence[tuple[str, str | None]]) -> list[Problem]:
    """`steps`: (field, action) per step, the field naming the step in the file (`steps[2].human`);
    None for a step that does nothing. One problem per model: its first forbidden step."""
    out: list[Problem] = []
    for model in models:
        state = model.task.start
        for where, action in steps:
            if action is None or action not in model.task.wording:
                continue
            refused = model.refusal(state, action)
            if refused is not None:
                out.append(Problem(where, refused.expected, f"{action!r} in {refused.got}, where the steps "
                                   "before it lead"))
                break
            state = model.task.step(state, model.task.action_index(action))
    return out


def check_scenario(scenario: Scenario) -> None:
    """BadInput naming the scenario file (and the step's line) if one of its steps is an
    action the task's models forbid where the steps before it lead."""
    steps = [(f"steps[{k}].{'human' if step.human else 'robot'}", step.human or step.robot)
             for k, step in enumerate(scenario.steps)]
    problems = forbidden_steps(models_of(scenario.task), steps)
    if problems:
        raise BadInput(scenario.path, locate(scenario.path, problems))
