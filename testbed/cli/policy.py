"""`testbed policy TASK`: the intention model's policy, state by state (Table 3's columns).

    testbed policy coffee_making --method irl            # task 3 (Fig. 8), Table 3's column
    testbed policy coffee_making --demo task_1 --method frequency
    testbed policy cube_stacking --json

TASK is a task name or a path to a task file; `--model` picks one of its intention models
(the tabletop has two), `--demo` one of the model's demonstrated tasks by name or number
(default: the one the live scene learns from, the model's `learn_from`). The model learns
from the demonstrations recorded in the scene through perception (`--source recorded`, the
default where they ship) or from the symbolic demonstrator (`--source symbolic`). It is the
model compiled into the task folder (`testbed task compile`; compiled first where stale), the
one the scene suggests from. JSON: `states`, a list of {id, name, action}, with the method,
the source, the trials, the compiled file and, for IRL, each state's reward, margin and
whether the demonstrated action only ties there.
"""

from __future__ import annotations

import argparse
import math

from testbed.cli._common import emit, flag_aliases
from testbed.errors import EXIT_OK, BadInput, Problem


def register(subparsers) -> None:
    p = subparsers.add_parser("policy", help="the intention model's policy for a task (Table 3)")
    p.add_argument("task", help="a task name (coffee_making, cube_stacking) or a path to a task file")
    flag_aliases(p, name_or_path="task")
    p.add_argument("--model", default=None, help="which of the task's intention models (default: the first)")
    p.add_argument("--method", choices=("irl", "frequency"), default="irl")
    p.add_argument("--demo", default=None,
                   help="which demonstrated task, by name or number (default: the model's learn_from)")
    p.add_argument("--source", choices=("auto", "recorded", "symbolic"), default="auto",
                   help="the demonstrations: recorded in the scene (default where they ship) or symbolic")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def demonstration_name(model, demo: str | None) -> str | None:
    """A demonstration by name, or by its number in the task file (1, 2, ...)."""
    names = list(model.demonstrations)
    if demo is None or demo in names:
        return demo
    if demo.isdigit() and 1 <= int(demo) <= len(names):
        return names[int(demo) - 1]
    raise BadInput("--demo", Problem("", f"a demonstration of model {model.name} ({', '.join(names)}) "
                                         f"or its number 1..{len(names)}", repr(demo)))


def run(args: argparse.Namespace) -> int:
    from testbed.intent.compiled import learned_policy
    from testbed.intent.task_model import model_of
    from testbed.tasks.loader import load_task

    task_model = model_of(load_task(args.task), args.model)
    learned = learned_policy(task_model, args.method, demonstration_name(task_model, args.demo), args.source)
    task = learned.task
    states = []
    for i, st in enumerate(task.states):
        row = {"id": st.number, "name": st.name, "action": task.actions[int(learned.policy[i])].name}
        if learned.reward is not None:
            margin = float(learned.margins[i])
            row |= {"reward": round(float(learned.reward[i]), 6),
                    "margin": None if math.isnan(margin) else round(margin, 6), "tie": i in learned.tied_states}
        states.append(row)
    document = {"model": task_model.name, "demonstration": learned.demonstration.name, "task": task.name,
                "method": learned.method, "source": learned.source, "trials": learned.trials,
                "message": learned.message, "compiled": str(learned.path), "states": states}
    width = max(len(s["name"]) for s in states)
    lines = [f"{task.name}: {learned.method} policy from {learned.trials} {learned.source} demonstrations "
             f"(compiled: {learned.path})"]
    for s in states:
        note = "  (tie: the demonstrated action)" if s.get("tie") else ""
        lines.append(f"  {s['id']:>2}  {s['name']:<{width}}  {s['action']}{note}")
    emit(args, document, lines)
    return EXIT_OK
