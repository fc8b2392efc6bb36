"""The overhead camera: straight down over the workspace, RGB + depth + segmentation.

Rendered with PyBullet's TinyRenderer (software, no display or GPU needed). The camera keeps
its own rate (`CameraSpec.rate_hz`), independent of the 240 Hz physics: `due(t)` says when
the next frame is owed. The light can be changed between frames (brighter, dimmer, tinted)
for perception tests under lighting change.

Rendering only what changes: TinyRenderer's cost is its triangles and the pixels each one
covers, and the floor and the table, never moving, covered every pixel of every frame
(two fifths of an overhead frame's time, README, Speed). The static bodies live, for the
camera, in a second PyBullet client of their own (`StaticScene`: the same models at the same
poses, so the same ids); the world's copies are invisible to TinyRenderer (physics is
unchanged). Each frame renders the moving bodies in the world and takes, pixel by pixel,
whichever of the two is nearer, as the depth test of one render would; the static image is
kept while the view and light stay. A close-up window renders only the moving bodies whose
bounds reach into its view, and cuts its static layer out of the whole sensor's (a window is
a whole-pixel region of the sensor: the cut-out is pixel for pixel the window's own render).
No shadows (a body's shadow on the table would need both). tests/test_camera.py compares both
with one render of everything.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
import pybullet as p

from testbed.contract.camera import CameraFrame, CameraIntrinsics
from testbed.tasks.spec import CameraSpec


@dataclass(frozen=True)
class Light:
    """The scene's light as the camera sees it.

    `direction`, `ambient`, `diffuse` and `specular` are TinyRenderer's shading
    terms (brighter, dimmer, from another side). `tint` is the illuminant's colour: it
    multiplies every channel of the image, direct and ambient light alike, as a coloured
    lamp does (TinyRenderer's own light colour tints only the diffuse term, which no lamp does).
    """

    direction: tuple[float, float, float] = (0.4, -0.3, 1.0)
    ambient: float = 0.55
    diffuse: float = 0.5
    specular: float = 0.05
    tint: tuple[float, float, float] = (1.0, 1.0, 1.0)


class OverheadCamera:
    def __init__(self, client: int, spec: CameraSpec, table_height: float, body_ids: dict[str, int],
                 static_client: int | None = None, aabbs: Callable[[], dict[int, tuple]] | None = None):
        """`static_client`: the PyBullet client holding the static bodies for the camera
        (None: everything is rendered from `client`); `aabbs()`: the moving bodies' world
        bounds by id (for culling a close-up)."""
        self.client = client
        self.spec = spec
        self.table_height = table_height
        self.body_ids = dict(body_ids)
        self.light = Light()
        self.static_client = static_client
        self.aabbs = aabbs
        self._layers: dict[tuple, tuple] = {}  # static layers by (size, projection, view, light)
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
        return self._render(now, self.spec.width, self.spec.height, self.projection, self.intrinsics)

    def render_window(self, now: float, centre: tuple[float, float], size: tuple[int, int],
                      sensor: tuple[int, int]) -> CameraFrame:
        """A region of interest read out of a virtual high-resolution sensor: the `size`
        (w, h) pixel window around `centre` (column, row in sensor pixels) of an overhead
        sensor of `sensor` (w, h) pixels with the same optics. Rendered through an off-axis
        frustum, so it costs a window's pixels, not the whole sensor's."""
        sw, sh = sensor
        w, h = size
        u0 = int(round(min(max(centre[0] - w / 2, 0), sw - w)))
        v0 = int(round(min(max(centre[1] - h / 2, 0), sh - h)))
        near, far = self.spec.near, self.spec.far
        top = near * np.tan(np.radians(self.spec.fov) / 2)
        right = top * sw / sh
        x = lambda u: -right + 2 * right * u / sw
        y = lambda v: top - 2 * top * v / sh
        projection = p.computeProjectionMatrix(x(u0), x(u0 + w), y(v0 + h), y(v0), near, far,
                                               physicsClientId=self.client)
        intrinsics = CameraIntrinsics(w, h, self.spec.fov, near, far, tuple(self.view), tuple(projection),
                                      window=(u0, v0, sw, sh))
        whole = p.computeProjectionMatrix(x(0), x(sw), y(sh), y(0), near, far, physicsClientId=self.client)
        crop = (slice(v0, v0 + h), slice(u0, u0 + w))
        return self._render(now, w, h, projection, intrinsics, window=(sw, sh, whole, crop))

    def _render(self, now: float, width: int, height: int, projection, intrinsics, window=None) -> CameraFrame:
        """`window`: None for the whole view; for a close-up (sensor w, h, the whole sensor's
        projection, the window's rows and columns in it), whose static layer is cut out of the
        whole sensor's, rendered once per view and light (a window is a whole-pixel region of
        the sensor, so the cut-out is the window's own render of those bodies)."""
        spec, light = self.spec, self.light
        culled = self._outside(projection) if window is not None else ()
        rgba, zbuf, seg = self._draw(self.client, width, height, projection, culled)
        if self.static_client is not None:
            if window is None:
                s_rgba, s_zbuf, s_seg = self._static_layer(width, height, projection)
            else:
                sw, sh, whole, crop = window
                s_rgba, s_zbuf, s_seg = (a[crop] for a in self._static_layer(sw, sh, whole))
            behind = (seg < 0) | (s_zbuf < zbuf)
            rgba = np.where(behind[:, :, None], s_rgba, rgba)
            zbuf, seg = np.where(behind, s_zbuf, zbuf), np.where(behind, s_seg, seg)
        rgb = rgba[:, :, :3].copy()
        if light.tint != (1.0, 1.0, 1.0):
            rgb = np.clip(rgb * np.asarray(light.tint, np.float32), 0, 255).astype(np.uint8)
        depth = (spec.far * spec.near / (spec.far - (spec.far - spec.near) * zbuf)).astype(np.float32)
        return CameraFrame(now, rgb, depth, seg, intrinsics, self.body_ids)

    def _static_layer(self, width: int, height: int, projection):
        """The static bodies' image at this size and projection, kept per view and light."""
        key = (width, height, tuple(projection), tuple(self.view), self.light)
        layer = self._layers.get(key)
        if layer is None:
            if len(self._layers) >= 4:  # a resize or a new light: drop the oldest
                self._layers.pop(next(iter(self._layers)))
            layer = self._layers[key] = self._draw(self.static_client, width, height, projection)
        return layer

    def _draw(self, client: int, width: int, height: int, projection, hidden: tuple[int, ...] = ()):
        """One TinyRenderer image of `client` with `hidden` bodies left out (made transparent
        for it: a body whose links each have one colour): (rgba, z-buffer, segmentation)."""
        light = self.light
        restore = _hide(hidden, client)
        try:
            width, height, rgba, zbuf, seg = p.getCameraImage(
                width, height, self.view, projection,
                lightDirection=list(light.direction), lightColor=[1.0, 1.0, 1.0],
                lightAmbientCoeff=light.ambient, lightDiffuseCoeff=light.diffuse,
                lightSpecularCoeff=light.specular, shadow=0,
                renderer=p.ER_TINY_RENDERER, physicsClientId=client)
        finally:
            _show(restore, client)
        return (np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4),
                np.asarray(zbuf, dtype=np.float32).reshape(height, width),
                np.asarray(seg, dtype=np.int32).reshape(height, width))

    def _outside(self, projection) -> tuple[int, ...]:
        """Moving bodies whose bounds lie wholly outside the view of `projection` (`_hide`
        leaves out those whose links each have a single colour)."""
        if self.aabbs is None:
            return ()
        clip = np.asarray(projection, float).reshape(4, 4).T @ np.asarray(self.view, float).reshape(4, 4).T
        out = []
        for uid, (lo, hi) in self.aabbs().items():
            corners = np.array([[x, y, z, 1.0] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
            c = corners @ clip.T
            if np.any(c[:, 3] <= 0):
                continue  # reaches behind the camera: keep it
            ndc = c[:, :2] / c[:, 3:4]
            if ((ndc[:, 0] < -1).all() or (ndc[:, 0] > 1).all() or (ndc[:, 1] < -1).all()
                    or (ndc[:, 1] > 1).all()):
                out.append(uid)
        return tuple(out)

    def parameters(self) -> dict:
        """The camera's parameters as plain data (for --json and for perception)."""
        s = self.spec
        return {"width": s.width, "height": s.height, "fov_deg": s.fov, "target": list(s.target),
                "distance": s.distance, "near": s.near, "far": s.far, "rate_hz": s.rate_hz,
                "focal_px": self.intrinsics.focal_px,
                "metres_per_pixel_at_table": s.distance / self.intrinsics.focal_px}


def _hide(uids: tuple[int, ...], client: int) -> list[tuple[int, int, tuple]]:
    """Make bodies transparent, link by link (TinyRenderer leaves such shapes out); what to
    put back. A body with a link of several colours is kept (PyBullet recolours a link's
    shapes all at once, so it could not be put back as it was)."""
    restore = []
    for uid in uids:
        links: dict[int, tuple] = {}
        shapes = p.getVisualShapeData(uid, physicsClientId=client)
        if any(links.setdefault(shape[1], shape[7]) != shape[7] for shape in shapes):
            continue
        for link, rgba in links.items():
            restore.append((uid, link, rgba))
            p.changeVisualShape(uid, link, rgbaColor=[1, 1, 1, 0], physicsClientId=client)
    return restore


def _show(restore: list[tuple[int, int, tuple]], client: int) -> None:
    for uid, link, rgba in restore:
        p.changeVisualShape(uid, link, rgbaColor=list(rgba), physicsClientId=client)
