"""What the intention model reads from perception each frame: a `SceneReading`.

A plain dataclass, so the intent layer stays free of the perception code (DESIGN.md): the app
turns each perception `Observation` (gesture, object attributes) into one. It carries only
what the camera gave: the gesture the CNN read, the prop the hand holds (the object layer's
judgement), each prop's area (inside / outside / held), the stack in the inside area, the
cup's content as its colour shows it, and the props' last seen positions (metres, world
frame, from the depth image), and where the hand is in the overhead frame (pixels).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from testbed.errors import BadInput, Problem


@dataclass(frozen=True)
class SceneReading:
    time: float
    gesture: str | None = None
    held: str | None = None
    areas: dict[str, str] = field(default_factory=dict)
    stack: tuple[str, ...] = ()
    cup_content: str | None = None
    positions: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    hand: tuple[float, float] | None = None

    def to_dict(self) -> dict:
        return {"t": round(self.time, 4), "g": self.gesture, "h": self.held, "a": self.areas,
                "s": list(self.stack), "c": self.cup_content,
                "p": {k: [round(float(x), 4) for x in v] for k, v in self.positions.items()},
                "hp": None if self.hand is None else [round(float(x), 2) for x in self.hand]}

    @classmethod
    def from_dict(cls, data: dict, source: str = "reading") -> SceneReading:
        try:
            return cls(float(data["t"]), data.get("g"), data.get("h"), dict(data.get("a") or {}),
                       tuple(data.get("s") or ()), data.get("c"),
                       {k: tuple(float(x) for x in v) for k, v in (data.get("p") or {}).items()},
                       None if data.get("hp") is None else tuple(float(x) for x in data["hp"]))
        except (KeyError, TypeError, ValueError) as err:
            raise BadInput(source, Problem("", "a reading with t, g, h, a, s, c, p", repr(err))) from None
