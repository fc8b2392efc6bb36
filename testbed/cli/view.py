"""`testbed view`: serve one task's scene to browsers; a person drives the human."""

from __future__ import annotations

import argparse

from testbed.app.loop import App
from testbed.cli._common import flag_aliases
from testbed.cli._serve import add_server_options, check_record, perception_for, recording_for, serve
from testbed.tasks.loader import load_task
from testbed.viewer.server import Viewer


def register(subparsers) -> None:
    p = subparsers.add_parser("view", help="serve a task's live scene to browsers (viser)")
    p.add_argument("--task", required=True, help="a task name or a path to a task file")
    p.add_argument("--seed", type=int, default=0, help="seed of every random draw (default 0)")
    add_server_options(p)
    p.set_defaults(func=run)
    flag_aliases(p, name_or_path="task")


def run(args: argparse.Namespace) -> int:
    task = load_task(args.task)  # a bad task is exit 2 before any port is taken
    from testbed.predict.loading import load_predictor

    load_predictor(args.predictor)  # a predictor that does not load: exit 2 before any port is taken
    check_record(args)
    viewer = Viewer(host=args.host, port=args.port, read_only=args.read_only)
    try:
        agents, meter = recording_for(args, perception_for(viewer, args.predictor))
        app = App(task.path, seed=args.seed, viewer=viewer, agents=agents, latency=meter)
    except BaseException:
        viewer.close()
        raise
    return serve(args, app, viewer)
