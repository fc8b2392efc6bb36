"""Human actions (HA) the intention-reading algorithm perceives, and their text form.

Section IV.2 and Algorithm 2 know four kinds of HA, written as in Table 1:

    Pu        a recognised human arm behaviour B               (HA = B_i^j)
    Pos(Gr)   positive feedback on the robot's trial behaviour (HA = PosFeed(B_i^j))
    Neg(Pu)   negative feedback on a trial behaviour           (HA = NegFeed(B_i^j))
    HI(Th)    right-intent feedback: "B is my intention"       (HA = RightFeed(B_i^j))

The paper's long names (PosFeed, NegFeed, RightFeed) are accepted too, and names are matched
without regard to case ("pos(gr)" is Pos(Gr)). Anything else is a `BadInput` that names the
source, the item's position and what was expected.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from enum import Enum

from testbed.errors import BadInput, Problem
from testbed.hbkn.constants import ALPHA, BEHAVIOURS, BETA, GAMMA


class ActionKind(Enum):
    BEHAVIOUR = "behaviour"
    POSITIVE = "positive"
    NEGATIVE = "negative"
    RIGHT_INTENT = "right_intent"


_WRAPPER = {ActionKind.POSITIVE: "Pos", ActionKind.NEGATIVE: "Neg", ActionKind.RIGHT_INTENT: "HI"}
_KIND_NAMES = {
    "pos": ActionKind.POSITIVE,
    "posfeed": ActionKind.POSITIVE,
    "neg": ActionKind.NEGATIVE,
    "negfeed": ActionKind.NEGATIVE,
    "hi": ActionKind.RIGHT_INTENT,
    "rightfeed": ActionKind.RIGHT_INTENT,
}
_BEHAVIOUR_NAMES = {b.lower(): b for b in BEHAVIOURS}
_FORM = re.compile(r"^\s*(?:(?P<kind>[A-Za-z]+)\s*\(\s*(?P<inner>[A-Za-z]*)\s*\)|(?P<bare>[A-Za-z]+))\s*$")
EXPECTED_FORM = "a human action: a behaviour (e.g. Pu), Pos(B), Neg(B) or HI(B)"
EXPECTED_BEHAVIOUR = f"a behaviour, one of {', '.join(BEHAVIOURS)}"


@dataclass(frozen=True)
class HumanAction:
    """One HA: its kind and the behaviour node B_i^j it names."""

    kind: ActionKind
    behaviour: str

    def __post_init__(self) -> None:
        if self.behaviour not in BEHAVIOURS:
            raise BadInput("human action", Problem("behaviour", EXPECTED_BEHAVIOUR, repr(self.behaviour)))

    @property
    def reward(self) -> float:
        """Algorithm 2: alpha for B or PosFeed(B), beta for NegFeed(B), gamma for RightFeed(B)."""
        if self.kind in (ActionKind.BEHAVIOUR, ActionKind.POSITIVE):
            return ALPHA
        if self.kind is ActionKind.NEGATIVE:
            return BETA
        return GAMMA

    @property
    def updates_transitions(self) -> bool:
        """Fig. 3(a): a recognised behaviour or positive feedback updates TP (Algorithm 1)
        before the utilities; negative and right-intent feedback update only the utilities."""
        return self.kind in (ActionKind.BEHAVIOUR, ActionKind.POSITIVE)

    def __str__(self) -> str:
        if self.kind is ActionKind.BEHAVIOUR:
            return self.behaviour
        return f"{_WRAPPER[self.kind]}({self.behaviour})"


def behaviour(name: str) -> HumanAction:
    return HumanAction(ActionKind.BEHAVIOUR, name)


def _problem(text: str, where: str) -> Problem | HumanAction:
    match = _FORM.match(text)
    if not match:
        return Problem(where, EXPECTED_FORM, repr(text))
    if match.group("bare") is not None:
        name = _BEHAVIOUR_NAMES.get(match.group("bare").lower())
        if name is None:
            return Problem(where, EXPECTED_BEHAVIOUR, repr(match.group("bare")))
        return HumanAction(ActionKind.BEHAVIOUR, name)
    kind = _KIND_NAMES.get(match.group("kind").lower())
    if kind is None:
        return Problem(where, "feedback written Pos(B), Neg(B) or HI(B)", repr(match.group("kind")))
    name = _BEHAVIOUR_NAMES.get(match.group("inner").lower())
    if name is None:
        return Problem(where, f"{_WRAPPER[kind]}(B) with B {EXPECTED_BEHAVIOUR}", repr(text.strip()))
    return HumanAction(kind, name)


def parse_action(text: str | HumanAction, source: str = "human action", where: str = "") -> HumanAction:
    """One HA from its Table 1 text (`"Pu"`, `"Pos(Gr)"`, `"Neg(Pu)"`, `"HI(Th)"`)."""
    if isinstance(text, HumanAction):
        return text
    if not isinstance(text, str):
        raise BadInput(source, Problem(where, EXPECTED_FORM, type(text).__name__))
    result = _problem(text, where)
    if isinstance(result, Problem):
        raise BadInput(source, result)
    return result


def parse_sequence(items: str | Iterable[str | HumanAction], source: str = "sequence") -> tuple[HumanAction, ...]:
    """A comma-separated string (`"Tch,Gr,Th,HI(Th)"`) or a list of items -> HAs.

    Every bad item is reported at once, by its position (`[2]`).
    """
    if isinstance(items, str):
        parts: list = items.split(",") if items.strip() else []
    else:
        parts = list(items)
    if not parts:
        raise BadInput(source, Problem("", "at least one human action, e.g. Tch,Gr,Th,HI(Th)", "nothing"))
    actions: list[HumanAction] = []
    problems: list[Problem] = []
    for i, part in enumerate(parts):
        if isinstance(part, HumanAction):
            actions.append(part)
            continue
        if not isinstance(part, str):
            problems.append(Problem(f"[{i}]", EXPECTED_FORM, type(part).__name__))
            continue
        result = _problem(part, f"[{i}]")
        if isinstance(result, Problem):
            problems.append(result)
        else:
            actions.append(result)
    if problems:
        raise BadInput(source, problems)
    return tuple(actions)
