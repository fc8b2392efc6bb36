"""eq. 1: the interest factor (IF) of every perceived object, the human included.

    IF(O_i) = 1                 while O_i is moving
    IF(O_i) = e^(-k1(t) / tau)  while O_i is still

k1 starts at zero, grows by one at each time step in which O_i is still and returns to zero
when O_i moves (so the IF of an object that stops decays from one with time constant tau).
The robot attends to the perceived object with the highest IF.

Input is one mapping per time step, name -> moving (bool); deciding whether something moves
(motion detection) happens elsewhere. Reading chosen for the first still step: k1 is counted
before IF is taken, so an object still at step t after moving at t-1 has k1 = 1 and
IF = e^(-1/tau) (0.819 with tau = 5); "increments by one at each time step when O_i is not
moving". A name seen for the first time starts at k1 = 0; a name no longer perceived is
forgotten (it is not an object the robot can attend to).

When several objects share the highest IF (within 1e-12) the focus is None and `leaders`
lists them: exp. 2 starts like that ("Because the IFs of both objects increased ... the
robot was confused regarding which object it should pay attention to").
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from testbed.errors import BadInput, Problem
from testbed.hbkn.constants import TAU

_TIE = 1e-12


def interest_factor(moving: bool, k1: int, tau: float = TAU) -> float:
    """eq. 1 for one object, given its still-step count k1."""
    return 1.0 if moving else math.exp(-k1 / tau)


@dataclass(frozen=True)
class AttentionStep:
    """One time step: every IF, the still counts k1, and where the attention goes."""

    interest: Mapping[str, float]
    still_steps: Mapping[str, int]
    focus: str | None
    leaders: tuple[str, ...]


@dataclass
class Attention:
    """The attention module of Fig. 1, fed one motion mapping per time step."""

    tau: float = TAU
    k1: dict[str, int] = field(default_factory=dict)

    def step(self, moving: Mapping[str, bool], source: str = "motion") -> AttentionStep:
        """Advance one time step with `moving[name]` for every perceived object."""
        if not isinstance(moving, Mapping):
            raise BadInput(source, Problem("", "a mapping of object name -> moving (true/false)", type(moving).__name__))
        problems = [
            Problem(str(name), "true or false (is the object moving?)", repr(flag))
            for name, flag in moving.items()
            if not isinstance(flag, (bool, np.bool_)) or not isinstance(name, str) or not name
        ]
        if problems:
            raise BadInput(source, problems)
        counts: dict[str, int] = {}
        interest: dict[str, float] = {}
        for name, flag in moving.items():
            counts[name] = 0 if flag else self.k1.get(name, 0) + 1
            interest[name] = interest_factor(bool(flag), counts[name], self.tau)
        self.k1 = counts
        leaders: tuple[str, ...] = ()
        if interest:
            top = max(interest.values())
            leaders = tuple(n for n, v in interest.items() if v >= top - _TIE)
        focus = leaders[0] if len(leaders) == 1 else None
        return AttentionStep(interest, dict(counts), focus, leaders)
