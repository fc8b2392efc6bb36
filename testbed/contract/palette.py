"""Colours that mean the same wherever they are drawn.

A state's learned reward fills its node orange above zero and blue below, by |reward| over
the largest |reward| shown: in the browser's intent panel (`viewer/intent_diagram.py`) and in
`testbed task diagram` (`authoring/diagram.py`) alike, so one legend reads both.
"""

from __future__ import annotations

import numpy as np

NO_REWARD = (200, 200, 200)
ZERO_REWARD = (235, 235, 235)
POSITIVE_REWARD = (230, 120, 40)
NEGATIVE_REWARD = (60, 110, 210)


def reward_colour(reward: float | None, scale: float) -> tuple[int, int, int]:
    """A node's fill (RGB): orange for a reward above zero, blue below, by |reward| / scale;
    grey without one."""
    if reward is None:
        return NO_REWARD
    t = float(np.clip(reward / scale, -1.0, 1.0)) if scale > 0 else 0.0
    white = np.array(ZERO_REWARD, float)
    end = np.array(POSITIVE_REWARD if t >= 0 else NEGATIVE_REWARD, float)
    return tuple(int(v) for v in white + abs(t) * (end - white))
