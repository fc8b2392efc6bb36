"""What a real camera does wrong, applied to rendered frames before perception sees them.

Perception noise at the reading level (`intent/reading_noise.py`) swaps a frame's whole
reading; a real camera fails otherwise. These faults act on the images, so what is tested is
perception itself: the skin model and its grey-world gains, the gesture CNNs, the object
layer's colour clusters and depth. Each fault has a level from 0 (none: the frame is returned
unchanged, the very array) to 1 (severe); 0.5 is the *moderate* level the issue's goals name.

    light      the lamp's intensity and colour temperature, for the whole run: intensity
               x (1 +- 0.5 level), and a warm (red up, blue down) or cold (the reverse) cast of
               up to +-30 % at level 1 (which of the four is drawn from the seed)
    camera     the camera knocked once per run, by up to 5 mm x level across the table and
               1 degree x level about its axis (a tilt's effect on an overhead image is the same
               shift), and shaking frame to frame (1 mm x level and 0.1 degree x level, s.d.);
               the intrinsics perception was given stay the old ones, as after a real knock
    sensor     Gaussian read noise (s.d. 12 grey levels x level), lens blur (s.d. 1.5 px x level)
               and JPEG compression (quality 95 - 70 level), in that order
    occlusion  the arm (grey) or a second hand (skin-toned) passing between the camera and the
               props, 30 cm above the table (depth sees it too): one pass in every 4 s,
               in view for 1.8 s x level (45 % of the time at level 1); the arm reaches in
               from the edge to the middle and back, the hand sweeps across
    frames     dropped frames (perception gets nothing, p = 0.3 level) and late ones (it gets
               the last frame again, stamped now, p = 0.3 level)

Every draw comes from the run's seed and the fault's own stream: the same seed and levels
give the same frames, and adding a fault does not change another's draws. `ImageFaults`
holds a run's faults; `parse_faults("light=0.5")` reads the command line's form.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from testbed.errors import BadInput, Problem
from testbed.perception.images import apply_gains, jpeg

FAULTS = ("light", "camera", "sensor", "occlusion", "frames")
"""The kinds of fault, in the order they are applied to a frame."""

MODERATE = 0.5
"""The level the robustness goals are set at."""

# light
INTENSITY_SPAN = 0.5  # x (1 +- this x level)
CAST_SPAN = 0.3  # warm or cold: red and blue gains 1 +- this x level
# camera
KNOCK_METRES = 0.005
KNOCK_DEGREES = 1.0
SHAKE_METRES = 0.001
SHAKE_DEGREES = 0.1
# sensor
NOISE_SD = 12.0
BLUR_SD_PX = 1.5
JPEG_BEST, JPEG_SPAN = 95, 70
# occlusion
PASS_PERIOD_S = 4.0
PASS_SECONDS = 1.8  # x level: how long one pass is in view
OCCLUDER_HEIGHT = 0.30  # metres above the table
ARM_WIDTH, HAND_SIZE = 0.08, (0.09, 0.19)  # metres
ARM_RGB = (196, 198, 204)
SKIN_RGB = (222, 168, 135)  # the simulated human's skin (urdf/hand_*.urdf, 0.87 0.66 0.53)
# frames
DROP_SPAN = 0.3
LATE_SPAN = 0.3


def parse_faults(specs: list[str] | tuple[str, ...] | str | None) -> dict[str, float]:
    """`light=0.5`, or several (`light=0.5,sensor=0.2`, or a list of such): each fault's
    level. BadInput naming `--fault` for an unknown fault or a level outside [0, 1]."""
    if not specs:
        return {}
    parts = [p.strip() for s in ([specs] if isinstance(specs, str) else specs) for p in s.split(",") if p.strip()]
    levels: dict[str, float] = {}
    for part in parts:
        name, eq, value = part.partition("=")
        name = name.strip()
        if name not in FAULTS:
            raise BadInput("--fault", Problem("", f"one of {', '.join(FAULTS)} with a level, like light=0.5",
                                              repr(part)))
        try:
            level = float(value) if eq else math.nan
        except ValueError:
            level = math.nan
        if not 0.0 <= level <= 1.0:
            raise BadInput("--fault", Problem(name, "a level in [0, 1], like light=0.5", repr(part)))
        levels[name] = level
    return levels


def fault_label(levels: dict[str, float]) -> str:
    """The faults as one short string, `light=0.5+sensor=0.2` ('' for none), in FAULTS order."""
    return "+".join(f"{n}={levels[n]:g}" for n in FAULTS if levels.get(n, 0.0) > 0)


def parse_label(label: str) -> dict[str, float]:
    return parse_faults(label.split("+")) if label else {}


@dataclass
class ImageFaults:
    """A run's faults at their levels, seeded. `overview(frame)` gives the frame perception
    sees (None: it was dropped), `close_up(rgb, mpp)` the hand's close-up from the same camera."""

    levels: dict[str, float]
    seed: int = 0
    _rngs: dict[str, np.random.Generator] = field(init=False, repr=False)
    _light: np.ndarray | None = field(init=False, default=None, repr=False)
    _knock: tuple[float, float, float] = field(init=False, default=(0.0, 0.0, 0.0), repr=False)
    _shake: tuple[float, float, float] = field(init=False, default=(0.0, 0.0, 0.0), repr=False)
    _last: object = field(init=False, default=None, repr=False)
    _last_close_up: np.ndarray | None = field(init=False, default=None, repr=False)
    _late: bool = field(init=False, default=False, repr=False)
    dropped: int = 0
    late: int = 0

    def __post_init__(self) -> None:
        bad = [n for n in self.levels if n not in FAULTS]
        if bad:
            raise ValueError(f"unknown fault {bad[0]!r}: one of {FAULTS}")
        self.levels = {n: float(self.levels[n]) for n in FAULTS if self.levels.get(n, 0.0) > 0}
        self._rngs = {n: np.random.default_rng([self.seed, i]) for i, n in enumerate(FAULTS)}
        if "light" in self.levels:
            self._light = light_gains(self.levels["light"], self._rngs["light"])
        if "camera" in self.levels:
            level, rng = self.levels["camera"], self._rngs["camera"]
            angle = rng.uniform(0, 2 * math.pi)
            shift = KNOCK_METRES * level * rng.uniform(0.5, 1.0)
            self._knock = (shift * math.cos(angle), shift * math.sin(angle),
                           KNOCK_DEGREES * level * rng.choice((-1.0, 1.0)) * rng.uniform(0.5, 1.0))

    @property
    def active(self) -> bool:
        return bool(self.levels)

    @property
    def lamp(self) -> np.ndarray | None:
        """The light fault's per-channel gains for this run (`light_gains`), drawn once from
        the seed; None without a light fault."""
        return None if self._light is None else self._light.copy()

    def label(self) -> str:
        return fault_label(self.levels)

    # ------------------------------------------------------------------ frames

    def overview(self, frame):
        """The overhead frame as the faulty camera delivers it: a `CameraFrame` (a new one
        where anything changed), or None for a dropped frame."""
        if not self.levels:
            return frame
        self._late = False
        if "frames" in self.levels:
            level, rng = self.levels["frames"], self._rngs["frames"]
            u = rng.random()
            if u < DROP_SPAN * level:
                self.dropped += 1
                return None
            if u < (DROP_SPAN + LATE_SPAN) * level and self._last is not None:
                self.late += 1
                self._late = True
                return dataclasses.replace(self._last, time=frame.time)
        rgb, depth, seg = frame.rgb, frame.depth, frame.segmentation
        if "light" in self.levels:
            rgb = apply_gains(rgb, self._light)
        mpp = metres_per_pixel(frame) if "camera" in self.levels or "occlusion" in self.levels else None
        if "camera" in self.levels:
            level, rng = self.levels["camera"], self._rngs["camera"]
            self._shake = (rng.normal(0, SHAKE_METRES * level), rng.normal(0, SHAKE_METRES * level),
                           rng.normal(0, SHAKE_DEGREES * level))
            rgb, depth, seg = warp(self._pose(), mpp, rgb, depth, seg)
        if "occlusion" in self.levels:
            rgb, depth = occlude(rgb, depth, frame.time, self.levels["occlusion"], self.seed, mpp)
        if "sensor" in self.levels:
            rgb = degrade(rgb, self.levels["sensor"], self._rngs["sensor"])
        out = dataclasses.replace(frame, rgb=rgb, depth=depth, segmentation=seg)
        self._last = out
        return out

    def close_up(self, rgb: np.ndarray, metres_per_pixel: float) -> np.ndarray:
        """The hand's close-up (the same camera's high-resolution window at the same moment):
        the same light, the same knock and shake, the same sensor; for a late frame, the last
        close-up again."""
        if not self.levels:
            return rgb
        if self._late and self._last_close_up is not None:
            return self._last_close_up
        if "light" in self.levels:
            rgb = apply_gains(rgb, self._light)
        if "camera" in self.levels:
            rgb = warp(self._pose(), metres_per_pixel, rgb)[0]
        if "sensor" in self.levels:
            rgb = degrade(rgb, self.levels["sensor"], self._rngs["sensor"])
        self._last_close_up = rgb
        return rgb

    def _pose(self) -> tuple[float, float, float]:
        return tuple(k + s for k, s in zip(self._knock, self._shake))


