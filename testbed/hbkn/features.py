"""Arm trajectories in a common frame, so the bear's own motions and the human's compare.

The recogniser (Section III) compares an observed human arm trajectory with the robot's own
arm-behaviour set. A 24 cm bear arm next to its toys and a human arm half a metre from them
move at different places, in different directions and at different sizes; what they share is
the shape of the motion relative to the actor, and what it does to the object. The mapping:

1. `to_body_frame`: positions in the actor's own frame, x forward (towards the other actor
   across the table), y to its left, z up. A behaviour done with the actor's left limb is
   mirrored (y -> -y), so the acting limb always reads as a right one: the bear reaching the
   car with its left paw compares with the human's right hand.
2. `features`, per sample (n x 10):
   - [0:3] the acting limb's displacement from where the behaviour started, turned about the
     vertical so that its mean horizontal displacement points along +x (the direction of the
     reach, wherever the object lies). Forward (x) and up (z) are each divided by their own
     largest excursion (at least AXIS_FLOOR x the extent, so an axis that hardly moves stays
     small rather than blowing up noise): a bear whose paws move mostly up and down near its
     toys and a human whose hand travels mostly forward give the same up-down-up pattern of
     a touch. Lateral (y) is divided by the extent (the largest distance from the start).
   - [3] the other limb's distance from its own start, over the extent (both hands wave in
     WB; the other hand rests in everything else).
   - [4:7] the direction of motion, v / (|v| + VELOCITY_SOFT x top speed), weighted by
     VELOCITY_WEIGHT: about a unit vector while the limb moves briskly, zero at rest; it tells
     a push (forward, then back) from a touch (down, hold, up) at any scale.
   - [7:10] what the limb did to the object it came closest to (within OBJECT_NEAR): the
     object's displacement, tanh(d / OBJECT_SCALE), weighted by OBJECT_WEIGHT, in the
     actor's frame (not turned); along the table only while the object stays on the table
     (pushed, not carried), and frozen once the limb has parted from it (OBJECT_PART further
     than at its closest): where a thrown ball lands afterwards says nothing about the arm.
     A behaviour that never came near an object leaves these at zero.

Dropouts (NaN rows) are filled by linear interpolation first, and the tracks are lightly
smoothed (a 3-sample moving average, 9 for the object) against tracker noise.

The weights and floors were tuned on human recordings with seeds 1000-1159, apart from the
seeds 0-399 the accuracy is reported on (tools/eval_recognition.py).
"""

from __future__ import annotations

import numpy as np

from testbed.errors import BadInput, Problem
from testbed.hbkn.dtw import as_trajectory

FEATURE_DIMS = 10
SMOOTH = 3
AXIS_FLOOR = np.array([0.3, 1.0, 0.15])  # x and z: by their own span, at least this x extent; y: by the extent
VELOCITY_WEIGHT = 0.45
VELOCITY_SOFT = 0.2
OBJECT_WEIGHT = 1.0
OBJECT_SCALE = 0.03  # m: an object displaced by a few centimetres has moved (tanh saturates)
OBJECT_SMOOTH = 9
OBJECT_NEAR = 0.13  # m: the limb came to the object (touching, pushing, holding it)
OBJECT_PART = 0.04  # m: ... and has parted from it once this much further than at its closest
OBJECT_OFF_TABLE = 0.015  # m: risen or sunk this much, the object is carried, not pushed


def to_body_frame(points, origin, heading: float, mirror: bool = False) -> np.ndarray:
    """World points (n x 3) in an actor's frame: origin `origin` (3,), x along the horizontal
    `heading` (radians, world frame), y to the left, z up; `mirror` flips y."""
    pts = np.asarray(points, dtype=float)
    c, s = np.cos(heading), np.sin(heading)
    d = pts - np.asarray(origin, dtype=float)
    x = c * d[:, 0] + s * d[:, 1]
    y = -s * d[:, 0] + c * d[:, 1]
    if mirror:
        y = -y
    return np.stack([x, y, d[:, 2]], axis=1)


def _fill_rows(arr: np.ndarray) -> np.ndarray:
    """NaN rows interpolated linearly; leading/trailing held at the nearest valid row."""
    valid = ~np.isnan(arr).any(axis=1)
    if valid.all():
        return arr
    if not valid.any():
        return np.zeros_like(arr)
    t = np.arange(len(arr))
    out = np.empty_like(arr)
    for d in range(arr.shape[1]):
        out[:, d] = np.interp(t, t[valid], arr[valid, d])
    return out


