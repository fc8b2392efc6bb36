"""What the world hands out each tick: poses, camera frames and the ground-truth task state.

Plain dataclasses of numbers and names, so the layers above (models, viewer, scoring) never
touch the physics client. Quaternions are (x, y, z, w), PyBullet's order.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Pose:
    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]  # x, y, z, w

    def distance(self, other: Pose) -> float:
        return float(np.linalg.norm(np.subtract(self.position, other.position)))


@dataclass(frozen=True)
class BodyState:
    """A body's base pose and the world pose of each of its links, by link name."""

    name: str
    pose: Pose
    links: dict[str, Pose]


@dataclass(frozen=True)
class TaskState:
    """Ground truth for scoring and tests, never for the models (DESIGN.md).

    `areas`: each prop's area ('inside', 'outside', 'held', 'off_table' or 'none');
    `held`: what each hand holds; `contents`: each container's content; `stack`: the stackable
    props standing in a tower in the inside area, bottom to top; `gestures`: each hand's
    current gesture and `motions`: its motion-level action (the IRL paper's Table 4).
    """

    areas: dict[str, str]
    held: dict[str, str | None]
    contents: dict[str, str]
    stack: tuple[str, ...]
    gestures: dict[str, str]
    motions: dict[str, str]
    spoon_loaded: bool = False

    @property
    def off_table(self) -> tuple[str, ...]:
        return tuple(name for name, area in self.areas.items() if area == "off_table")


@dataclass(frozen=True)
class Snapshot:
    step: int
    time: float
    bodies: dict[str, BodyState]
    task: TaskState


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole model of the overhead camera, enough to project points without PyBullet."""

    width: int
    height: int
    fov_deg: float  # vertical
    near: float
    far: float
    view: tuple[float, ...]  # 4x4 view matrix, column-major as OpenGL / PyBullet give it
    projection: tuple[float, ...]  # 4x4 projection matrix, column-major
    window: tuple[int, int, int, int] | None = None  # (col, row, sensor w, sensor h) of a window readout

    def project(self, points: np.ndarray) -> np.ndarray:
        """World points (N x 3) to pixel coordinates (N x 2: column, row) in the image."""
        pts = np.atleast_2d(np.asarray(points, dtype=float))
        homo = np.hstack([pts, np.ones((len(pts), 1))])
        view = np.asarray(self.view).reshape(4, 4).T
        proj = np.asarray(self.projection).reshape(4, 4).T
        clip = homo @ (proj @ view).T
        ndc = clip[:, :3] / clip[:, 3:4]
        col = (ndc[:, 0] + 1) / 2 * self.width
        row = (1 - ndc[:, 1]) / 2 * self.height
        return np.stack([col, row], axis=1)

    @property
    def focal_px(self) -> float:
        """Focal length in pixels (from the projection matrix: right for windows too)."""
        return float(self.projection[5]) * self.height / 2

    def unproject(self, cols, rows, depth) -> np.ndarray:
        """Pixels (column, row) with metric depth (distance from the camera plane, as in
        `CameraFrame.depth`) back to world points (N x 3)."""
        cols, rows, depth = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (cols, rows, depth))
        n, f = self.near, self.far
        ndc_z = (f + n - 2 * f * n / depth) / (f - n)
        ndc = np.stack([2 * cols / self.width - 1, 1 - 2 * rows / self.height, ndc_z, np.ones_like(depth)], axis=1)
        view = np.asarray(self.view).reshape(4, 4).T
        proj = np.asarray(self.projection).reshape(4, 4).T
        world = ndc @ np.linalg.inv(proj @ view).T
        return world[:, :3] / world[:, 3:4]


@dataclass(frozen=True)
class CameraFrame:
    """One overhead frame: RGB (H x W x 3 uint8), metric depth (H x W float32, metres from
    the camera plane) and segmentation (H x W int32 body uid, -1 for background)."""

    time: float
    rgb: np.ndarray
    depth: np.ndarray
    segmentation: np.ndarray
    intrinsics: CameraIntrinsics
    body_ids: dict[str, int] = field(default_factory=dict)

    def visible_pixels(self) -> dict[str, int]:
        """Each body's pixel count in the segmentation buffer."""
        counts = np.bincount(self.segmentation[self.segmentation >= 0].ravel())
        return {name: int(counts[uid]) if uid < len(counts) else 0 for name, uid in self.body_ids.items()}