# ---------------------------------------------------------------------- the faults themselves


def light_gains(level: float, rng: np.random.Generator) -> np.ndarray:
    """Per-channel gains of a lamp at `level`: brighter or dimmer, warm or cold."""
    intensity = 1.0 + INTENSITY_SPAN * level * rng.choice((-1.0, 1.0))
    cast = CAST_SPAN * level * rng.choice((-1.0, 1.0))  # + warm, - cold
    return intensity * np.array([1.0 + cast, 1.0, 1.0 - cast])


def metres_per_pixel(frame) -> float:
    """At the table (the depth in the middle of the image), for the frame's camera."""
    depth = frame.depth
    h, w = depth.shape
    middle = float(np.median(depth[h // 2 - 4:h // 2 + 4, w // 2 - 4:w // 2 + 4]))
    return middle / frame.intrinsics.focal_px


def warp(pose: tuple[float, float, float], mpp: float, rgb: np.ndarray, depth: np.ndarray | None = None,
         seg: np.ndarray | None = None):
    """The image of a camera shifted by (dx, dy) metres at the table and turned by `degrees`
    about its axis: an affine warp about the image's centre (borders repeat the edge)."""
    dx, dy, degrees = pose
    h, w = rgb.shape[:2]
    m = cv2.getRotationMatrix2D((w / 2, h / 2), degrees, 1.0)
    m[0, 2] += dx / mpp
    m[1, 2] += dy / mpp
    border = cv2.BORDER_REPLICATE
    out_rgb = cv2.warpAffine(rgb, m, (w, h), flags=cv2.INTER_LINEAR, borderMode=border)
    out_depth = None if depth is None else cv2.warpAffine(depth, m, (w, h), flags=cv2.INTER_NEAREST,
                                                          borderMode=border)
    out_seg = None if seg is None else cv2.warpAffine(seg.astype(np.float32), m, (w, h), flags=cv2.INTER_NEAREST,
                                                      borderMode=border).astype(seg.dtype)
    return out_rgb, out_depth, out_seg


def degrade(rgb: np.ndarray, level: float, rng: np.random.Generator) -> np.ndarray:
    """Blur, read noise and JPEG compression at `level`, in that order (a sensor's)."""
    return jpeg(read_noise(blur(rgb, level), level, rng), jpeg_quality(level))


def blur(rgb: np.ndarray, level: float) -> np.ndarray:
    """The sensor fault's lens blur: Gaussian, s.d. BLUR_SD_PX x level (level > 0)."""
    return cv2.GaussianBlur(rgb, (0, 0), BLUR_SD_PX * level)


def read_noise(rgb: np.ndarray, level: float, rng: np.random.Generator) -> np.ndarray:
    """The sensor fault's read noise: Gaussian, s.d. NOISE_SD x level grey levels, per pixel and
    channel, drawn from `rng`."""
    noisy = rgb.astype(np.float32) + rng.normal(0.0, NOISE_SD * level, rgb.shape).astype(np.float32)
    return np.clip(noisy, 0, 255).astype(np.uint8)


def jpeg_quality(level: float) -> int:
    """The sensor fault's JPEG quality: JPEG_BEST at level 0, JPEG_SPAN lower at level 1."""
    return int(round(JPEG_BEST - JPEG_SPAN * level))


def occluder(time: float, level: float, seed: int) -> tuple[str, float, float, float] | None:
    """The occluder in view at `time`, if any: (kind, progress 0..1 across the view, the
    direction of its pass in radians, its offset across the pass in -1..1). Each pass of
    `PASS_PERIOD_S` draws its kind and path from (seed, the pass's number): the same at any
    frame rate."""
    duration = PASS_SECONDS * level
    k = int(time // PASS_PERIOD_S)
    rng = np.random.default_rng([seed, 7, k])
    start = rng.uniform(0.0, PASS_PERIOD_S - duration) if duration < PASS_PERIOD_S else 0.0
    t = time - k * PASS_PERIOD_S - start
    kind = ("arm", "hand")[int(rng.integers(0, 2))]
    direction, offset = rng.uniform(0, 2 * math.pi), rng.uniform(-0.5, 0.5)
    if not 0.0 <= t < duration:
        return None
    return kind, t / duration, direction, offset


def occlude(rgb: np.ndarray, depth: np.ndarray, time: float, level: float, seed: int, mpp: float):
    """The frame with the occluder of this moment painted in (colour, and depth 30 cm nearer
    than the table), or unchanged when none is in view."""
    passing = occluder(time, level, seed)
    if passing is None:
        return rgb, depth
    kind, progress, direction, offset = passing
    h, w = rgb.shape[:2]
    centre = np.array([w / 2, h / 2])
    along = np.array([math.cos(direction), math.sin(direction)])
    across = np.array([-along[1], along[0]])
    reach = 0.5 * math.hypot(w, h)
    mask = np.zeros((h, w), np.uint8)
    if kind == "arm":  # a bar reaching in from the edge, its tip moving across and back
        tip = centre + across * offset * reach + along * reach * (1.0 - 2.0 * min(progress, 1.0 - progress))
        root = tip + along * 2 * reach
        cv2.line(mask, tuple(int(v) for v in tip), tuple(int(v) for v in root), 1,
                 thickness=max(1, int(ARM_WIDTH / mpp)))
        colour = ARM_RGB
    else:  # a hand sweeping straight across
        where = centre + across * offset * reach + along * reach * (2.0 * progress - 1.0)
        axes = (max(1, int(HAND_SIZE[1] / mpp / 2)), max(1, int(HAND_SIZE[0] / mpp / 2)))
        cv2.ellipse(mask, tuple(int(v) for v in where), axes, math.degrees(direction), 0, 360, 1, -1)
        colour = SKIN_RGB
    inside = mask.astype(bool)
    if not inside.any():
        return rgb, depth
    out = rgb.copy()
    shade = _shading(inside, seed)
    out[inside] = np.clip(np.asarray(colour, np.float32) * shade[:, None], 0, 255).astype(np.uint8)
    deep = depth.copy()
    deep[inside] = np.minimum(deep[inside], np.median(depth) - OCCLUDER_HEIGHT)
    return out, deep


def _shading(inside: np.ndarray, seed: int) -> np.ndarray:
    """A little shading across the occluder (a flat colour is not what a camera sees)."""
    rows = np.nonzero(inside)[0].astype(np.float32)
    return 0.9 + 0.1 * np.cos(rows / 7.0 + seed)
