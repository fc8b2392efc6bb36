"""The motion layer's pipeline (IRL paper, Fig. 3): frame -> skin -> pose calibration -> CNN.

Two steps per camera frame. `locate` finds the working hand in the overhead frame and says
which window of the high-resolution sensor to read for a close-up; `read_close_up` finds the
hand again in that close-up, calibrates it (its luma inside the skin mask, turned to the
neutral pose: calibration.calibrate_hand) and classifies it with both networks (the
modified one answers, the traditional one is kept beside it for comparison).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from testbed.perception.calibration import calibrate_hand
from testbed.perception.gesture_cnn import GESTURES, GestureCNN, predict
from testbed.perception.hands import HandFix, table_region, window_for, working_hand
from testbed.perception.images import balanced_luma, check_rgb, grey_world_gains
from testbed.perception.skin import SkinModel
from testbed.perception.weights_store import WEIGHTS, load_models


@dataclass(frozen=True)
class GestureReading:
    gesture: str
    confidence: float
    baseline_gesture: str  # what the traditional CNN says
    crop: np.ndarray  # the calibrated 50 x 50 hand (its luma inside the mask: calibrate_hand)


@dataclass(frozen=True)
class HandLocation:
    fix: HandFix
    gains: np.ndarray  # the overhead frame's white balance, reused for the close-up
    window_centre: tuple[float, float]  # in sensor pixels
    window_size: tuple[int, int]


@dataclass
class GestureReader:
    skin: SkinModel
    modified: GestureCNN
    traditional: GestureCNN
    sensor: int  # the high-resolution sensor's side, pixels
    distance: float  # camera height above the table, metres (from training)
    fov_deg: float

    @classmethod
    def from_weights(cls, folder: str | Path = WEIGHTS) -> GestureReader:
        models, skin, meta = load_models(folder)
        return cls(skin, models["modified"], models["traditional"], int(meta.get("sensor", 512)),
                   float(meta.get("camera_distance", 1.6)), float(meta.get("camera_fov", 53.0)))

    @property
    def sensor_focal(self) -> float:
        return self.sensor / 2 / np.tan(np.radians(self.fov_deg) / 2)

    @property
    def window_mpp(self) -> float:
        """Metres per pixel at the table in a close-up."""
        return self.distance / self.sensor_focal

    def locate(self, overview: np.ndarray, intrinsics, table_height: float,
               table_half: tuple[float, float], follow: tuple[float, float] | None = None) -> HandLocation | None:
        """The working hand in the overhead frame and the close-up window to read; `follow`: the
        last frame's hand (`hands.working_hand`)."""
        rgb = check_rgb(overview, "overhead frame")
        if getattr(self, "_region_key", None) != (rgb.shape, table_height, table_half):
            self._region = table_region(intrinsics, table_height, table_half)
            self._region_key = (rgb.shape, table_height, table_half)
        mpp = self.distance / intrinsics.focal_px
        gains = grey_world_gains(rgb)
        fix = working_hand(self.skin.segment(rgb, mpp, gains, self._region), mpp, follow=follow)
        if fix is None:
            return None
        centre, size = window_for(fix, (rgb.shape[1], rgb.shape[0]), (self.sensor, self.sensor),
                                  self.sensor_focal, self.distance)
        return HandLocation(fix, gains, centre, size)

    def read_close_up(self, close_up: np.ndarray, metres_per_pixel: float | None = None,
                      gains: np.ndarray | None = None, towards: tuple[float, float] | None = None
                      ) -> GestureReading | None:
        """The gesture of the hand nearest the middle of a close-up (None if no hand);
        `towards`: the hand's axis in the overhead frame (`HandLocation.fix.pose.axis`), which
        orients it when the close-up alone cannot (calibration.hand_pose)."""
        rgb = check_rgb(close_up, "close-up")
        mpp = metres_per_pixel or self.window_mpp
        middle = (rgb.shape[1] / 2, rgb.shape[0] / 2)
        near = working_hand(self.skin.segment(rgb, mpp, gains), mpp, middle, towards)
        if near is None:
            return None
        crop, _ = calibrate_hand(balanced_luma(rgb, gains), near.mask, mpp, towards=near.pose.axis)
        index, confidence = predict(self.modified, crop)
        baseline, _ = predict(self.traditional, crop)
        return GestureReading(GESTURES[int(index[0])], float(confidence[0]), GESTURES[int(baseline[0])], crop)
