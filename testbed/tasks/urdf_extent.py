"""Where a model's collision geometry reaches, read from its URDF without a physics engine.

The task loader uses this to check, before any scene is built, that props stand on the table
and do not overlap. Every joint is taken at zero, so the extent is that of the model's rest pose.
"""

from __future__ import annotations

import functools
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class Extent:
    """Axis-aligned bounds of a model's collision geometry in its base frame."""

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]

    def footprint(self, x: float, y: float, yaw_deg: float) -> np.ndarray:
        """The four table-plane corners of the extent placed at (x, y), turned by yaw."""
        c, s = np.cos(np.radians(yaw_deg)), np.sin(np.radians(yaw_deg))
        corners = np.array([[self.lo[0], self.lo[1]], [self.hi[0], self.lo[1]],
                            [self.hi[0], self.hi[1]], [self.lo[0], self.hi[1]]])
        rot = np.array([[c, -s], [s, c]])
        return corners @ rot.T + np.array([x, y])


JOINT_TYPES = ("fixed", "revolute", "continuous", "prismatic", "floating", "planar", "spherical")


class UrdfError(ValueError):
    """The URDF cannot be read: not XML, no <robot>, or a mesh it names is missing."""


def _rpy_matrix(rpy: list[float]) -> np.ndarray:
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def _origin(elem: ET.Element | None) -> np.ndarray:
    t = np.eye(4)
    if elem is None:
        return t
    xyz = [float(v) for v in elem.get("xyz", "0 0 0").split()]
    rpy = [float(v) for v in elem.get("rpy", "0 0 0").split()]
    t[:3, :3] = _rpy_matrix(rpy)
    t[:3, 3] = xyz
    return t


def _box_corners(half: np.ndarray) -> np.ndarray:
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    return signs * half


def _geometry_points(geom: ET.Element, base_dir: Path) -> np.ndarray:
    child = next(iter(geom), None)
    if child is None:
        raise UrdfError("a <geometry> has no shape")
    if child.tag == "box":
        return _box_corners(np.array([float(v) for v in child.get("size").split()]) / 2)
    if child.tag == "sphere":
        r = float(child.get("radius"))
        return _box_corners(np.array([r, r, r]))
    if child.tag in ("cylinder", "capsule"):
        r, length = float(child.get("radius")), float(child.get("length"))
        half_z = length / 2 + (r if child.tag == "capsule" else 0.0)
        return _box_corners(np.array([r, r, half_z]))
    if child.tag == "mesh":
        import trimesh

        filename = child.get("filename", "")
        relative = filename.removeprefix("package://")
        path = next((d / relative for d in (base_dir, base_dir.parent) if (d / relative).is_file()),
                    base_dir / relative)
        if not path.is_file():
            raise UrdfError(f"mesh file {filename!r} not found")
        scale = np.array([float(v) for v in child.get("scale", "1 1 1").split()])
        bounds = trimesh.load(path, force="mesh").bounds * scale
        return np.array([[x, y, z] for x in bounds[:, 0] for y in bounds[:, 1] for z in bounds[:, 2]])
    raise UrdfError(f"unknown geometry <{child.tag}>")


@functools.lru_cache(maxsize=64)
def urdf_extent(path: str, base_link_only: bool = False) -> Extent:
    """Collision bounds of the URDF at `path` (joints at zero). Raises UrdfError."""
    file = Path(path)
    try:
        root = ET.parse(file).getroot()
    except (ET.ParseError, OSError) as err:
        raise UrdfError(f"not a readable URDF ({err})") from None
    if root.tag != "robot":
        raise UrdfError(f"root element is <{root.tag}>, expected <robot>")
    links = {link.get("name"): link for link in root.findall("link")}
    children: dict[str, list[tuple[str, np.ndarray]]] = {}
    child_names = set()
    for j in root.findall("joint"):
        if j.get("type") not in JOINT_TYPES:
            raise UrdfError(f"joint {j.get('name')!r} has type {j.get('type')!r}, expected one of "
                            f"{', '.join(JOINT_TYPES)}")
        if j.find("parent") is None or j.find("child") is None:
            raise UrdfError(f"joint {j.get('name')!r} needs a <parent> and a <child>")
        parent, child = j.find("parent").get("link"), j.find("child").get("link")
        for end in (parent, child):
            if end not in links:
                raise UrdfError(f"joint {j.get('name')!r} names link {end!r}, which is not defined")
        children.setdefault(parent, []).append((child, _origin(j.find("origin"))))
        child_names.add(child)
    roots = [name for name in links if name not in child_names]
    if len(roots) != 1:
        raise UrdfError(f"expected one root link, found {len(roots)}")
    points = []
    stack = [(roots[0], np.eye(4))]
    while stack:
        name, transform = stack.pop()
        for col in links[name].findall("collision"):
            local = _geometry_points(col.find("geometry"), file.parent)
            t = transform @ _origin(col.find("origin"))
            points.append(local @ t[:3, :3].T + t[:3, 3])
        if not base_link_only:
            for child, t in children.get(name, []):
                stack.append((child, transform @ t))
    if not points:
        return Extent((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    pts = np.vstack(points)
    return Extent(tuple(pts.min(axis=0)), tuple(pts.max(axis=0)))


@functools.lru_cache(maxsize=64)
def urdf_links(path: str) -> tuple[str, ...]:
    """The names of a URDF's links (what a container or a source must have). Raises UrdfError."""
    try:
        root = ET.parse(Path(path)).getroot()
    except (ET.ParseError, OSError) as err:
        raise UrdfError(f"not a readable URDF ({err})") from None
    return tuple(link.get("name") for link in root.findall("link"))
