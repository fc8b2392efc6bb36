"""`testbed run`: the main job. The default tabletop scene with everything in it, the simulated
human working through coffee making and a cube-stacking run with a wrong step.

Until the browser viewer lands this runs headless and writes the overhead frames, at the
camera's rate, into a folder.
"""

from __future__ import annotations

import argparse

from testbed.cli._common import add_json, emit, output_dir, write_png
from testbed.errors import EXIT_OK
from testbed.paths import tasks_dir
from testbed.sim.world import World
from testbed.tasks.scenario import load_scenario

DEMO = "tabletop/scenarios/demo.yaml"


def register(subparsers) -> None:
    p = subparsers.add_parser("run", help="the main job: the full tabletop scene at work")
    p.add_argument("--scenario", default=None, help=f"the script to play (default tasks/{DEMO})")
    p.add_argument("--steps", type=int, default=None, help="stop after this many physics steps")
    p.add_argument("--out", default="out/run", help="folder for the frames (default out/run)")
    add_json(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario or tasks_dir() / DEMO)
    out = output_dir(args.out)
    written: list[str] = []

    def save(frame) -> None:
        path = out / f"frame_{len(written):05d}.png"
        write_png(path, frame.rgb)
        written.append(str(path))

    with World.build(scenario.task, seed=scenario.seed) as world:
        performed = []
        limit = args.steps
        for step in scenario.steps:
            if step.human is None:
                continue
            if limit is not None and world.step_count >= limit:
                break
            world.human.start(step.human)
            while world.human.busy and (limit is None or world.step_count < limit):
                world.step()
                if world.camera.due(world.time):
                    save(world.render())
            performed.append(step.human)
        state = world.task_state()
        summary = {"task": scenario.task.name, "scenario": scenario.path, "steps": world.step_count,
                   "time": round(world.time, 3), "actions": performed, "frames": len(written),
                   "out": str(out), "stack": list(state.stack), "contents": state.contents}
    lines = [f"ran {len(performed)} actions of {scenario.name} in {summary['time']} s of simulated time",
             f"stack {summary['stack']}, contents {summary['contents']}",
             f"wrote {len(written)} frames to {out}"]
    emit(args, summary, lines)
    return EXIT_OK
