"""Benchmark the scene: physics steps per second and overhead-camera frames per second.

Prints one JSON object. Side by side in one run, so the shared machine's noise cancels in
the ratios: the full tabletop scene (idle, and with the human working) against an empty
PyBullet world, and camera frames of the tabletop at 128, 160 and 256 pixels square against a
bare `getCameraImage` of an empty scene at the same sizes; and the scene with the human
working with one of its physics speed-ups undone at a time (`physics_ablations`).

    python tools/bench/bench_sim.py [--seconds 2.0] [--frames 30]
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace

import pybullet as p

import testbed.sim  # noqa: F401  (imports pybullet quietly)
from testbed.machine import describe_machine
from testbed.sim.world import PHYSICS_HZ, World
from testbed.tasks.loader import load_task

SIZES = (128, 160, 256)


def _rate(n: int, seconds: float) -> float:
    return n / seconds if seconds > 0 else float("inf")


def physics(seconds: float) -> dict:
    steps = int(seconds * PHYSICS_HZ)
    empty = p.connect(p.DIRECT)
    p.setGravity(0, 0, -9.81, physicsClientId=empty)
    t = time.perf_counter()
    for _ in range(steps):
        p.stepSimulation(physicsClientId=empty)
    empty_rate = _rate(steps, time.perf_counter() - t)
    p.disconnect(empty)
    with World.build("tabletop", seed=0) as world:
        t = time.perf_counter()
        world.step(steps)
        idle = _rate(steps, time.perf_counter() - t)
        world.human.start("place blue")
        t = time.perf_counter()
        world.step(steps)
        busy = _rate(steps, time.perf_counter() - t)
    return {"steps": steps, "empty_world_steps_per_s": round(empty_rate), "tabletop_idle_steps_per_s": round(idle),
            "tabletop_human_working_steps_per_s": round(busy),
            "realtime_factor_working": round(busy / PHYSICS_HZ, 2),
            "empty_over_tabletop_working": round(empty_rate / busy, 1)}


def ablations(seconds: float) -> dict:
    """Steps a second with the human working, measured as `physics` measures it (2 s of rest
    first, then an action), the scene as built against the scene with one of its speed-ups
    undone (README, Speed): the pair cache sorted every step (deterministicOverlappingPairs),
    or no body allowed to sleep (the hands still sleep when they rest: hand.py puts them to
    sleep itself)."""
    steps = int(seconds * PHYSICS_HZ)

    def sorted_pairs(world):
        p.setPhysicsEngineParameter(deterministicOverlappingPairs=1, physicsClientId=world.client)

    def no_sleeping(world):
        for body in world.bodies.values():
            p.changeDynamics(body.uid, -1, activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING,
                             physicsClientId=world.client)

    out = {}
    for name, undo in (("as_built", None), ("pair_cache_sorted_each_step", sorted_pairs), ("no_sleeping", no_sleeping)):
        with World.build("tabletop", seed=0) as world:
            if undo is not None:
                undo(world)
            world.step(steps)
            world.human.start("place blue")
            t = time.perf_counter()
            world.step(steps)
            out[name] = round(_rate(steps, time.perf_counter() - t))
    return {"human_working_steps_per_s": out,
            "as_built_over": {k: round(out["as_built"] / v, 2) for k, v in out.items() if k != "as_built"}}


def camera(frames: int) -> dict:
    out = {}
    task = load_task("tabletop")
    empty = p.connect(p.DIRECT)
    for size in SIZES:
        view = p.computeViewMatrix([0, 0, 2.35], [0, 0, 0.75], [0, 1, 0], physicsClientId=empty)
        proj = p.computeProjectionMatrixFOV(53, 1.0, 0.05, 5.0, physicsClientId=empty)
        t = time.perf_counter()
        for _ in range(frames):
            p.getCameraImage(size, size, view, proj, renderer=p.ER_TINY_RENDERER, physicsClientId=empty)
        bare = _rate(frames, time.perf_counter() - t)
        sized = replace(task, camera=replace(task.camera, width=size, height=size))
        with World.build(sized, seed=0) as world:
            t = time.perf_counter()
            for _ in range(frames):
                world.render()
            scene = _rate(frames, time.perf_counter() - t)
        out[f"{size}x{size}"] = {"bare_empty_scene_fps": round(bare, 1), "tabletop_fps": round(scene, 1),
                                 "tabletop_ms_per_frame": round(1000 / scene, 1),
                                 "scene_overhead_ratio": round(bare / scene, 2)}
    p.disconnect(empty)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=2.0, help="simulated seconds per physics run")
    parser.add_argument("--frames", type=int, default=30, help="frames per camera measurement")
    args = parser.parse_args()
    result = {"benchmark": "sim", "machine": describe_machine(),
              "physics": physics(args.seconds), "physics_ablations": ablations(args.seconds),
              "camera": camera(args.frames)}
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
