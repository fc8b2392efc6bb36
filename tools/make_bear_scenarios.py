"""Write the bear scenarios of Table 1's participants from the paper's table.

    .venv/bin/python tools/make_bear_scenarios.py [--out tasks/bear_play/scenarios] [--task bear_play]

One file per participant, `table1_P<n>.yaml`, with the participant's trials in the paper's
order: (a) the ball alone, (b) the toy car alone (P2 twice), (c) both objects. The human's
steps are the row's interaction sequence; in (c) each behaviour is performed on the object of
the participant's intention ("Push the ball"). The expectations are the paper's results: the
behaviours recognised (every behaviour of the sequence), the object and the intention the bear
infers -- the participant's intention where the table says Right, and for 1(b) P2's first,
Wrong, trial the one the robot inferred instead (pushing: the pure model's replay, which
test_hbkn_table1.py checks against the table) -- and whether HI confirmed it. The files are
committed; this tool only keeps them in step with testbed/hbkn/table1.json.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from testbed.hbkn.actions import ActionKind, parse_action
from testbed.hbkn.constants import INTENTION_VERBS
from testbed.hbkn.reading import LearningSession
from testbed.hbkn.templates import DATA_DIR
from testbed.paths import tasks_dir

TABLE = DATA_DIR.parent / "table1.json"
OBJECT_WORDS = {"ball": "ball", "car": "toy_car"}


def _intention(text: str) -> tuple[str, str | None]:
    words = text.split()
    verb = INTENTION_VERBS[words[0]]
    obj = OBJECT_WORDS.get(words[-1]) if len(words) > 1 else None
    return verb, obj


def _trial(name: str, obj: str, row: dict) -> dict:
    sequence = row["sequence"]
    actions = [parse_action(a) for a in sequence]
    session = LearningSession()
    session.perceive_all(actions)
    wanted, _ = _intention(row["intention"])
    inferred = session.intent
    intention = wanted if row["result"] == "Right" else inferred
    return {
        "name": name,
        "objects": [obj],
        "steps": list(sequence),
        "expect": {
            "recognised": [a.behaviour for a in actions if a.kind is ActionKind.BEHAVIOUR],
            "object": obj,
            "intention": intention,
            "confirmed": actions[-1].kind is ActionKind.RIGHT_INTENT,
        },
    }


def scenarios(table: dict, task: str = "bear_play") -> dict[str, dict]:
    out: dict[str, dict] = {}
    numbers = [row["participant"] for row in table["c_both"]]
    for k, p in enumerate(numbers):
        trials = []
        for row in table["a_ball"]:
            if row["participant"] == p:
                trials.append(_trial(f"{p} (a) ball", "ball", row))
        for row in table["b_toy_car"]:
            if row["participant"].split()[0] == p:
                suffix = row["participant"][len(p):].strip()
                trials.append(_trial(f"{p} (b) toy car {suffix}".strip(), "toy_car", row))
        c = next(row for row in table["c_both"] if row["participant"] == p)
        verb, obj = _intention(c["intention"])
        trials.append({
            "name": f"{p} (c) both objects",
            "objects": ["ball", "toy_car"],
            "steps": [f"{b} {obj}" for b in c["sequence"]],
            "expect": {"recognised": list(c["sequence"]), "object": obj, "intention": verb},
        })
        out[f"table1_{p}.yaml"] = {
            "task": task,
            "name": f"table1_{p}",
            "description": f"Table 1, participant {p}: (a) the ball, (b) the toy car, (c) both objects "
                           f"({c['intention'].lower()}).",
            "participant": p,
            "seed": 100 + 10 * k,
            "trials": trials,
        }
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=tasks_dir() / "bear_play" / "scenarios")
    parser.add_argument("--task", default="bear_play", help="the task the scenarios play in (their task: field)")
    args = parser.parse_args()
    table = json.loads(TABLE.read_text())
    args.out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, doc in scenarios(table, args.task).items():
        header = (f"# {doc['description']}\n# Written by tools/make_bear_scenarios.py from testbed/hbkn/table1.json; "
                  "run with `testbed hbkn scenario`.\n")
        (args.out / name).write_text(header + yaml.safe_dump(doc, sort_keys=False, width=110))
        written.append(name)
    print(json.dumps({"written": written, "out": str(args.out)}))


if __name__ == "__main__":
    main()
