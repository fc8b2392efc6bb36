"""Minimum-jerk moves of a set of named joints: the arm and head motions of the robots."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from testbed.sim.motion import Motion, Phase
from testbed.sim.trajectory import min_jerk


@dataclass
class JointTargets:
    """Set-points (and their velocities) for named joints, sent to the motors every step."""

    positions: dict[str, float] = field(default_factory=dict)
    velocities: dict[str, float] = field(default_factory=dict)

    def set(self, names, values, rates=None) -> None:
        for k, name in enumerate(names):
            self.positions[name] = float(values[k])
            self.velocities[name] = float(rates[k]) if rates is not None else 0.0


@dataclass
class JointMove(Motion):
    """Move `names` from their current set-points to `goal` (or to `goal_fn()` evaluated at
    the start) in `duration` seconds along a minimum-jerk profile."""

    targets: JointTargets
    names: tuple[str, ...]
    goal: np.ndarray | None
    duration: float
    phase: Phase | None = None
    goal_fn: Callable[[], np.ndarray] | None = None

    def begin(self, now: float) -> None:
        self.t0 = now
        self.start = np.array([self.targets.positions[n] for n in self.names])
        if self.goal_fn is not None:
            self.goal = np.asarray(self.goal_fn(), float)

    def tick(self, now: float) -> bool:
        u = (now - self.t0) / self.duration if self.duration > 0 else 1.0
        s, ds = min_jerk(u)
        delta = self.goal - self.start
        rate = ds / self.duration if self.duration > 0 else 0.0
        done = u >= 1.0
        self.targets.set(self.names, self.start + s * delta, None if done else delta * rate)
        return done


@dataclass
class JointPath(Motion):
    """Track `path(t)` (joint values for `names`) for `duration` seconds: waves, swings."""

    targets: JointTargets
    names: tuple[str, ...]
    path: Callable[[float], np.ndarray]
    duration: float
    phase: Phase | None = None

    def begin(self, now: float) -> None:
        self.t0 = now

    def tick(self, now: float) -> bool:
        t = min(now - self.t0, self.duration)
        q = np.asarray(self.path(t), float)
        dq = (np.asarray(self.path(min(t + 1e-3, self.duration)), float) - q) / 1e-3
        done = now - self.t0 >= self.duration
        self.targets.set(self.names, q, None if done else dq)
        return done
