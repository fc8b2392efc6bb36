"""Pose calibration: the hand blob turned to a neutral pose and cut to the CNN's 50 x 50.

IRL paper, section 3.1 and Fig. 5: "The center position and principal axis of the hand are
found by the gravity calculation method and then used to translate and rotate the image to
the neutral pose." Here: the image moments of the skin component give its centre of gravity
and principal axis; the end of the axis with the wider blob is the hand (the other is the
forearm, which is as wide as a wrist all along); the image is rotated so the axis points
up with the fingers at the top, and a square of one hand length around the hand is scaled
to 50 x 50.

What is cut is the hand's luma inside its skin mask (`hand_luma`), not the bare binary mask
the paper's network reads: the skin model still binarises the frame into hand and not-hand,
and the network sees the hand's own shading within it. A camera's JPEG keeps its chroma at
half resolution (4:2:0), so the skin mask, decided on chroma, closes the gaps between the
fingers that the luma, kept at full resolution, still shows. On the same 6,000 training
hands the modified CNN read 1.1 points more of the bench's 1,000 hands at the moderate sensor
fault with the luma than with the binary mask (the mean of three network seeds); README,
"Perception under faults", has the figures.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from testbed.errors import BadInput, Problem

SIZE = 50  # I1: the CNN's input is 50 x 50
HAND_LENGTH = 0.21  # metres from the wrist to the fingertips, and a little more
CROP_SCALE = 1.15  # the square crop's side, in hand lengths
LUMA_SPAN = 1.3  # the hand's median luma reads 1 / LUMA_SPAN in the crop (`hand_luma`)


@dataclass(frozen=True)
class HandPose:
    """Where the hand blob is: its centre of gravity, the principal axis as a unit vector
    from the forearm towards the fingers (image x right, y down), and the fingertip end."""

    centre: tuple[float, float]
    axis: tuple[float, float]
    tip: tuple[float, float]
    area: int
    span: float  # the blob's length along the axis, pixels

    @property
    def angle_deg(self) -> float:
        """The axis' angle from image-up, clockwise positive."""
        return float(np.degrees(np.arctan2(self.axis[0], -self.axis[1])))


def hand_pose(mask: np.ndarray, towards: tuple[float, float] | None = None) -> HandPose:
    """Centre of gravity and principal axis of a binary blob (eq. of image moments).

    The axis points from the forearm to the fingers. When `towards` is given and the blob's
    axis lies within 60 degrees of it (either way), the end it points to: for a close-up, the
    direction the overhead frame, which shows the forearm, saw the hand in; for the overhead
    frame, away from the human (`hands.AWAY_FROM_HUMAN`). Otherwise the wider end of the blob
    (the width rule; a tie goes up the image). A close-up of a raised hand may show little
    forearm, and a spread thumb makes the palm's end as wide as the fingers' (the width rule
    alone then read an open hand upside down)."""
    if mask.ndim != 2 or not mask.any():
        raise BadInput("hand mask", Problem("", "a 2-D mask with a hand in it", f"shape {mask.shape}, "
                                            f"{int(mask.sum())} pixels"))
    m = cv2.moments(mask.astype(np.uint8), binaryImage=True)
    cx, cy = m["m10"] / m["m00"], m["m01"] / m["m00"]
    theta = 0.5 * np.arctan2(2 * m["mu11"], m["mu20"] - m["mu02"])
    axis = np.array([np.cos(theta), np.sin(theta)])
    ys, xs = np.nonzero(mask)
    along = (xs - cx) * axis[0] + (ys - cy) * axis[1]
    across = -(xs - cx) * axis[1] + (ys - cy) * axis[0]
    lo, hi = along.min(), along.max()
    span = max(hi - lo, 1e-6)
    # width of the blob over the outer third at each end: the hand is wider than the forearm
    near_hi = along > hi - span / 3
    near_lo = along < lo + span / 3
    width_hi = np.ptp(across[near_hi]) if near_hi.any() else 0.0
    width_lo = np.ptp(across[near_lo]) if near_lo.any() else 0.0
    # tie-break towards the image top: the human sits at the bottom, the forearm comes from there
    if towards is not None and abs(axis @ np.asarray(towards, float)) >= 0.5:
        flip = axis @ np.asarray(towards, float) < 0
    else:
        flip = width_hi + 1e-9 < width_lo or (abs(width_hi - width_lo) <= 1e-9 and axis[1] > 0)
    if flip:
        axis, along, lo, hi = -axis, -along, -hi, -lo
    # the fingertip end: on the axis, at the 99th percentile of the blob's extent along it
    # (a single extreme pixel jumps between finger corners as the hand turns)
    reach = float(np.percentile(along, 99))
    tip = (cx + axis[0] * reach, cy + axis[1] * reach)
    return HandPose((float(cx), float(cy)), (float(axis[0]), float(axis[1])),
                    (float(tip[0]), float(tip[1])), int(mask.sum()), float(span))


