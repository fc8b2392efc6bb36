"""What is in each container, decided by where the pourers' spouts and the spoons' bowls really are.

No particles: each physics step checks geometry. A liquid flows while its source (a prop that
supplies a liquid and has a `spout` link) is tilted past POUR_TILT with its spout over a
container's mouth; after POUR_TIME of flow the container holds it. A spoon (a prop with a
`bowl` link) picks up a solid when its bowl dips below the rim of a prop that supplies one, and
drops it when the loaded bowl is turned over above a container's mouth. What two contents give
together is the task's `mixtures:` table (`testbed/tasks/substances.py`). A content shows from
above as the colour of the container's `content` disc, in the colour the task declares for it
(the IRL paper's Fig. 7 cup attributes); a loaded spoon's bowl shows its load the same way.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from testbed.sim.bodies import Body
from testbed.sim.poses import rotation, tilt
from testbed.tasks.substances import EMPTY, Substances

POUR_TILT = np.radians(50.0)
POUR_TIME = 0.4  # seconds of flow that fill the cup
SPOUT_HEIGHT = (0.0, 0.15)  # spout above the rim, metres
DUMP_TILT = np.radians(80.0)  # the bowl turned past this lets the powder fall
SPOON_ABOVE = (0.0, 0.12)
#: The colour of an empty spoon's bowl (its steel).
STEEL = (0.62, 0.64, 0.68, 1.0)


@dataclass
class Container:
    body: Body
    content: str
    mouth_radius: float
    empty_colour: tuple
    flow_time: float = 0.0

    def mouth(self) -> np.ndarray:
        return np.array(self.body.link_pose("opening").position)


@dataclass
class ContainerPhysics:
    """Pouring and spooning among the task's props: `pourers` give the liquid they supply from
    a `spout`, `sources` the solid they supply to a spoon dipped under their `opening`."""

    substances: Substances
    containers: dict[str, Container]
    pourers: dict[str, tuple[Body, str]]  # prop -> (body, the liquid it pours)
    sources: dict[str, tuple[Body, float, str]]  # prop -> (body, mouth radius, the solid it gives)
    spoons: dict[str, Body]  # props with a `bowl` link
    loaded: dict[str, str | None] = field(default_factory=dict)  # spoon -> the solid it carries
    events: list[tuple[str, str, str]] = field(default_factory=list)  # (container, added, from)
    _unmixed: set[tuple[str, str, str]] = field(default_factory=set, repr=False)

    def __post_init__(self) -> None:
        for c in self.containers.values():
            self._show(c)
        for name in self.spoons:
            self.loaded.setdefault(name, None)

    def contents(self) -> dict[str, str]:
        return {name: c.content for name, c in self.containers.items()}

    def show(self, container: str, content: str) -> None:
        """Paint a container as holding `content` (set-up: the camera is shown each content)."""
        c = self.containers[container]
        c.content = content
        self._show(c)

    def step(self, dt: float, held: set[str]) -> None:
        """One physics step of pouring and spooning; only held tools act."""
        for name in held & set(self.pourers):
            self._pour(*self.pourers[name], dt)
        for name in held & set(self.spoons):
            self._spoon(name, self.spoons[name])

    def _over(self, point: np.ndarray, container: Container, band: tuple[float, float]) -> bool:
        mouth = container.mouth()
        dxy = np.linalg.norm(point[:2] - mouth[:2])
        dz = point[2] - mouth[2]
        return dxy < container.mouth_radius and band[0] <= dz <= band[1]

    def _add(self, c: Container, what: str, source: str) -> None:
        """`what` goes into `c`: its content becomes what the task's mixtures say (where they
        say nothing, it keeps its content, and the event says so)."""
        after = self.substances.mix(c.content, what)
        if after is None:
            self.events.append((c.body.name, what, f"{source} (the task declares no mixture of {c.content} and "
                                f"{what}: it still holds {c.content})"))
            return
        c.content = after
        self._show(c)
        self.events.append((c.body.name, what, source))

    def _pour(self, pot: Body, liquid: str, dt: float) -> None:
        if tilt(pot.pose().orientation) < POUR_TILT:
            return
        spout = np.array(pot.link_pose("spout").position)
        for c in self.containers.values():
            if self._over(spout, c, SPOUT_HEIGHT):
                c.flow_time += dt
                if c.flow_time >= POUR_TIME and c.content != self.substances.mix(c.content, liquid) \
                        and (c.body.name, c.content, liquid) not in self._unmixed:
                    if self.substances.mix(c.content, liquid) is None:
                        self._unmixed.add((c.body.name, c.content, liquid))  # said once, not every step
                    self._add(c, liquid, pot.name)

    def _spoon(self, name: str, spoon: Body) -> None:
        bowl_pose = spoon.link_pose("bowl")
        bowl = np.array(bowl_pose.position)
        load = self.loaded[name]
        if load is None:
            for source, radius, solid in self.sources.values():
                mouth = np.array(source.link_pose("opening").position)
                if np.linalg.norm(bowl[:2] - mouth[:2]) < radius - 0.01 and bowl[2] < mouth[2] - 0.015:
                    self._load(name, spoon, solid)
                    return
            return
        turned = rotation(bowl_pose.orientation)[2, 2] < np.cos(DUMP_TILT)
        if not turned:
            return
        for c in self.containers.values():
            if self._over(bowl, c, SPOON_ABOVE):
                self._add(c, load, name)
                self._load(name, spoon, None)
                return

    def _load(self, name: str, spoon: Body, solid: str | None) -> None:
        self.loaded[name] = solid
        spoon.set_link_colour("load", STEEL if solid is None else self.substances.colour(solid))

    def _show(self, c: Container) -> None:
        colour = self.substances.colour(c.content) if c.content != EMPTY else None
        c.body.set_link_colour("content", colour or c.empty_colour)
