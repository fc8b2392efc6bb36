"""One camera frame turned into what the intention model needs: an `Observation`.

`Perception.observe(overview, close_up)` runs the motion layer (skin, calibration, the gesture
CNN) and the object layer on one frame and returns the gesture with its confidence and the
objects' attributes: positions, areas, the stack, the cup's content, what is in the hand.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from testbed.perception.calibration import HAND_LENGTH
from testbed.perception.hands import GRIP_LENGTH, hand_parts
from testbed.perception.objects import ObjectLayer, ObjectState
from testbed.perception.pipeline import GestureReader, GestureReading, HandLocation

#: Below this confidence the gesture is reported, but the hand's state is not trusted.
CONFIDENT = 0.6


@dataclass(frozen=True)
class Observation:
    time: float
    gesture: str | None  # None: no hand in view
    confidence: float
    baseline_gesture: str | None
    hand_pixel: tuple[float, float] | None  # the hand's centre in the overhead frame
    objects: ObjectState

    @property
    def holding(self) -> str | None:
        return self.objects.held


@dataclass
class Perception:
    """Stateful (the object layer remembers what it cannot see, and the working hand is
    followed from frame to frame): one per scene."""

    reader: GestureReader
    objects: ObjectLayer
    table_height: float
    table_half: tuple[float, float]
    hand: tuple[float, float] | None = None  # the middle of the working hand last found (pixels)

    def locate(self, overview) -> HandLocation | None:
        """Step one: the hand in the overhead frame (the one followed, `hands.working_hand`),
        and the close-up window to read."""
        location = self.reader.locate(overview.rgb, overview.intrinsics, self.table_height, self.table_half,
                                      follow=self.hand)
        if location is not None:
            self.hand = location.fix.centre
        return location

    def observe(self, overview, location: HandLocation | None, close_up=None) -> Observation:
        """Step two: the gesture from the close-up, the objects from the overhead frame."""
        reading: GestureReading | None = None
        if location is not None and close_up is not None:
            reading = self.reader.read_close_up(close_up.rgb, None, location.gains, location.fix.pose.axis)
        closed = None
        if reading is not None and reading.confidence >= CONFIDENT:
            closed = reading.gesture != "Empty"
        if location is not None:
            skin = location.fix.mask
            mpp = self.reader.distance / overview.intrinsics.focal_px
            hand, grip = hand_parts(location.fix, mpp, (HAND_LENGTH, GRIP_LENGTH))
        else:
            skin = hand = grip = np.zeros(overview.rgb.shape[:2], bool)
        state = self.objects.update(overview.rgb, overview.depth, overview.intrinsics, skin, closed, hand,
                                    reading.gesture if reading is not None else None, grip)
        return Observation(overview.time, reading.gesture if reading else None,
                           reading.confidence if reading else 0.0,
                           reading.baseline_gesture if reading else None,
                           location.fix.centre if location else None, state)
