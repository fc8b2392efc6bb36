"""Pose calibration: a hand blob turned anywhere comes back to the neutral pose (fingers up)."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from testbed.errors import BadInput
from testbed.perception.calibration import (LUMA_SPAN, SIZE, before_after, calibrate, calibrate_hand, hand_luma, hand_pose,
                                            warp_to_neutral)

MPP = 0.003  # metres per pixel


def _hand_blob(angle_deg: float, size: int = 240) -> np.ndarray:
    """A forearm (narrow) ending in a hand (wide, with a thumb), pointing up, then turned."""
    img = np.zeros((size, size), np.uint8)
    cx = size // 2
    cv2.rectangle(img, (cx - 10, 120), (cx + 10, 230), 1, -1)  # forearm, 6 cm wide
    cv2.rectangle(img, (cx - 14, 60), (cx + 14, 122), 1, -1)  # palm and fingers, 8.4 cm
    cv2.rectangle(img, (cx + 14, 95), (cx + 30, 105), 1, -1)  # thumb
    turn = cv2.getRotationMatrix2D((cx, 120), -angle_deg, 1.0)
    return cv2.warpAffine(img, turn, (size, size), flags=cv2.INTER_NEAREST).astype(bool)


@pytest.mark.parametrize("angle", [0, 35, 90, 160, -120, -45])
def test_a_turned_hand_comes_back_to_neutral(angle):
    neutral, _ = calibrate(_hand_blob(0), MPP)
    crop, pose = calibrate(_hand_blob(angle), MPP)
    assert crop.shape == (SIZE, SIZE)
    assert abs(((pose.angle_deg - angle) + 180) % 360 - 180) < 4  # the axis found within a few degrees
    overlap = np.minimum(crop, neutral).sum() / np.maximum(crop, neutral).sum()
    assert overlap > 0.8, angle
    # fingers up: the wide hand in the top third, the narrow forearm in the bottom third
    widths = (crop > 0.5).sum(axis=1)
    assert widths[: SIZE // 3].max() > widths[-5:].max()


def test_an_image_on_the_masks_pixels_is_cut_out_as_the_mask_is():
    """`warp_to_neutral` moves any image on the mask's pixels as `calibrate` moves the mask:
    the mask itself gives the calibrated crop, and an image that rises along the hand's axis
    comes out rising towards the fingertips (the top of the crop)."""
    blob = _hand_blob(35)
    crop, pose = calibrate(blob, MPP)
    assert np.array_equal(warp_to_neutral(blob, pose, MPP), crop)
    ys, xs = np.indices(blob.shape)
    along = (xs - pose.centre[0]) * pose.axis[0] + (ys - pose.centre[1]) * pose.axis[1]
    ramp = np.clip(0.5 + along / 200.0, 0.0, 1.0) * blob
    warped = warp_to_neutral(ramp, pose, MPP)
    assert np.all(warped <= crop + 1e-6)  # nothing off the hand
    rows = [warped[r][crop[r] > 0.99].mean() for r in (12, 37)]
    assert rows[0] > rows[1] + 0.05  # brighter towards the fingertips, up the crop


def _shaded_hand(blob: np.ndarray) -> np.ndarray:
    """A luma image for `blob`: a lit hand (160) with dark gaps between its fingers (60, four
    columns across the hand's top), on a mid-grey table (110)."""
    luma = np.full(blob.shape, 110.0, np.float32)
    luma[blob] = 160.0
    for x in (110, 117, 124, 131):
        luma[60:80, x:x + 2] = 60.0
    return luma


def test_the_network_reads_the_hands_luma_inside_its_mask():
    """`hand_luma` is the luma inside the mask over LUMA_SPAN times the hand's median, 0 off the
    hand; a lamp half as bright again gives the same; `calibrate_hand` cuts it in the mask's pose,
    so the gaps between the fingers, which the mask has closed, come out dark in the crop."""
    blob = _hand_blob(0)
    luma = _shaded_hand(blob)
    inside = hand_luma(luma, blob)
    assert np.all(inside[~blob] == 0.0)
    assert inside[100, 120] == pytest.approx(1.0 / LUMA_SPAN)  # the hand's median luma
    assert inside[70, 110] == pytest.approx(60.0 / (160.0 * LUMA_SPAN))  # a gap, darker
    assert np.allclose(hand_luma(1.5 * luma, blob), inside, atol=1e-6)
    crop, pose = calibrate_hand(luma, blob, MPP)
    mask_crop, mask_pose = calibrate(blob, MPP)
    assert pose == mask_pose and np.array_equal(crop, warp_to_neutral(inside, pose, MPP))
    fingers = (mask_crop[3:9] > 0.99)
    assert fingers.any() and crop[3:9][fingers].min() < 0.6 / LUMA_SPAN  # the gaps show
    with pytest.raises(BadInput, match="mask's shape"):
        hand_luma(luma[:10], blob)


def test_the_wider_end_is_the_hand_whichever_way_the_axis_points():
    pose = hand_pose(_hand_blob(180))
    assert pose.axis[1] > 0.9  # pointing down the image: the fingers are at the bottom now
    assert pose.tip[1] > 150


def _hand_without_forearm(size: int = 240) -> np.ndarray:
    """A raised hand's close-up: no forearm in the window, the spread thumb as wide at the
    palm's end as the fingers are at theirs (fingers up)."""
    img = np.zeros((size, size), np.uint8)
    cx = size // 2
    cv2.rectangle(img, (cx - 14, 60), (cx + 14, 160), 1, -1)  # palm and fingers
    cv2.rectangle(img, (cx - 20, 40), (cx + 20, 70), 1, -1)  # spread fingertips
    cv2.rectangle(img, (cx + 14, 130), (cx + 34, 160), 1, -1)  # the thumb, out at the palm's end
    return img.astype(bool)


def test_the_overhead_frames_direction_orients_a_close_up_without_forearm():
    blob = _hand_without_forearm()
    assert hand_pose(blob).axis[1] > 0.9  # alone, the width rule reads it upside down
    assert hand_pose(blob, towards=(0.1, -0.99)).axis[1] < -0.9  # the overview says fingers up
    assert hand_pose(blob, towards=(0.1, 0.99)).axis[1] > 0.9
    # a direction across the axis says nothing: the width rule decides
    assert hand_pose(blob, towards=(1.0, 0.0)).axis[1] > 0.9
    _, pose = calibrate(blob, MPP, towards=(0.0, -1.0))
    assert pose.tip[1] < 60  # cut from the fingertips' end (the blob spans rows 40 to 160)


def test_fig5_before_after_pair():
    """Fig. 5 as one image: the mask as found, with the hand's axis drawn on it (left), and the
    calibrated 50 x 50 crop enlarged four times (right)."""
    mask = _hand_blob(60)
    crop, _ = calibrate(mask, MPP)
    pair = before_after(np.zeros((240, 240, 3), np.uint8), mask, MPP)
    side = 4 * SIZE
    assert pair.shape == (240, 240 + 8 + side, 3)
    before, after = pair[:, :240], pair[(240 - side) // 2:(240 - side) // 2 + side, 248:]
    white = (before == 255).all(axis=2)
    arrow = (before[:, :, 0] == 255) & (before[:, :, 1] == 64) & (before[:, :, 2] == 64)
    assert arrow.sum() > 20  # the axis, from the centre to the fingertips, drawn over the hand
    assert np.array_equal(white | arrow, mask)  # the mask as found
    assert np.array_equal(after[::4, ::4, 0], (crop * 255).astype(np.uint8))  # the calibrated hand
    assert np.array_equal(after[:, :, 0], after[:, :, 2])  # grey


def test_an_empty_mask_is_a_clear_error():
    with pytest.raises(BadInput, match="a hand in it"):
        hand_pose(np.zeros((50, 50), bool))


def _fist_on_a_wide_forearm(size: int = 240) -> np.ndarray:
    """An overhead view of a closed hand (a fist, narrow) on a forearm wider than it at the
    wrist (the sleeve's edge, say), fingers up the image: the width rule alone reads it
    upside down."""
    img = np.zeros((size, size), np.uint8)
    cx = size // 2
    cv2.rectangle(img, (cx - 18, 120), (cx + 18, 230), 1, -1)  # forearm, 11 cm wide
    cv2.rectangle(img, (cx - 12, 60), (cx + 12, 122), 1, -1)  # the fist, 7 cm
    return img.astype(bool)


def test_the_overhead_frames_working_hand_points_away_from_the_human():
    """The human sits at the bottom of the overhead frame (hands.AWAY_FROM_HUMAN): the working
    hand's fingers are its end up the image, whichever end is wider. By the width rule alone,
    46 of the bench's 1,000 hands were read at sensor 0.5 (JPEG's coarse chroma narrows or
    widens a hand's ends) the other way from their clean read, and the close-up window was then
    put on the forearm (tools/hand_directions.py)."""
    from testbed.perception.hands import working_hand
    from testbed.perception.skin import SkinMask

    blob = _fist_on_a_wide_forearm()
    assert hand_pose(blob).axis[1] > 0.9  # alone, the width rule reads it upside down
    fix = working_hand(SkinMask(blob, blob, (blob,)), MPP)
    assert fix is not None and fix.pose.axis[1] < -0.9 and fix.pose.tip[1] < 70
    # across the image the human's side says nothing: the wider end is still the hand
    sideways = _hand_blob(90)
    fix = working_hand(SkinMask(sideways, sideways, (sideways,)), MPP)
    assert fix is not None and fix.pose.axis[0] > 0.9
