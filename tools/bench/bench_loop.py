"""Benchmark the headless loop: simulated seconds per wall second, with and without perception.

Prints one JSON object. One scenario (default the IRL paper's Fig. 10, cube stacking), the
same seed, run twice side by side in one process, on one core (torch and OpenCV limited to
one thread):
- `physics_only`: the scenario's actions performed in the scene, the world stepped at 240 Hz,
  no camera frame rendered and no agent;
- `with_perception`: `testbed scenario run` as it runs (`run_scenario`): the camera renders
  at its rate (10 Hz: the overview and the close-up window), perception reads each frame,
  the intention model suggests; the steps' pass/fail is reported, so a fast but broken run
  shows.
Each gives the simulated seconds, the wall seconds and their ratio (the real-time factor).
Also, the renderers on this machine: PyBullet's EGL plugin (`eglRenderer`, loaded before
the bodies; on Mesa's software EGL where there is no GPU) against TinyRenderer, one 256 x 256
frame of the Panda on a plane, ms per frame; null where the plugin does not load.

    python tools/bench/bench_loop.py [--scenario tasks/cube_stacking/scenarios/fig10.yaml] [--seed 3]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))


def _one_core() -> None:
    import cv2
    import torch

    torch.set_num_threads(1)
    cv2.setNumThreads(1)


def physics_only(scenario) -> dict:
    from testbed.app.headless import SETTLE_SECONDS, Headless
    from testbed.sim.world import RobotAssist

    class Bare(Headless):
        """The scene without the camera: step the world only."""

        def _step(self) -> None:
            self.world.step()

    t = time.perf_counter()
    with Bare(scenario.task, scenario.seed, []) as run:
        run.advance(0.6)
        for step in scenario.steps:
            if step.human:
                run.perform(step.human, settle=SETTLE_SECONDS)
            elif step.robot:
                run.perform(RobotAssist.for_action(run.world.task, step.robot), settle=SETTLE_SECONDS)
        simulated = run.world.time
    wall = time.perf_counter() - t
    return {"simulated_s": round(simulated, 2), "wall_s": round(wall, 2), "realtime_factor": round(simulated / wall, 2)}


def with_perception(scenario) -> dict:
    from testbed.app.scenario_runner import run_scenario

    t = time.perf_counter()
    result = run_scenario(scenario)
    wall = time.perf_counter() - t
    return {"simulated_s": round(result.simulated_s, 2), "wall_s": round(wall, 2),
            "realtime_factor": round(result.simulated_s / wall, 2), "frames": result.frames,
            "passed": result.passed, "steps_ok": sum(s.ok for s in result.steps), "steps": len(result.steps)}


def renderers(frames: int = 10) -> dict:
    """EGL plugin against TinyRenderer on a plane and the Panda, 256 x 256 (the plugin's C
    chatter on stdout and stderr silenced, so the JSON stays the only output)."""
    import os

    sys.stdout.flush()
    saved = [os.dup(fd) for fd in (1, 2)]
    with open(os.devnull, "w") as null:
        for fd in (1, 2):
            os.dup2(null.fileno(), fd)
        try:
            return _renderers(frames)
        finally:
            for fd, copy in zip((1, 2), saved):
                os.dup2(copy, fd)
                os.close(copy)


def _renderers(frames: int) -> dict:
    import pkgutil

    import pybullet as p
    import pybullet_data

    import testbed.sim  # noqa: F401  (pybullet quietly)

    out = {}
    client = p.connect(p.DIRECT)
    try:
        loader = pkgutil.get_loader("eglRenderer")
        plugin = p.loadPlugin(loader.get_filename(), "_eglRendererPlugin", physicsClientId=client) if loader else -1
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=client)
        p.loadURDF("plane.urdf", physicsClientId=client)
        p.loadURDF("franka_panda/panda.urdf", useFixedBase=True, physicsClientId=client)
        view = p.computeViewMatrix([0, 0, 2.35], [0, 0, 0.75], [0, 1, 0], physicsClientId=client)
        projection = p.computeProjectionMatrixFOV(53, 1.0, 0.1, 5.0, physicsClientId=client)
        kinds = [("tiny_renderer_ms", p.ER_TINY_RENDERER)]
        if plugin >= 0:
            kinds.append(("egl_ms", p.ER_BULLET_HARDWARE_OPENGL))
        else:
            out["egl_ms"] = None
        for name, renderer in kinds:
            p.getCameraImage(256, 256, view, projection, renderer=renderer, physicsClientId=client)
            t = time.perf_counter()
            for _ in range(frames):
                p.getCameraImage(256, 256, view, projection, renderer=renderer, physicsClientId=client)
            out[name] = round((time.perf_counter() - t) / frames * 1000, 1)
    finally:
        p.disconnect(client)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(ROOT / "tasks/cube_stacking/scenarios/fig10.yaml"))
    parser.add_argument("--seed", type=int, default=None, help="the scenario's own seed unless given")
    args = parser.parse_args()
    _one_core()
    from dataclasses import replace

    from testbed.machine import describe_machine
    from testbed.tasks.scenario import load_scenario

    scenario = load_scenario(args.scenario)
    if args.seed is not None:
        scenario = replace(scenario, seed=args.seed)
    bare = physics_only(scenario)
    full = with_perception(scenario)
    print(json.dumps({"scenario": args.scenario, "seed": scenario.seed, "physics_only": bare,
                      "with_perception": full, "renderers_256px": renderers(),
                      "machine": describe_machine()}))


if __name__ == "__main__":
    main()
