"""`testbed render`: one overhead frame of a task's scene, and what the camera sees of it."""

from __future__ import annotations

import argparse

from testbed.cli._common import add_json, add_task, emit, output_file
from testbed.contract.png import write_png
from testbed.errors import EXIT_OK
from testbed.sim.world import World
from testbed.tasks.loader import load_task, with_camera_size


def register(subparsers) -> None:
    p = subparsers.add_parser("render", help="write one overhead camera frame of a task's scene")
    add_task(p)
    p.add_argument("--width", type=int, help="image width in pixels (default: the task's camera)")
    p.add_argument("--height", type=int, help="image height in pixels (default: the task's camera)")
    p.add_argument("--out", required=True, help="the PNG file to write")
    add_json(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    out = output_file(args.out)
    task = with_camera_size(load_task(args.task), args.width, args.height)
    camera = task.camera
    with World.build(task, seed=args.seed) as world:
        frame = world.render()
        write_png(out, frame.rgb)
        visible = frame.visible_pixels()
        params = world.camera.parameters()
    hidden = [name for name, count in visible.items() if count == 0]
    lines = [f"wrote {out} ({camera.width} x {camera.height}) of task {task.name}",
             "visible pixels: " + ", ".join(f"{n} {c}" for n, c in visible.items())]
    if hidden:
        lines.append("not visible: " + ", ".join(hidden))
    emit(args, {"task": task.name, "out": str(out), "camera": params, "visible": visible}, lines)
    return EXIT_OK
