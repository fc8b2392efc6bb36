"""The same seed gives the same poses, bit for bit, over a whole task; another seed varies."""

from __future__ import annotations

import numpy as np

from testbed.sim.world import World

TASK = ["place blue", "place green", "place red", "stop"]


def _trace(seed: int) -> np.ndarray:
    rows = []
    with World.build("cube_stacking", seed=seed) as world:
        for name in TASK:
            world.human.start(name)
            while world.human.busy:
                world.step()
                if world.step_count % 40 == 0:
                    snap = world.snapshot()
                    rows.append(np.concatenate([np.r_[link.position, link.orientation]
                                                for body in snap.bodies.values()
                                                for link in body.links.values()]))
    return np.array(rows)


def test_same_seed_same_poses_bit_for_bit_and_another_seed_differs():
    first, second, other = _trace(11), _trace(11), _trace(12)
    assert first.shape == second.shape
    assert np.array_equal(first, second)
    n = min(len(first), len(other))
    assert not np.array_equal(first[:n], other[:n])
