"""The overhead camera: straight down over the workspace, RGB + depth + segmentation.

Rendered with PyBullet's TinyRenderer (software, no display or GPU needed). The camera keeps
its own rate (`CameraSpec.rate_hz`), independent of the 240 Hz physics: `due(t)` says when
the next frame is owed. The light can be changed between frames (brighter, dimmer, tinted)
for perception tests under lighting change.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pybullet as p

from testbed.sim.snapshot import CameraFrame, CameraIntrinsics
from testbed.tasks.spec import CameraSpec


@dataclass(frozen=True)
class Light:
    """TinyRenderer lighting: direction towards the light, colour, and the shading terms."""

    direction: tuple[float, float, float] = (0.4, -0.3, 1.0)
    colour: tuple[float, float, float] = (1.0, 1.0, 1.0)
    ambient: float = 0.55
    diffuse: float = 0.5
    specular: float = 0.05
    shadow: bool = False


class OverheadCamera:
    def __init__(self, client: int, spec: CameraSpec, table_height: float, body_ids: dict[str, int]):
        self.client = client
        self.spec = spec
        self.table_height = table_height
        self.body_ids = dict(body_ids)
        self.light = Light()
        self._next_due = 0.0
        self._set_matrices(spec)

    def _set_matrices(self, spec: CameraSpec) -> None:
        tx, ty = spec.target
        eye = [tx, ty, self.table_height + spec.distance]
        target = [tx, ty, self.table_height]
        self.view = p.computeViewMatrix(eye, target, [0, 1, 0], physicsClientId=self.client)
        self.projection = p.computeProjectionMatrixFOV(spec.fov, spec.width / spec.height, spec.near,
                                                       spec.far, physicsClientId=self.client)
        self.intrinsics = CameraIntrinsics(spec.width, spec.height, spec.fov, spec.near, spec.far,
                                           tuple(self.view), tuple(self.projection))

    def resize(self, width: int, height: int) -> None:
        self.spec = replace(self.spec, width=width, height=height)
        self._set_matrices(self.spec)

    # ------------------------------------------------------------------ rate

    @property
    def period(self) -> float:
        return 1.0 / self.spec.rate_hz

    def due(self, now: float) -> bool:
        """True when a frame is owed at simulated time `now` (then the next is scheduled)."""
        if now + 1e-9 < self._next_due:
            return False
        self._next_due = max(self._next_due + self.period, now)
        return True

    # ------------------------------------------------------------------ rendering

    def render(self, now: float = 0.0) -> CameraFrame:
        spec, light = self.spec, self.light
        width, height, rgba, zbuf, seg = p.getCameraImage(
            spec.width, spec.height, self.view, self.projection,
            lightDirection=list(light.direction), lightColor=list(light.colour),
            lightAmbientCoeff=light.ambient, lightDiffuseCoeff=light.diffuse,
            lightSpecularCoeff=light.specular, shadow=int(light.shadow),
            renderer=p.ER_TINY_RENDERER, physicsClientId=self.client)
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3].copy()
        z = np.asarray(zbuf, dtype=np.float32).reshape(height, width)
        depth = (spec.far * spec.near / (spec.far - (spec.far - spec.near) * z)).astype(np.float32)
        segmentation = np.asarray(seg, dtype=np.int32).reshape(height, width)
        return CameraFrame(now, rgb, depth, segmentation, self.intrinsics, self.body_ids)

    def parameters(self) -> dict:
        """The camera's parameters as plain data (for --json and for perception)."""
        s = self.spec
        return {"width": s.width, "height": s.height, "fov_deg": s.fov, "target": list(s.target),
                "distance": s.distance, "near": s.near, "far": s.far, "rate_hz": s.rate_hz,
                "focal_px": self.intrinsics.focal_px,
                "metres_per_pixel_at_table": s.distance / self.intrinsics.focal_px}
