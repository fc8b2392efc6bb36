"""`testbed policy TASK`: the intention model's policy, state by state (Table 3's columns).

    testbed policy coffee_making --method irl            # task 3 (Fig. 8), Table 3's column
    testbed policy coffee_making --demo 1 --method frequency
    testbed policy cube_stacking --json

TASK is a scene task (coffee_making: the paper's demonstrated task `--demo` 1, 2 or 3;
cube_stacking) or a model name (coffee_task_2). The model learns from the demonstrations
recorded in the scene through perception (`--source recorded`, the default where they ship)
or from the symbolic demonstrator (`--source symbolic`). JSON: `states`, a list of
{id, name, action}, with the method, the source, the trials and, for IRL, each state's
reward, margin and whether the demonstrated action only ties there.
"""

from __future__ import annotations

import argparse
import math

from testbed.cli._common import emit
from testbed.errors import EXIT_OK, BadInput, Problem

SCENES = {"cube_stacking": "cube_stacking"}


def register(subparsers) -> None:
    p = subparsers.add_parser("policy", help="the intention model's policy for a task (Table 3)")
    p.add_argument("task", help="coffee_making, cube_stacking, or a model name (coffee_task_1 ...)")
    p.add_argument("--method", choices=("irl", "frequency"), default="irl")
    p.add_argument("--demo", type=int, choices=(1, 2, 3), default=3,
                   help="coffee making: which demonstrated task of section 4.1 (default 3)")
    p.add_argument("--source", choices=("auto", "recorded", "symbolic"), default="auto",
                   help="the demonstrations: recorded in the scene (default where they ship) or symbolic")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def model_name(task: str, demo: int) -> str:
    from testbed.intent.catalog import MODELS

    if task in MODELS:
        return task
    if task == "coffee_making":
        return f"coffee_task_{demo}"
    if task in SCENES:
        return SCENES[task]
    raise BadInput("TASK", Problem("", f"coffee_making, cube_stacking or one of {', '.join(MODELS)}", repr(task)))


def run(args: argparse.Namespace) -> int:
    from testbed.intent.trained import trained

    name = model_name(args.task, args.demo)
    result = trained(name, args.method, args.source)
    model = result.model
    task = model.task
    irl = model.irl
    states = []
    for i, st in enumerate(task.states):
        row = {"id": st.number, "name": st.name, "action": task.actions[int(model.policy[i])].name}
        if irl is not None:
            margin = float(irl.margins[i])
            row |= {"reward": round(float(irl.reward[i]), 6),
                    "margin": None if math.isnan(margin) else round(margin, 6), "tie": i in irl.tied_states}
        states.append(row)
    document = {"model": name, "task": task.name, "method": model.method, "source": result.source,
                "trials": result.trials, "message": model.message, "states": states}
    width = max(len(s["name"]) for s in states)
    lines = [f"{task.name}: {model.method} policy from {result.trials} {result.source} demonstrations"]
    for s in states:
        note = "  (tie: the demonstrated action)" if s.get("tie") else ""
        lines.append(f"  {s['id']:>2}  {s['name']:<{width}}  {s['action']}{note}")
    emit(args, document, lines)
    return EXIT_OK
