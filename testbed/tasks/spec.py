"""Typed task specification: what a `tasks/<name>/task.yaml` file holds once validated.

The dataclasses double as the file's schema: pydantic validates a parsed YAML mapping into
them (types, required fields, no unknown fields), then `loader.py` checks what types cannot
say (model files exist, props stand on the table and do not overlap, actions name real props).

Lengths are metres, angles degrees, colours RGB(A) in 0..1 or a colour name.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import ConfigDict, Field
from pydantic.dataclasses import dataclass

from testbed.tasks.motions import MOTIONS
from testbed.tasks.substances import Substances

_STRICT = ConfigDict(extra="forbid", frozen=True)

Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]
Identifier = Annotated[str, Field(pattern=r"^[a-z][a-z0-9_]*$")]

#: The eight arm behaviours of the HBKN paper, in its Table 1 order.
BEHAVIOURS = ("WB", "WO", "Po", "Tch", "Pu", "Gr", "Re", "Th")
#: The hand gestures of the IRL paper's Fig. 4 / Table 1 (what the gesture CNN reads).
GESTURES = ("Empty", "Grip", "GripTrans", "Spoon", "Hold")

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


def rgba(colour) -> tuple[float, float, float, float] | None:
    """A checked colour (a name of NAMED_COLOURS, RGB or RGBA in 0..1) as RGBA."""
    if colour is None:
        return None
    rgb = NAMED_COLOURS[colour] if isinstance(colour, str) else tuple(float(v) for v in colour)
    return tuple(rgb) + ((1.0,) if len(rgb) == 3 else ())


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
    colour: Colour | None = None
    #: a container's initial content: `empty` or one of the task's substances (the cup)
    content: Identifier | None = None
    #: the substance a source gives (the pot: water, the can: coffee powder)
    supplies: Identifier | None = None
    stackable: bool = False


Colour = str | tuple[float, float, float] | tuple[float, float, float, float]


@dataclass(config=_STRICT)
class SubstanceSpec:
    """One entry of `substances:`: its colour as the camera sees it (a colour name, or RGB(A)
    in 0..1) and its form (a liquid is poured from a spout, a solid spooned from an opening)."""

    colour: Colour
    form: Literal["liquid", "solid"]


@dataclass(config=_STRICT)
class MixtureSpec:
    """One entry of `mixtures:`: two contents that give a third, declared as a substance too
    (`{of: [water, coffee_powder], gives: water_coffee}`)."""

    of: tuple[Identifier, Identifier]
    gives: Identifier


Condition = Any
"""A condition or effect on one state feature, as written (checked by the intention model,
`testbed/intent/features.py`): a value, a list of values, or a mapping such as `{top: cube_red}`."""


@dataclass(config=_STRICT)
class CueSpec:
    """How an action that leaves the model's state unchanged shows (a second spoonful, more
    water): the held `prop` (default: the action's target) comes within `radius` metres of the
    prop `near` in the table plane and, with `rise`, at least that many metres above it."""

    near: str
    prop: str | None = None
    radius: float = Field(0.15, gt=0.0, lt=2.0)
    rise: float | None = Field(None, gt=0.0, lt=1.0)


@dataclass(config=_STRICT)
class ActionSpec:
    """One entry of the action vocabulary; `{target}` in `name` expands over `targets`.

    `targets` is a list of prop names, or a mapping from the word used in the action name to
    the prop (`{blue: cube_blue}` gives `place blue`). In a task with an intention model
    (`model:`), `when` is the action's precondition and `then` its effect, a condition and an
    effect per state feature (`{target}` there stands for the target prop, in `says` for the
    word); `says` is the suggestion's text, `gesture` the hand gesture the action shows (the
    IRL paper's Table 1: the gesture the hand closes into, or carries the prop with), `cue`
    how a repetition that changes no feature is seen, `assist` whether the arm may do it.
    """

    name: Annotated[str, Field(min_length=1)]
    motion: Literal[tuple(MOTIONS)]  # the registry's motions (testbed/tasks/motions.py)
    target: str | None = None
    targets: list[str] | dict[str, str] | None = None
    to: str | None = None
    into: str | None = None
    source: str | None = None
    behaviour: Literal["WB", "WO", "Po", "Tch", "Pu", "Gr", "Re", "Th"] | None = None
    gesture: Literal["Empty", "Grip", "GripTrans", "Spoon", "Hold"] | None = None
    says: str | None = None
    when: dict[str, Condition] = Field(default_factory=dict)
    then: dict[str, Condition] = Field(default_factory=dict)
    cue: CueSpec | None = None
    #: the robot arm can do this action for the human (a pick-and-place of its target): the
    #: intention agent proposes it when it is the suggestion, and a scenario step may say `robot:`
    assist: bool = False


# --------------------------------------------------------------------------- the intention model


@dataclass(config=_STRICT)
class FeatureSpec:
    """One state feature of the intention model (the IRL paper, section 3.2: object attributes
    from the object layer and the hand's status from the motion layer). `kind`:

    - `area`: where the prop `of` (default: the feature's name) is. `values` from `inside`,
      `outside` (the task's areas), `hand` (held), `home` (where it started) and the task's
      named places; `radius` is how near a place or home counts as there.
    - `content`: what the container `of` holds. `values` is a list of contents, or a mapping
      from a value to the contents it stands for (`liquid: [water, water_coffee]`).
    - `holds`: what the working hand holds: `free` or one of the props in `values`.
    - `stack`: the ordered stack (bottom to top) of the stackable props `of` (a list, or a
      mapping from the word used in state names to the prop), standing at the place `at`.
    """

    kind: Literal["area", "content", "holds", "stack"]
    of: str | list[str] | dict[str, str] | None = None
    values: list[str] | dict[str, list[str]] | None = None
    at: str | None = None
    radius: float = Field(0.06, gt=0.0, lt=1.0)


@dataclass(config=_STRICT)
class StateSpec:
    """An explicitly numbered (and named) state: the reachable state that `when` describes."""

    number: Annotated[int, Field(ge=1)]
    when: dict[str, Condition]
    name: str | None = None


@dataclass(config=_STRICT)
class ImperfectionSpec:
    """What the demonstrating human does now and then: at the first arrival at state `at` (its
    number, its name, or features), in a fraction `rate` of the trials that get there, the
    actions `do` before going on with the plan (a detour that ends with stop ends the trial)."""

    name: str
    at: int | str | dict[str, Condition]
    do: list[str]
    rate: Annotated[float, Field(ge=0.0, le=1.0)]


@dataclass(config=_STRICT)
class DemonstrationSpec:
    """One demonstrated task: its `plan` from the model's start (ending with stop), the
    `imperfections` of the demonstrating human, and its goal (default: the model's)."""

    name: Identifier
    plan: list[str]
    description: str = ""
    goal: dict[str, Condition] | None = None
    imperfections: list[ImperfectionSpec] = Field(default_factory=list)


@dataclass(config=_STRICT)
class PopulationSpec:
    """A population of humans (careful, hasty, forgetful): the imperfections, with their rates,
    that its members show on the plan of the demonstration the scene learns from, in place of
    that demonstration's own (`testbed evaluate --train-population A --test-population B`)."""

    name: Identifier
    description: str = ""
    imperfections: list[ImperfectionSpec] = Field(default_factory=list)


@dataclass(config=_STRICT)
class LearningSpec:
    """How the model learns from its demonstrations (section 3.2); unset values take the
    intention model's constants (`testbed/intent/constants.py`)."""

    gamma: float | None = Field(None, gt=0.0, lt=1.0)
    l1_penalty: float | None = Field(None, ge=0.0, alias="lambda")
    rule: Literal["last", "mode"] = "last"
    threshold: int | None = Field(None, ge=0)
    trials: int | None = Field(None, ge=1, le=100_000)
    sampling: Literal["exact", "bernoulli"] = "exact"
    seed: int = 0


@dataclass(config=_STRICT)
class ModelSpec:
    """The task's intention model: state features, the start, the goal, optional state
    numbering and the demonstrations it learns from. The actions are the task's own actions
    (their `when`, `then`, `says`, `gesture` and `cue`). A feature the `start` leaves out
    starts as the scene has it (a prop's area from where it stands, a container's content,
    a free hand, an empty stack). `learn_from` names the demonstration the live scene's
    model learns from (default: the first)."""

    features: dict[Identifier, FeatureSpec]
    goal: dict[str, Condition]
    demonstrations: list[DemonstrationSpec]
    start: dict[str, Condition] = Field(default_factory=dict)
    name: Identifier | None = None
    description: str = ""
    states: list[StateSpec] = Field(default_factory=list)
    learning: LearningSpec = Field(default_factory=LearningSpec)
    learn_from: str | None = None
    populations: list[PopulationSpec] = Field(default_factory=list)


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
    substances: dict[Identifier, SubstanceSpec] = Field(default_factory=dict)
    mixtures: list[MixtureSpec] = Field(default_factory=list)
    props: list[PropSpec] = Field(default_factory=list)
    actions: list[ActionSpec] = Field(default_factory=list)
    model: ModelSpec | None = None


@dataclass(frozen=True)
class TaskAction:
    """One concrete action of the vocabulary, e.g. `place blue` -> stack cube_blue on `stack`."""

    name: str
    motion: str
    target: str | None = None
    to: str | None = None
    into: str | None = None
    source: str | None = None
    behaviour: str | None = None
    gesture: str | None = None
    says: str | None = None
    when: dict[str, Any] = dataclasses.field(default_factory=dict, compare=False)
    then: dict[str, Any] = dataclasses.field(default_factory=dict, compare=False)
    cue: CueSpec | None = dataclasses.field(default=None, compare=False)
    assist: bool = False
    word: str | None = None  # what {target} stood for in the name
    where: str = dataclasses.field(default="", compare=False)  # the entry it came from, for messages


@dataclass(frozen=True)
class DeclaredModel:
    """A task file's `model:` section with where it came from: the file (for messages and for
    its demonstrations folder) and the actions that file declares (the model's actions)."""

    file: str
    spec: ModelSpec
    actions: tuple[TaskAction, ...]
    task_name: str
    files: tuple[str, ...] = ()  # the declaring file and every file it includes: what the model is made of

    @property
    def name(self) -> str:
        return self.spec.name or self.task_name

    @property
    def folder(self) -> Path:
        return Path(self.file).parent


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
    actions: dict[str, TaskAction]
    models: tuple[DeclaredModel, ...] = ()
    substances: Substances = dataclasses.field(default_factory=Substances)
    files: tuple[str, ...] = ()  # this task's file and every file it includes

    def prop(self, name: str) -> PropSpec:
        for p in self.props:
            if p.name == name:
                return p
        raise KeyError(name)

    @property
    def prop_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.props)