def calibrate(mask: np.ndarray, metres_per_pixel: float, size: int = SIZE,
              towards: tuple[float, float] | None = None) -> tuple[np.ndarray, HandPose]:
    """The blob translated and rotated to the neutral pose (fingers up), the hand cut out and
    scaled to `size` x `size` (float32 in 0..1); and the pose it was found in (`towards`:
    see `hand_pose`)."""
    pose = hand_pose(mask, towards)
    return warp_to_neutral(mask, pose, metres_per_pixel, size), pose


def hand_luma(luma: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """What the CNN reads of the hand: the (white-balanced) luma inside the skin mask, over
    LUMA_SPAN times the hand's median luma and clipped to 1, and 0 off the hand (float32).
    Dividing by the hand's own median makes it the same under a dimmer or brighter lamp."""
    if luma.shape != mask.shape:
        raise BadInput("hand luma", Problem("", f"a luma image of the mask's shape {mask.shape}", f"{luma.shape}"))
    luma = luma.astype(np.float32)
    inside = luma[mask.astype(bool)]
    scale = LUMA_SPAN * max(float(np.median(inside)) if inside.size else 1.0, 1.0)
    return np.clip(luma / scale, 0.0, 1.0) * mask.astype(np.float32)


def calibrate_hand(luma: np.ndarray, mask: np.ndarray, metres_per_pixel: float, size: int = SIZE,
                   towards: tuple[float, float] | None = None) -> tuple[np.ndarray, HandPose]:
    """The CNN's input: the pose found from the mask (`hand_pose`, `towards` as there) and the
    hand's luma inside the mask (`hand_luma`) cut out in it (`warp_to_neutral`)."""
    pose = hand_pose(mask, towards)
    return warp_to_neutral(hand_luma(luma, mask), pose, metres_per_pixel, size), pose


def warp_to_neutral(image: np.ndarray, pose: HandPose, metres_per_pixel: float, size: int = SIZE) -> np.ndarray:
    """`image` (the mask, or anything on its pixels) cut out around the hand found in `pose`,
    rotated so its axis points up and scaled to `size` x `size` (float32 in 0..1)."""
    length = HAND_LENGTH / metres_per_pixel
    tip = np.array(pose.tip)
    axis = np.array(pose.axis)
    centre = tip - axis * length * 0.5  # the middle of the hand, not of the hand and forearm
    side = length * CROP_SCALE
    # rotate about the hand's centre so the axis points up (-y), then cut the square
    angle = np.degrees(np.arctan2(axis[0], -axis[1]))  # clockwise from up
    rotation = cv2.getRotationMatrix2D((float(centre[0]), float(centre[1])), float(angle), 1.0)
    scale = size / side
    to_crop = np.array([[scale, 0, size / 2 - scale * centre[0]], [0, scale, size / 2 - scale * centre[1]]])
    affine = to_crop @ np.vstack([rotation, [0, 0, 1]])
    out = cv2.warpAffine(image.astype(np.float32), affine, (size, size), flags=cv2.INTER_AREA,
                         borderMode=cv2.BORDER_CONSTANT, borderValue=0.0)
    return np.clip(out, 0.0, 1.0)


def before_after(rgb: np.ndarray, mask: np.ndarray, metres_per_pixel: float, scale: int = 4) -> np.ndarray:
    """The IRL paper's Fig. 5 as one image: the skin mask as found (left) and the calibrated
    50 x 50 hand (right), both enlarged for viewing."""
    crop, pose = calibrate(mask, metres_per_pixel)
    before = np.repeat((mask * 255).astype(np.uint8)[:, :, None], 3, axis=2)
    cx, cy = map(int, pose.centre)
    tip = tuple(map(int, pose.tip))
    cv2.arrowedLine(before, (cx, cy), tip, (255, 64, 64), 1)
    side = SIZE * scale
    h = max(side, before.shape[0])
    before = cv2.resize(before, (int(before.shape[1] * h / before.shape[0]), h), interpolation=cv2.INTER_NEAREST)
    after = cv2.resize((crop * 255).astype(np.uint8), (side, side), interpolation=cv2.INTER_NEAREST)
    after = np.repeat(after[:, :, None], 3, axis=2)
    canvas = np.full((h, before.shape[1] + side + 8, 3), 40, np.uint8)
    canvas[:, :before.shape[1]] = before
    canvas[(h - side) // 2:(h - side) // 2 + side, before.shape[1] + 8:] = after
    return canvas
