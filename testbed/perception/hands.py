"""Finding the working hand in the overhead frame, and where to read its close-up from.

The overhead frame (all of the table, a few millimetres a pixel) shows both hands and
forearms as skin components. The working hand is the one reaching furthest into the
workspace (its fingertips furthest from the human's edge of the table, the bottom of the
image); a resting hand lies at the edge. Its fingers are the end of its blob that points up
the image, away from the human (`AWAY_FROM_HUMAN`), whenever the hand lies within 60 degrees of
that (`calibration.hand_pose`'s `towards`): the width rule alone (the wider end is the hand)
turns a fist or a hand whose ends JPEG has narrowed upside down. Once found it is followed:
in the next frame, the hand within `FOLLOW_M` of it is the working hand, so a second hand
passing over the table (the occlusion fault's) is not taken for it, nor its pass for the
hand's motion. Its close-up is a window of the same camera's high-resolution sensor centred on
the hand (a region-of-interest readout), so the 50 x 50 crop has enough pixels behind it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from testbed.perception.calibration import HAND_LENGTH, HandPose, hand_pose
from testbed.perception.skin import SkinMask

#: The close-up's side at the table, metres: a hand and the start of its forearm.
WINDOW_M = 0.36
#: The fingers and the palm, metres from the fingertips: what closes on a prop (not the wrist).
GRIP_LENGTH = 0.12
#: A hand-sized skin blob must be at least this long (a hand is 0.19 m): not a round patch.
MIN_SPAN_M = 0.12
#: The working hand of the last frame is followed to a component whose middle is this close to
#: where it was (a hand moves at most about 10 cm in a frame at 10 frames a second).
FOLLOW_M = 0.25
#: In the overhead frame the human sits at the bottom of the image: the working hand points
#: away from them, up the image, give or take the reach's yaw (image x right, y down).
AWAY_FROM_HUMAN = (0.0, -1.0)


@dataclass(frozen=True)
class HandFix:
    """The working hand found in a frame: its pose, its centre (pixels) and its mask."""

    pose: HandPose
    centre: tuple[float, float]  # the middle of the hand (not of hand and forearm)
    mask: np.ndarray


def working_hand(skin: SkinMask, metres_per_pixel: float, near: tuple[float, float] | None = None,
                 towards: tuple[float, float] | None = None,
                 follow: tuple[float, float] | None = None) -> HandFix | None:
    """The working hand's component, or None when no hand-sized skin is in view: the one
    reaching furthest in, or, in a close-up, the one nearest `near` (the window's centre);
    `towards`: the hand's direction as the overhead frame saw it (`hand_pose`; in the overhead
    frame itself, by default, AWAY_FROM_HUMAN); `follow`: the
    middle of the last frame's working hand (`HandFix.centre`): the hand nearest it, if one is
    within FOLLOW_M, is the working hand still (the module doc)."""
    length = HAND_LENGTH / metres_per_pixel
    if near is None and towards is None:
        towards = AWAY_FROM_HUMAN
    fixes = []
    for component in skin.components:
        pose = hand_pose(component, towards)
        if near is None and pose.span * metres_per_pixel < MIN_SPAN_M:
            continue
        centre = np.array(pose.tip) - np.array(pose.axis) * length * 0.5
        fixes.append(HandFix(pose, (float(centre[0]), float(centre[1])), component))
    if not fixes:
        return None
    if near is not None:
        return min(fixes, key=lambda f: np.hypot(f.pose.centre[0] - near[0], f.pose.centre[1] - near[1]))
    if follow is not None:
        followed = min(fixes, key=lambda f: math.dist(f.centre, follow))
        if math.dist(followed.centre, follow) * metres_per_pixel <= FOLLOW_M:
            return followed
    return min(fixes, key=lambda f: f.pose.tip[1])


def hand_part(fix: HandFix, metres_per_pixel: float, length: float = HAND_LENGTH) -> np.ndarray:
    """The hand without its forearm: the blob's pixels within a hand length of the fingertips
    (`length`: less of it, `GRIP_LENGTH` for the fingers and palm alone)."""
    return hand_parts(fix, metres_per_pixel, (length,))[0]


def hand_parts(fix: HandFix, metres_per_pixel: float, lengths: tuple[float, ...]) -> tuple[np.ndarray, ...]:
    """`hand_part` at each of `lengths`, the blob's pixels measured along the hand once."""
    ys, xs = np.nonzero(fix.mask)
    along = (fix.pose.tip[0] - xs) * fix.pose.axis[0] + (fix.pose.tip[1] - ys) * fix.pose.axis[1]
    parts = []
    for length in lengths:
        keep = along <= length / metres_per_pixel
        out = np.zeros_like(fix.mask)
        out[ys[keep], xs[keep]] = True
        parts.append(out)
    return tuple(parts)


def table_region(intrinsics, table_height: float, half_size: tuple[float, float]) -> np.ndarray:
    """Pixels whose line of sight meets the table top (a fixed, calibrated part of the scene)."""
    rows, cols = np.mgrid[0:intrinsics.height, 0:intrinsics.width]
    camera_height = _camera_height(intrinsics)
    depth = np.full(rows.size, camera_height - table_height)
    points = intrinsics.unproject(cols.ravel() + 0.5, rows.ravel() + 0.5, depth)
    inside = (np.abs(points[:, 0]) <= half_size[0]) & (np.abs(points[:, 1]) <= half_size[1])
    return inside.reshape(intrinsics.height, intrinsics.width)


def _camera_height(intrinsics) -> float:
    view = np.asarray(intrinsics.view).reshape(4, 4).T
    return float(np.linalg.inv(view)[2, 3])


def window_for(fix: HandFix, frame_size: tuple[int, int], sensor: tuple[int, int], focal_px: float,
               distance: float) -> tuple[tuple[float, float], tuple[int, int]]:
    """Centre (sensor pixels) and size of the close-up window for a hand found in a frame of
    `frame_size` pixels; `focal_px` is the sensor's focal length, `distance` the camera's
    height above the table."""
    scale = sensor[0] / frame_size[0]
    side = int(np.ceil(WINDOW_M * focal_px / distance))
    side = min(side, sensor[0], sensor[1])
    return (fix.centre[0] * scale, fix.centre[1] * scale), (side, side)
