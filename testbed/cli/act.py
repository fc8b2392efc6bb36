"""`testbed act`: the simulated human performs actions; one overhead frame after each."""

from __future__ import annotations

import argparse

from testbed.cli._common import add_json, add_task, emit, output_dir
from testbed.contract.png import write_png
from testbed.errors import EXIT_OK, BadInput, Problem
from testbed.sim.world import World
from testbed.tasks.loader import load_task


def register(subparsers) -> None:
    p = subparsers.add_parser("act", help="run human actions in a task's scene, a frame after each")
    add_task(p)
    p.add_argument("--actions", required=True, help='comma-separated actions, e.g. "place blue, place green"')
    p.add_argument("--out", required=True, help="folder for the frames (created if missing)")
    add_json(p)
    p.set_defaults(func=run)


def parse_actions(text: str, vocabulary) -> list[str]:
    names = [" ".join(a.split()) for a in text.split(",") if a.strip()]
    if not names:
        raise BadInput("--actions", Problem("", "one or more comma-separated actions", repr(text)))
    unknown = [n for n in names if n not in vocabulary]
    if unknown:
        raise BadInput("--actions", Problem("", f"actions of the task ({', '.join(vocabulary)})",
                                            ", ".join(repr(n) for n in unknown)))
    return names


def run(args: argparse.Namespace) -> int:
    task = load_task(args.task)
    names = parse_actions(args.actions, task.actions)
    out = output_dir(args.out)
    frames, done = [], []
    from testbed.app.rules import with_rules

    with with_rules(World.build(task, seed=args.seed)) as world:
        first = out / "00_start.png"
        write_png(first, world.render().rgb)
        frames.append(str(first))
        for k, name in enumerate(names, start=1):
            start = world.time
            world.perform(name)
            state = world.task_state()
            path = out / f"{k:02d}_{name.replace(' ', '_')}.png"
            write_png(path, world.render().rgb)
            frames.append(str(path))
            done.append({"action": name, "start": round(start, 4), "end": round(world.time, 4),
                         "held": state.held, "contents": state.contents, "stack": list(state.stack),
                         "off_table": list(state.off_table), "frame": str(path)})
    lines = [f"{d['action']:<18} {d['start']:7.2f}-{d['end']:7.2f} s  stack {d['stack'] or '-'}  "
             f"contents {d['contents'] or '-'}" for d in done]
    lines.append(f"wrote {len(frames)} frames to {out}")
    emit(args, {"task": task.name, "seed": args.seed, "actions": done, "frames": frames}, lines)
    return EXIT_OK
