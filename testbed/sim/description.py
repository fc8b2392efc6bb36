"""The scene as the viewer needs it: every body's visual geometry, once, as plain data.

Read from PyBullet's own visual shape data, so the viewer shows what the engine renders:
boxes, spheres, cylinders, capsules and meshes with their colours, each placed in its link's
URDF frame. Poses then go out each tick as the snapshot's link poses (`Body.all_link_poses`),
URDF link frames by name.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import pybullet as p

from testbed.sim.snapshot import Pose

if TYPE_CHECKING:  # pragma: no cover
    from testbed.sim.world import World

_KINDS = {p.GEOM_BOX: "box", p.GEOM_SPHERE: "sphere", p.GEOM_CYLINDER: "cylinder",
          p.GEOM_CAPSULE: "capsule", p.GEOM_MESH: "mesh"}


@dataclass(frozen=True)
class VisualShape:
    """One visual of a link. `size`: box (x, y, z) full extents; sphere (radius,);
    cylinder and capsule (radius, length) along the shape's z; mesh its (x, y, z) scale."""

    kind: str
    size: tuple[float, ...]
    rgba: tuple[float, float, float, float]
    local: Pose  # in the link's URDF frame
    mesh_file: str | None = None


@dataclass(frozen=True)
class LinkDescription:
    """A link with something to show. `parent` is its nearest ancestor link that also has
    something to show (None: the body's root), so a viewer can nest the links as the
    kinematic tree does and send a link's pose only when its own joint moved."""

    name: str
    visuals: tuple[VisualShape, ...]
    parent: str | None = None


@dataclass(frozen=True)
class BodyDescription:
    name: str
    links: tuple[LinkDescription, ...]  # only links that have something to show


@dataclass(frozen=True)
class SceneDescription:
    task: str
    bodies: tuple[BodyDescription, ...]

    def body(self, name: str) -> BodyDescription:
        return next(b for b in self.bodies if b.name == name)


def describe(world: World) -> SceneDescription:
    bodies = []
    for name, body in world.bodies.items():
        names = {index: link for link, index in body.links.items()}
        by_link: dict[int, list[VisualShape]] = {}
        for data in p.getVisualShapeData(body.uid, physicsClientId=body.client):
            kind = _KINDS.get(data[2])
            if kind is None:
                continue
            dims = data[3]
            size = {"box": tuple(dims), "sphere": (dims[0],), "cylinder": (dims[1], dims[0]),
                    "capsule": (dims[1], dims[0]), "mesh": tuple(dims)}[kind]
            mesh = data[4].decode() if kind == "mesh" else None
            shape = VisualShape(kind, tuple(float(v) for v in size), tuple(float(v) for v in data[7]),
                                Pose(tuple(data[5]), tuple(data[6])), mesh)
            by_link.setdefault(data[1], []).append(shape)
        parents = {j: p.getJointInfo(body.uid, j, physicsClientId=body.client)[16]
                    for j in body.links.values() if j >= 0}

        def shown_ancestor(index: int) -> str | None:
            while index >= 0:
                index = parents[index]
                if index in by_link:
                    return names[index]
            return None

        # sorted by link index: PyBullet numbers a parent before its children
        links = tuple(LinkDescription(names[i], tuple(v), shown_ancestor(i)) for i, v in sorted(by_link.items()))
        bodies.append(BodyDescription(name, links))
    return SceneDescription(world.task.name, tuple(bodies))
