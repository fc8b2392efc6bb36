"""The cube-stacking (pick-and-place) task model (the IRL paper, section 4.2, Fig. 10).

The states are the ordered stacks of distinct cubes (blue, green, red) in the inside area,
bottom to top: the empty area, 3 single cubes, 6 pairs, 6 stacks of three: 16 states, as
the paper counts them. Actions (Table 4's transport / grasp / release, composed into one
pick-and-place each): `place <colour>` takes a cube from the outside area to the top of the
stack (possible when that cube is outside), `remove <colour>` takes the top cube back outside
(possible when it is on top), `stop` ends the trial (possible anywhere). Goal: blue, green,
red from bottom to top, the demonstrated order.

Demonstration script (100 trials): place blue, place green, place red, stop; 10 % of the
trials first place the green cube on the empty area and remove it, 20 % place red on blue
before green and remove it (the wrong step of Fig. 10c, which the human corrects).
"""

from __future__ import annotations

from itertools import permutations
from types import MappingProxyType

from testbed.intent.demonstrator import DemonstrationScript, Imperfection
from testbed.intent.mdp import Action, State
from testbed.intent.symbolic import SymbolicTask

COLOURS = ("blue", "green", "red")

STACKS: tuple[tuple[str, ...], ...] = tuple(
    stack for k in range(len(COLOURS) + 1) for stack in permutations(COLOURS, k)
)
"""Every ordered stack, bottom to top: (), ('blue',), ..., ('red', 'green', 'blue')."""


def stack_name(stack: tuple[str, ...]) -> str:
    return ", ".join(stack) if stack else "empty"


STATES: tuple[State, ...] = tuple(State(i + 1, stack_name(st)) for i, st in enumerate(STACKS))

ACTIONS: tuple[Action, ...] = (
    tuple(Action(f"place {c}") for c in COLOURS)
    + tuple(Action(f"remove {c}") for c in COLOURS)
    + (Action("stop"),)
)

WORDING = MappingProxyType(
    {f"place {c}": f"place the {c} cube" for c in COLOURS}
    | {f"remove {c}": f"remove the {c} cube" for c in COLOURS}
    | {"stop": "stop: the stack is done"}
)


def _effects() -> dict[tuple[int, int], int]:
    index = {st: i for i, st in enumerate(STACKS)}
    names = [a.name for a in ACTIONS]
    out: dict[tuple[int, int], int] = {}
    for i, stack in enumerate(STACKS):
        for c in COLOURS:
            if c not in stack:
                out[(i, names.index(f"place {c}"))] = index[stack + (c,)]
        if stack:
            out[(i, names.index(f"remove {stack[-1]}"))] = index[stack[:-1]]
        out[(i, names.index("stop"))] = i
    return out


EFFECTS = MappingProxyType(_effects())

TASK = SymbolicTask(
    name="cube stacking",
    states=STATES,
    actions=ACTIONS,
    effects=EFFECTS,
    start=STACKS.index(()),
    goal=frozenset({STACKS.index(COLOURS)}),
    stop=len(ACTIONS) - 1,
    wording=WORDING,
    description="stack blue, green, red in the demonstrated order (section 4.2)",
)

SCRIPT = DemonstrationScript(
    TASK,
    ("place blue", "place green", "place red", "stop"),
    (
        Imperfection("place the green cube first and remove it", STACKS.index(()),
                     ("place green", "remove green"), 0.1),
        Imperfection("place red on blue before green and remove it", STACKS.index(("blue",)),
                     ("place red", "remove red"), 0.2),
    ),
)

FIG_10_HUMAN_ACTIONS = ("place blue", "place red", "remove red", "place green", "place red")
"""What the human does in Fig. 10 (b)-(f): blue, a wrong red, red removed, green, red."""
