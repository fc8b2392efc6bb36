"""Shared fixtures: worlds that are always closed, and task files to corrupt."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from testbed.paths import PROJECT_ROOT

TASKS = PROJECT_ROOT / "tasks"


@pytest.fixture
def build_world():
    """Build worlds in a test; every one is closed afterwards."""
    from testbed.sim.world import World

    made = []

    def build(task, seed: int = 0, **kwargs):
        world = World.build(task, seed=seed, **kwargs)
        made.append(world)
        return world

    yield build
    for world in made:
        world.close()


@pytest.fixture
def task_copy(tmp_path: Path):
    """Copy a shipped task folder to a temp dir, so a test can break it."""

    def copy(name: str) -> Path:
        dest = tmp_path / name
        shutil.copytree(TASKS / name, dest)
        return dest / "task.yaml"

    return copy


@pytest.fixture
def learned_toys(tmp_path: Path):
    """An HBKN store in which participant p1 has taught the bear both toys: the ball by
    experiment 1's sequence (CBKL Po, Tch, Gr, Th), the car by WO, Pu (CBKL WO, Pu)."""
    from testbed.hbkn.reading import LearningSession
    from testbed.hbkn.store import HBKNStore

    store = HBKNStore(tmp_path)
    for obj, seq in (("ball", "Po,Pos(Tch),Neg(Pu),Neg(Gr),WB,Th,HI(Th)"), ("toy_car", "WO,Pos(Pu),Neg(Gr),HI(Pu)")):
        session = LearningSession()
        session.perceive_all(seq)
        store.save(session.hbkn, "p1", obj)
    return store


@pytest.fixture(scope="session")
def local_ray():
    """One local Ray for the session, with 2 CPUs (as CI has), on the loopback address only
    (`testbed.batch.ray_pool`): the Ray backend uses it as it finds it."""
    import logging

    from testbed.batch.ray_pool import local_ray_env

    local_ray_env()  # before Ray is imported
    import ray

    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False,
             logging_level=logging.WARNING, object_store_memory=256 * 1024 * 1024)
    yield ray
    ray.shutdown()
