"""Typed task specification: what a `tasks/<name>/task.yaml` file holds once validated.

The dataclasses double as the file's schema: pydantic validates a parsed YAML mapping into
them (types, required fields, no unknown fields), then `loader.py` checks what types cannot
say (model files exist, props stand on the table and do not overlap, actions name real props).

Lengths are metres, angles degrees, colours RGB(A) in 0..1 or a colour name.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import ConfigDict, Field
from pydantic.dataclasses import dataclass

_STRICT = ConfigDict(extra="forbid", frozen=True)

Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]
Identifier = Annotated[str, Field(pattern=r"^[a-z][a-z0-9_]*$")]

#: Cup contents the object layer can see from above (IRL paper, Fig. 7, plus the mixture).
CONTENTS = ("empty", "water", "coffee_powder", "water_coffee")
#: What a source prop gives: the pot pours water, the can gives coffee powder.
SUPPLIES = ("water", "coffee_powder")
#: The eight arm behaviours of the HBKN paper, in its Table 1 order.
BEHAVIOURS = ("WB", "WO", "Po", "Tch", "Pu", "Gr", "Re", "Th")
#: Motion primitives the simulated human can execute, and the parameters each one needs.
MOTIONS = {
    "grasp": ("target",),
    "place": ("target", "to"),
    "pour": ("target", "into"),
    "spoon": ("target", "source", "into"),
    "stack": ("target", "to"),
    "unstack": ("target",),
    "behaviour": ("behaviour", "target"),
    "stop": (),
}

NAMED_COLOURS = {
    "blue": (0.10, 0.25, 0.85),
    "green": (0.10, 0.62, 0.20),
    "red": (0.85, 0.10, 0.10),
    "yellow": (0.95, 0.82, 0.10),
    "white": (0.95, 0.95, 0.95),
    "black": (0.05, 0.05, 0.05),
    "purple": (0.55, 0.20, 0.70),
    "grey": (0.60, 0.60, 0.62),
}


@dataclass(config=_STRICT)
class Rect:
    """An axis-aligned rectangle on the table top, in world x, y."""

    min: Vec2
    max: Vec2

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        return (self.min[0] - margin <= x <= self.max[0] + margin
                and self.min[1] - margin <= y <= self.max[1] + margin)

    @property
    def centre(self) -> Vec2:
        return ((self.min[0] + self.max[0]) / 2, (self.min[1] + self.max[1]) / 2)


@dataclass(config=_STRICT)
class TableSpec:
    model: str = "table.urdf"
    size: Vec2 = (1.6, 1.0)
    height: float = Field(0.75, gt=0.2, lt=1.5)


@dataclass(config=_STRICT)
class AreasSpec:
    """The IRL paper's workspace (Fig. 6): an inside area where the human works, inside an
    outside area where the props wait."""

    inside: Rect
    outside: Rect


@dataclass(config=_STRICT)
class CameraSpec:
    """The overhead camera: straight down from `distance` metres above the table at `target`,
    the image's up towards +y; `width` x `height` pixels, vertical field of view `fov`."""

    target: Vec2 = (0.0, 0.0)
    distance: float = Field(1.6, gt=0.2, lt=5.0)
    fov: float = Field(53.0, gt=5.0, lt=120.0)
    width: int = Field(256, ge=16, le=2048)
    height: int = Field(256, ge=16, le=2048)
    rate_hz: float = Field(10.0, gt=0.0, le=240.0)
    near: float = Field(0.05, gt=0.0)
    far: float = Field(5.0, gt=0.0)


@dataclass(config=_STRICT)
class HumanSpec:
    hands: tuple[Literal["right", "left"], ...] = ("right", "left")
    #: where each palm waits between actions (x, y, z): the right over the table's front
    #: edge, the idle left in the lap, in front of the table and below its top
    rest: dict[str, Vec3] = Field(default_factory=lambda: {
        "right": (0.16, -0.40, 0.86), "left": (-0.24, -0.64, 0.73)})
    #: the hand that manipulates props
    working_hand: Literal["right", "left"] = "right"


@dataclass(config=_STRICT)
class AgentSpec:
    """The robot arm or the bear: a model standing at `base` (x, y) on the table, facing `yaw`."""

    model: str
    base: Vec2
    yaw: float = 0.0


@dataclass(config=_STRICT)
class PropSpec:
    name: Identifier
    model: str
    position: Vec2
    yaw: float = 0.0
    colour: str | tuple[float, float, float] | tuple[float, float, float, float] | None = None
    #: a container's initial content (the cup)
    content: Literal["empty", "water", "coffee_powder", "water_coffee"] | None = None
    #: what a source gives (the pot: water, the can: coffee powder)
    supplies: Literal["water", "coffee_powder"] | None = None
    stackable: bool = False


@dataclass(config=_STRICT)
class ActionSpec:
    """One entry of the action vocabulary; `{target}` in `name` expands over `targets`.

    `targets` is a list of prop names, or a mapping from the word used in the action name to
    the prop (`{blue: cube_blue}` gives `place blue`).
    """

    name: Annotated[str, Field(min_length=1)]
    motion: Literal["grasp", "place", "pour", "spoon", "stack", "unstack", "behaviour", "stop"]
    target: str | None = None
    targets: list[str] | dict[str, str] | None = None
    to: str | None = None
    into: str | None = None
    source: str | None = None
    behaviour: Literal["WB", "WO", "Po", "Tch", "Pu", "Gr", "Re", "Th"] | None = None


@dataclass(config=_STRICT)
class TaskFile:
    """The file as written: a task may `include` other tasks and add to them."""

    name: Identifier
    description: str = ""
    include: list[str] = Field(default_factory=list)
    table: TableSpec | None = None
    areas: AreasSpec | None = None
    places: dict[str, Vec2] = Field(default_factory=dict)
    camera: CameraSpec | None = None
    human: HumanSpec | None = None
    robot: AgentSpec | None = None
    bear: AgentSpec | None = None
    props: list[PropSpec] = Field(default_factory=list)
    actions: list[ActionSpec] = Field(default_factory=list)


@dataclass(frozen=True)
class Action:
    """One concrete action of the vocabulary, e.g. `place blue` -> stack cube_blue on `stack`."""

    name: str
    motion: str
    target: str | None = None
    to: str | None = None
    into: str | None = None
    source: str | None = None
    behaviour: str | None = None


@dataclass(frozen=True)
class Task:
    """A validated task: everything the world needs to build the scene, resolved."""

    name: str
    description: str
    path: str
    table: TableSpec
    areas: AreasSpec
    places: dict[str, Vec2]
    camera: CameraSpec
    human: HumanSpec
    robot: AgentSpec | None
    bear: AgentSpec | None
    props: tuple[PropSpec, ...]
    actions: dict[str, Action]

    def prop(self, name: str) -> PropSpec:
        for p in self.props:
            if p.name == name:
                return p
        raise KeyError(name)

    @property
    def prop_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.props)
