"""What crosses between the bear's mind and its body: the body's state in, commands out.

The mind (bear_mind.py) is told, each time step, what the bear knows of itself (`BearBody`,
with the `BehaviourOutcome` of its last behaviour) and answers with `Look` and `Perform` commands; the
app's agent carries them to the simulated bear. `BearAct` records what the mind asked for.
A viewer button's payload becomes a human action through `button_action`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from testbed.errors import BadInput, Problem
from testbed.hbkn.actions import HumanAction, parse_action
from testbed.hbkn.constants import BEHAVIOURS


@dataclass(frozen=True)
class BehaviourOutcome:
    """What the bear's last behaviour physically did (its body reports it)."""

    behaviour: str
    target: str | None
    touched: bool = False
    grasped: bool = False
    released: bool = False
    reached: bool = True
    refused: str | None = None

    def to_dict(self) -> dict:
        return {"touched": self.touched, "grasped": self.grasped, "released": self.released,
                "reached": self.reached, "refused": self.refused}


@dataclass(frozen=True)
class BearBody:
    """What the bear knows of itself: whether it is busy (moving, or a behaviour is queued),
    what a paw holds, what its last behaviour did, and whether a paw reaches a point within
    `clearance` (its own arm kinematics)."""

    busy: bool
    held: str | None
    outcome: BehaviourOutcome | None
    can_reach: Callable[[np.ndarray, float], bool]


@dataclass(frozen=True)
class Look:
    """Turn the head towards a point."""

    point: np.ndarray


@dataclass(frozen=True)
class Perform:
    """Do a behaviour (or 'ask', 'rest', 'look') on a target."""

    behaviour: str
    target: str | None


@dataclass
class BearAct:
    time: float
    behaviour: str
    target: str | None
    kind: str  # trial, intent, ask, ask for the object, put down
    outcome: dict | None = None

    def to_dict(self) -> dict:
        return {"time": round(self.time, 2), "behaviour": self.behaviour, "object": self.target, "kind": self.kind,
                "outcome": self.outcome}


def button_action(payload: dict) -> HumanAction:
    """A viewer button's payload, {"feedback": "Pos"|"Neg"|"HI", "behaviour": "Tch"} (or
    {"action": "Pos(Tch)"}), as the human action it stands for; BadInput naming the field."""
    if not isinstance(payload, dict):
        raise BadInput("bear command", Problem("", "a mapping", type(payload).__name__))
    if "action" in payload:
        return parse_action(str(payload["action"]), source="bear feedback")
    kind, name = payload.get("feedback"), payload.get("behaviour")
    if kind not in ("Pos", "Neg", "HI"):
        raise BadInput("bear command", Problem("feedback", "Pos, Neg or HI", repr(kind)))
    if name not in BEHAVIOURS:
        raise BadInput("bear command", Problem("behaviour", f"one of {', '.join(BEHAVIOURS)}", repr(name)))
    return parse_action(f"{kind}({name})", source="bear feedback")
