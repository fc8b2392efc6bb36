"""What is in the cup, decided by where the pot's spout and the spoon's bowl really are.

No particles: each physics step checks geometry. Water flows while the pot is tilted past
POUR_TILT with its spout over a container's mouth; after POUR_TIME of flow the container holds
water. The spoon picks up powder when its bowl dips below a powder source's rim, and drops it
when the loaded bowl is turned over above a container's mouth. The content shows from above
as the colour of the cup's `content` disc (the IRL paper's Fig. 7 cup attributes).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from testbed.sim.bodies import Body
from testbed.sim.poses import rotation, tilt

POUR_TILT = np.radians(50.0)
POUR_TIME = 0.4  # seconds of flow that fill the cup
SPOUT_HEIGHT = (0.0, 0.15)  # spout above the rim, metres
DUMP_TILT = np.radians(80.0)  # the bowl turned past this lets the powder fall
SPOON_ABOVE = (0.0, 0.12)

#: Colour of the content disc, seen from above.
CONTENT_COLOURS = {
    "water": (0.55, 0.76, 0.96, 1.0),
    "coffee_powder": (0.28, 0.16, 0.08, 1.0),
    "water_coffee": (0.55, 0.32, 0.16, 1.0),
}
POWDER_COLOUR = (0.28, 0.16, 0.08, 1.0)


def add(content: str, what: str) -> str:
    """The content after adding `what` ('water' or 'coffee_powder')."""
    if content in (what, "water_coffee"):
        return content
    if content == "empty":
        return what
    return "water_coffee"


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
    containers: dict[str, Container]
    pourers: dict[str, Body]  # props that pour water (a `spout` link)
    powder_sources: dict[str, tuple[Body, float]]  # props with powder, and their mouth radius
    spoons: dict[str, Body]  # props with a `bowl` link
    loaded: dict[str, bool] = field(default_factory=dict)
    events: list[tuple[str, str, str]] = field(default_factory=list)  # (container, added, now)

    def __post_init__(self) -> None:
        for name, c in self.containers.items():
            self._show(c)
        for name in self.spoons:
            self.loaded.setdefault(name, False)

    def contents(self) -> dict[str, str]:
        return {name: c.content for name, c in self.containers.items()}

    def step(self, dt: float, held: set[str]) -> None:
        """One physics step of pouring and spooning; only held tools act."""
        for name in held & set(self.pourers):
            self._pour(self.pourers[name], dt)
        for name in held & set(self.spoons):
            self._spoon(name, self.spoons[name])

    def _over(self, point: np.ndarray, container: Container, band: tuple[float, float]) -> bool:
        mouth = container.mouth()
        dxy = np.linalg.norm(point[:2] - mouth[:2])
        dz = point[2] - mouth[2]
        return dxy < container.mouth_radius and band[0] <= dz <= band[1]

    def _pour(self, pot: Body, dt: float) -> None:
        if tilt(pot.pose().orientation) < POUR_TILT:
            return
        spout = np.array(pot.link_pose("spout").position)
        for c in self.containers.values():
            if self._over(spout, c, SPOUT_HEIGHT):
                c.flow_time += dt
                if c.flow_time >= POUR_TIME and c.content != add(c.content, "water"):
                    c.content = add(c.content, "water")
                    self._show(c)
                    self.events.append((c.body.name, "water", pot.name))

    def _spoon(self, name: str, spoon: Body) -> None:
        bowl_pose = spoon.link_pose("bowl")
        bowl = np.array(bowl_pose.position)
        if not self.loaded[name]:
            for source, radius in self.powder_sources.values():
                mouth = np.array(source.link_pose("opening").position)
                if np.linalg.norm(bowl[:2] - mouth[:2]) < radius - 0.01 and bowl[2] < mouth[2] - 0.015:
                    self._load(name, spoon, True)
                    return
            return
        turned = rotation(bowl_pose.orientation)[2, 2] < np.cos(DUMP_TILT)
        if not turned:
            return
        for c in self.containers.values():
            if self._over(bowl, c, SPOON_ABOVE):
                c.content = add(c.content, "coffee_powder")
                self._show(c)
                self.events.append((c.body.name, "coffee_powder", name))
                self._load(name, spoon, False)
                return

    def _load(self, name: str, spoon: Body, loaded: bool) -> None:
        self.loaded[name] = loaded
        spoon.set_link_colour("load", POWDER_COLOUR if loaded else _steel(spoon))

    def _show(self, c: Container) -> None:
        c.body.set_link_colour("content", CONTENT_COLOURS.get(c.content, c.empty_colour))


def _steel(spoon: Body) -> tuple:
    return (0.62, 0.64, 0.68, 1.0)
