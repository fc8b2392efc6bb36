"""The motions the simulated human performs: one registry, one entry a motion.

Everything particular to a motion is in its entry, and nowhere else:

- `params`: the fields an action of it takes (`target`, `to`, `into`, `source`, `behaviour`);
- `check`: what the loader checks of them against the task (a pour's target supplies a
  liquid, its `into` is a container; a stack's target is stackable);
- `script`: what the simulated human does, as a sequence of the hand's building blocks
  (`Part`: a block's name and its options; the blocks are `testbed/sim/human.py`'s `BLOCKS`);
- `gesture`: the hand gesture it shows when the action names none (an action's own `gesture`
  comes first: the IRL paper's Table 1, Hold for the cup, GripTrans for the pot);
- what it does physically with its target: `takes` it into a free hand, `needs_held` (acts
  with the target in the hand), `ends_trial` (stop);
- `arm`: whether the robot arm can do it for the human, and where the arm puts the target
  (`to`: the action's place, `home`: where the target started; None: the arm cannot).

The simulator refuses only what is physically impossible (a hand that holds a prop cannot
take another, a prop another hand holds cannot be taken, a pour needs the pot in the hand);
whether an action is *allowed* is the intention model's `when:` alone.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

from testbed.errors import Problem

if TYPE_CHECKING:  # pragma: no cover
    from testbed.tasks.spec import PropSpec, TaskAction
    from testbed.tasks.substances import Substances

#: Every field an action may give a motion; each motion takes those in its `params`.
PARAMETERS = ("target", "to", "into", "source", "behaviour")
#: `to:` may always name where the target started.
HOME = "home"


@dataclass(frozen=True)
class Part:
    """One building block of a motion's script: `block` names one of the simulated human's
    movements (testbed/sim/human.py, BLOCKS), `options` its keyword arguments."""

    block: str
    options: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))


@dataclass(frozen=True)
class TaskView:
    """What a motion's check may look at: the task's props by name, its places, its substances."""

    props: Mapping[str, PropSpec]
    places: Mapping[str, Any]
    substances: Substances


Check = Callable[["TaskAction", TaskView, str], list[Problem]]


@dataclass(frozen=True)
class MotionEntry:
    name: str
    params: tuple[str, ...]
    script: tuple[Part, ...]
    gesture: str | None = None
    takes: bool = False
    needs_held: bool = False
    ends_trial: bool = False
    arm: str | None = None  # "to" or "home": the arm can do it, putting the target there
    check: Check | None = None
    doc: str = ""


# ------------------------------------------------------------------------------ checks


def _supplies(form: str, key: str) -> Check:
    def check(action: TaskAction, task: TaskView, where: str) -> list[Problem]:
        prop = task.props[getattr(action, key)]
        if prop.supplies is not None and task.substances.form(prop.supplies) == form:
            return []
        givers = [n for n, p in task.props.items() if p.supplies and task.substances.form(p.supplies) == form]
        return [Problem(f"{where}.{key}", f"a prop that supplies a {form} ({', '.join(givers) or 'none does'})",
                        repr(getattr(action, key)))]

    return check


def _container(key: str) -> Check:
    def check(action: TaskAction, task: TaskView, where: str) -> list[Problem]:
        if task.props[getattr(action, key)].content is not None:
            return []
        return [Problem(f"{where}.{key}", "a container (a prop with a content)", repr(getattr(action, key)))]

    return check


def _stackable(action: TaskAction, task: TaskView, where: str) -> list[Problem]:
    if task.props[action.target].stackable:
        return []
    return [Problem(f"{where}.target", "a stackable prop", repr(action.target))]


def _all(*checks: Check) -> Check:
    return lambda action, task, where: [p for c in checks for p in c(action, task, where)]


# ------------------------------------------------------------------------------ the registry


def _entries(*entries: MotionEntry) -> Mapping[str, MotionEntry]:
    return MappingProxyType({e.name: e for e in entries})


MOTIONS: Mapping[str, MotionEntry] = _entries(
    MotionEntry("grasp", ("target",), (Part("grasp", {"hold": True}),), gesture="Grip", takes=True,
                doc="take the target and hold it up in front of the human"),
    MotionEntry("place", ("target", "to"), (Part("put_down"),), needs_held=True, arm="to",
                doc="put the held target down at `to` (a place, or home)"),
    MotionEntry("pour", ("target", "into"), (Part("pour"),), gesture="GripTrans", needs_held=True,
                check=_all(_supplies("liquid", "target"), _container("into")),
                doc="tilt the held target's spout over `into` until what it supplies runs"),
    MotionEntry("spoon", ("target", "source", "into"), (Part("spoon"),), gesture="Spoon", needs_held=True,
                check=_all(_supplies("solid", "source"), _container("into")),
                doc="dip the held spoon into `source` and turn it over `into`"),
    MotionEntry("stack", ("target", "to"), (Part("grasp", {"hold": False}), Part("put_down")), gesture="Grip",
                takes=True, arm="to", check=_stackable,
                doc="take the target and set it on whatever stands at `to`"),
    MotionEntry("unstack", ("target",), (Part("grasp", {"hold": False}), Part("put_down", {"to": HOME})),
                gesture="Grip", takes=True, arm="home", check=_stackable,
                doc="take the target off the stack and set it back where it started"),
    MotionEntry("behaviour", ("behaviour", "target"), (Part("behaviour"),),
                doc="one of the HBKN paper's eight arm behaviours, on the target"),
    MotionEntry("stop", (), (Part("rest"),), gesture="Empty", ends_trial=True,
                doc="back to rest: the human considers the task done"),
)


def motion(name: str) -> MotionEntry:
    """A motion's entry (KeyError for an unknown one: the loader checks names first)."""
    return MOTIONS[name]


def check_action(action: TaskAction, task: TaskView, where: str) -> list[Problem]:
    """Every fault of one concrete action: an unknown motion, a missing or extra parameter,
    a prop or place that does not exist, what the motion's own check finds."""
    entry = MOTIONS.get(action.motion)
    if entry is None:
        return [Problem(f"{where}.motion", f"a motion ({', '.join(MOTIONS)})", repr(action.motion))]
    out: list[Problem] = []
    for key in PARAMETERS:
        value = getattr(action, key)
        if key in entry.params and value is None:
            out.append(Problem(f"{where}.{key if key != 'target' else 'target(s)'}",
                               f"a {key} for a '{entry.name}' action"))
        elif key not in entry.params and value is not None:
            out.append(Problem(f"{where}.{key}", f"nothing: a '{entry.name}' action takes only "
                               f"{', '.join(entry.params) or 'no parameters'}", repr(value)))
    if out:
        return out
    for key in ("target", "into", "source"):
        value = getattr(action, key)
        if value is not None and value not in task.props:
            out.append(Problem(f"{where}.{key}", f"a prop of this task ({', '.join(task.props)})", repr(value)))
    if out:
        return out
    if action.to is not None and action.to != HOME and action.to not in task.places:
        out.append(Problem(f"{where}.to", f"'{HOME}' or a place ({', '.join(task.places) or 'none defined'})",
                           repr(action.to)))
    if action.assist and (entry.arm is None or action.target is None):
        doable = ", ".join(e.name for e in MOTIONS.values() if e.arm is not None)
        out.append(Problem(f"{where}.assist", f"a motion the arm can do (a pick-and-place of a prop: {doable})",
                           f"motion {entry.name}"))
    if entry.check is not None:
        out += entry.check(action, task, where)
    return out
