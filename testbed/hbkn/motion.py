"""Is a perceived object moving? Motion detection from tracked positions, for eq. 1.

The interest factor (attention.py) needs, at every time step, whether each perceived object
and the human moves. That is decided here from what the sensors give -- tracked positions
with noise and dropouts -- never from a simulator flag: a marker moves when the mean of its
latest samples has left the mean of its samples `window` seconds earlier by more than
`threshold` m/s times the time between them. Averaging a few samples at each end keeps the
tracker's millimetre noise far below the threshold (with 4 mm per axis, 5 samples a side and
0.05 m/s over 0.33 s, a resting marker reads as moving less than once in 10^5 samples); a
dropped sample (NaN) is skipped, and a marker with no valid sample in either group keeps
its last verdict.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import numpy as np

from testbed.errors import BadInput, Problem

THRESHOLD = 0.05  # m/s
WINDOW = 0.5  # s of samples looked at
GROUP = 5  # samples averaged at each end of the window


@dataclass
class MotionDetector:
    """Fed one position per tracker sample (`push`); `moving` is the latest verdict."""

    rate_hz: float = 30.0
    threshold: float = THRESHOLD
    window: float = WINDOW
    group: int = GROUP
    moving: bool = False
    _samples: deque = field(default_factory=deque)

    def __post_init__(self) -> None:
        for name in ("rate_hz", "threshold", "window"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise BadInput("motion detector", Problem(name, "a positive number", repr(value)))
        self._n = max(2 * self.group, int(round(self.window * self.rate_hz)))
        self._samples = deque(maxlen=self._n)

    def push(self, position) -> bool:
        p = np.asarray(position, dtype=float).reshape(3)
        self._samples.append(p)
        if len(self._samples) < self._n:
            return self.moving
        arr = np.array(self._samples)
        old, new = arr[: self.group], arr[-self.group:]
        old, new = old[~np.isnan(old).any(axis=1)], new[~np.isnan(new).any(axis=1)]
        if len(old) and len(new):
            span = (self._n - self.group) / self.rate_hz
            self.moving = bool(np.linalg.norm(new.mean(axis=0) - old.mean(axis=0)) > self.threshold * span)
        return self.moving

    def reset(self) -> None:
        self._samples.clear()
        self.moving = False
