"""From a `SceneReading` to an MDP state: the state encoders of the two tasks (section 3.2).

The paper builds the states from the object layer (the cup's area and content, the stack)
composed with the hand's status (free, or holding a prop): |S| = |S_o| x |S_m| before the
combinations that cannot happen are pruned. A reading that matches no state of the task
(the cup outside with the pot in hand, a stack with a cube twice, a content not read) encodes
to None: the tracker then keeps the last state it was sure of.

Self-loop actions (a second spoonful at state 8, more water at state 5) leave the state as
it is; the encoder's `cues` say how they show: the prop in hand visits a place (the spoon the
coffee can) or rises (the pot tilting to pour). See `state_tracker.py`.
"""

from __future__ import annotations

from dataclasses import dataclass

from testbed.intent import coffee, stacking
from testbed.intent.scene_reading import SceneReading
from testbed.intent.symbolic import SymbolicTask

#: The cup contents as the ten coffee states tell them apart (Fig. 7): liquid or powder.
CONTENT_CLASS = {"empty": "empty", "water": "liquid", "water_coffee": "liquid", "coffee_powder": "powder"}


@dataclass(frozen=True)
class Cue:
    """How a self-loop `action` shows: the `prop` in hand comes within `radius` metres (in the
    table plane) of the prop `near` and, with `rise`, at least that many metres above it (the
    pot tipped up over the cup to pour); the action counts when the prop leaves that zone."""

    action: str
    prop: str
    near: str
    radius: float = 0.15
    rise: float | None = None


class StateEncoder:
    """A task's encoder: `encode(reading)` -> state index or None."""

    task: SymbolicTask
    cues: tuple[Cue, ...] = ()

    def encode(self, reading: SceneReading) -> int | None:
        raise NotImplementedError


# (cup content class, what the hand holds) -> paper state number, cup inside
_COFFEE_INSIDE = {
    ("empty", None): 3, ("empty", "pot"): 4, ("liquid", "pot"): 5, ("liquid", None): 6,
    ("empty", "spoon"): 7, ("powder", "spoon"): 8, ("powder", None): 9, ("powder", "pot"): 10,
}


class CoffeeEncoder(StateEncoder):
    """The ten states of Table 3 / Fig. 7 (`coffee.STATES`)."""

    cues = (Cue("spoon up coffee", "spoon", near="coffee_can", radius=0.15),
            Cue("pour water", "pot", near="cup", radius=0.3, rise=0.28))

    def __init__(self, task: SymbolicTask = coffee.TASK_3):
        self.task = task
        self._index = {s.number: i for i, s in enumerate(task.states)}

    def encode(self, reading: SceneReading) -> int | None:
        held = reading.held
        if held == "cup":
            return self._index[2]
        if held not in (None, "pot", "spoon"):
            return None
        area = reading.areas.get("cup")
        if area == "outside":
            return self._index[1] if held is None else None
        if area != "inside":
            return None
        number = _COFFEE_INSIDE.get((CONTENT_CLASS.get(reading.cup_content or ""), held))
        return None if number is None else self._index[number]


class StackingEncoder(StateEncoder):
    """The 16 ordered stacks of section 4.2 (`stacking.STACKS`).

    `colours` names each cube prop's colour (the task file's `place {target}` targets);
    a stack holding a prop that is not a cube of the model is no state."""

    def __init__(self, task: SymbolicTask = stacking.TASK, colours: dict[str, str] | None = None):
        self.task = task
        self.colours = dict(colours or {f"cube_{c}": c for c in stacking.COLOURS})
        self._index = {st: i for i, st in enumerate(stacking.STACKS)}

    def encode(self, reading: SceneReading) -> int | None:
        try:
            stack = tuple(self.colours[name] for name in reading.stack)
        except KeyError:
            return None
        return self._index.get(stack)