def _smooth(arr: np.ndarray, window: int = SMOOTH) -> np.ndarray:
    if window <= 1 or len(arr) < window:
        return arr
    pad = window // 2
    padded = np.pad(arr, ((pad, window - 1 - pad), (0, 0)), mode="edge")
    kernel = np.ones(window) / window
    return np.stack([np.convolve(padded[:, d], kernel, mode="valid") for d in range(arr.shape[1])], axis=1)


def _track(x, source: str, n: int | None = None) -> np.ndarray | None:
    """A filled, smoothed n x 3 track, or None when it holds no valid sample."""
    arr = as_trajectory(x, source, allow_nan=True)
    if arr.shape[1] != 3 or (n is not None and arr.shape[0] != n):
        want = f"{n} x 3" if n is not None else "n x 3"
        raise BadInput(source, Problem("shape", f"{want} (x, y, z per sample)", str(arr.shape)))
    if np.isnan(arr).any(axis=1).all():
        return None
    return arr


def soft_direction(points: np.ndarray) -> np.ndarray:
    """The direction of motion at each sample, v / (|v| + v0), with v0 a fraction of the
    trajectory's top speed: about a unit vector while the limb moves briskly, fading to zero
    while it rests. Scale-free (a bear's and a human's pushes point the same way)."""
    if len(points) < 2:
        return np.zeros_like(points)
    v = np.gradient(points, axis=0)
    speed = np.linalg.norm(v, axis=1)
    top = float(speed.max())
    if top <= 1e-12:
        return np.zeros_like(points)
    return v / (speed[:, None] + VELOCITY_SOFT * top)


def object_effect(acting: np.ndarray, obj: np.ndarray) -> np.ndarray:
    """What the acting limb (n x 3, filled) did to an object (n x 3): see the module notes."""
    o = _smooth(_fill_rows(obj), OBJECT_SMOOTH)
    gap = np.linalg.norm(o - acting, axis=1)
    closest = int(np.argmin(gap))
    moved = np.zeros((len(o), 3))
    if gap[closest] >= OBJECT_NEAR:
        return moved
    moved = np.tanh((o - o[0]) / OBJECT_SCALE)
    parted = np.flatnonzero(gap[closest:] > gap[closest] + OBJECT_PART)
    if len(parted):
        moved[closest + parted[0]:] = moved[closest + parted[0]]
    off = np.flatnonzero(np.abs(o[:, 2] - o[0, 2]) > OBJECT_OFF_TABLE)
    if len(off):
        moved[off[0]:, :2] = moved[max(off[0] - 1, 0), :2]
    return moved


def features(primary, secondary=None, source: str = "trajectory", obj=None) -> np.ndarray:
    """The n x 10 feature trajectory of one behaviour (see the module docstring).

    `primary` is the acting limb (n x 3, in the actor's frame: only the heading matters, and
    translations are normalised away), `secondary` the other limb (n x 3) or None, `obj` the
    object's track (n x 3, same frame) or None. NaN rows mark dropouts; a primary with no
    valid sample is a BadInput.
    """
    a = _track(primary, source)
    if a is None:
        raise BadInput(source, Problem("values", "at least one tracked sample", "all NaN"))
    n = len(a)
    a = _smooth(_fill_rows(a))
    d = a - a[0]
    mean = d[:, :2].mean(axis=0)
    angle = float(np.arctan2(mean[1], mean[0])) if np.hypot(*mean) > 1e-9 else 0.0
    c, s = np.cos(angle), np.sin(angle)
    turned = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1], d[:, 2]], axis=1)
    extent = float(np.linalg.norm(d, axis=1).max())
    if extent <= 1e-9:
        extent = 1.0
    spans = np.maximum(np.abs(turned).max(axis=0), AXIS_FLOOR * extent)
    other = np.zeros(n)
    if secondary is not None:
        b = _track(secondary, source + " (other limb)", n)
        if b is not None:
            b = _smooth(_fill_rows(b))
            other = np.linalg.norm(b - b[0], axis=1)
    effect = np.zeros((n, 3))
    if obj is not None:
        o = _track(obj, source + " (object)", n)
        if o is not None:
            effect = object_effect(a, o)
    out = np.column_stack([turned / spans, other / extent, VELOCITY_WEIGHT * soft_direction(turned),
                           OBJECT_WEIGHT * effect])
    return np.ascontiguousarray(out)
