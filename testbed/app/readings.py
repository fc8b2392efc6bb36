"""Perception's `Observation` as the intent layer's `SceneReading` (the one place they meet)."""

from __future__ import annotations

from testbed.intent.scene_reading import SceneReading
from testbed.perception.observation import Observation


def reading_from(observation: Observation, keep: tuple[str, ...] | None = None) -> SceneReading:
    """The reading of one observation; `keep` limits the positions carried (None: all)."""
    objects = observation.objects
    positions = objects.positions if keep is None else {
        k: v for k, v in objects.positions.items() if k in keep or k == objects.held}
    return SceneReading(observation.time, observation.gesture, objects.held, dict(objects.areas),
                        tuple(objects.stack), objects.cup_content,
                        {k: tuple(float(x) for x in v) for k, v in positions.items()},
                        None if observation.hand_pixel is None else tuple(map(float, observation.hand_pixel)))
