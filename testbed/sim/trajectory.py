"""Smooth point-to-point trajectories: the minimum-jerk profile of human reaching movements.

Flash & Hogan (1985): s(u) = 10u^3 - 15u^4 + 6u^5 for u = t/T in [0, 1], zero velocity and
acceleration at both ends. Interpolating joint-space set-points with it gives the bell-shaped
speed profile of a human hand, which the PD joint motors then track.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def min_jerk(u: float) -> tuple[float, float]:
    """Progress s(u) and its derivative ds/du for u in [0, 1] (clipped)."""
    u = min(max(u, 0.0), 1.0)
    s = u ** 3 * (10 - 15 * u + 6 * u * u)
    ds = 30 * u * u * (1 - u) ** 2
    return s, ds


@dataclass(frozen=True)
class Segment:
    """A straight minimum-jerk move from `start` to `goal` (any vector) over `duration` s."""

    start: np.ndarray
    goal: np.ndarray
    duration: float

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Set-point and its velocity `t` seconds into the segment."""
        if self.duration <= 0:
            return self.goal.copy(), np.zeros_like(self.goal)
        s, ds = min_jerk(t / self.duration)
        delta = self.goal - self.start
        return self.start + s * delta, delta * ds / self.duration


def wrap_near(angle: float, reference: float) -> float:
    """`angle` shifted by whole turns to lie within pi of `reference` (no 2-pi jumps)."""
    return reference + (angle - reference + np.pi) % (2 * np.pi) - np.pi
