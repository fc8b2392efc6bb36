"""Perception noise at the reading level: a frame's reading replaced, at a seeded rate, by a wrong one.

What it garbles are the things the intention models read (a random other stack of the
stackable props, a random content of the containers, random areas of the located props and
a random held prop), so that a model's tolerance of perception errors can be measured
(`testbed scenario run --perception-noise`, `testbed sweep`, `testbed evaluate --noise`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from testbed.intent.scene_reading import SceneReading
from testbed.intent.task_model import TaskModel


@dataclass
class ReadingNoise:
    """Replaces a frame's reading, at `rate`, by a wrong one (seeded). What it garbles are the
    things the models read: the stack of `stackables`, the content of `containers`, the area of
    `located` props, and what the hand holds."""

    rate: float
    seed: int = 0
    stackables: tuple[str, ...] = ()
    containers: tuple[str, ...] = ()
    located: tuple[str, ...] = ()
    contents: tuple[str, ...] = ("empty",)  # what a container can hold: empty and the task's substances
    corrupted: int = 0
    rng: np.random.Generator = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not 0.0 <= self.rate <= 1.0:
            raise ValueError(f"noise rate {self.rate} not in [0, 1]")
        self.rng = np.random.default_rng(self.seed)

    def watch(self, models: tuple[TaskModel, ...], contents: tuple[str, ...] = ("empty",)) -> None:
        """Garble what these models read; a garbled container holds one of `contents`."""
        self.contents = contents
        self.stackables = tuple(sorted({m for model in models for f in model.features for m in f.members}))
        self.containers = tuple(sorted({f.of for model in models for f in model.features if f.kind == "content"}))
        self.located = tuple(sorted({f.of for model in models for f in model.features if f.kind == "area"}))

    def __call__(self, reading: SceneReading) -> SceneReading:
        if self.rng.random() >= self.rate:
            return reading
        self.corrupted += 1
        props = sorted(reading.areas)
        cubes = [p for p in props if p in self.stackables]
        k = int(self.rng.integers(0, len(cubes) + 1)) if cubes else 0
        stack = tuple(self.rng.permutation(cubes)[:k]) if cubes else reading.stack
        held = [None, *props][int(self.rng.integers(0, len(props) + 1))]
        content = self.contents[int(self.rng.integers(0, len(self.contents)))]
        areas = dict(reading.areas)
        for prop in self.located:
            if prop in areas:
                areas[prop] = ("inside", "outside")[int(self.rng.integers(0, 2))]
        contents = {c: content for c in self.containers}
        return SceneReading(reading.time, reading.gesture, held, areas, stack, contents, reading.positions)
