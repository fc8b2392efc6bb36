"""`testbed run`: the main job. The default tabletop scene with everything in it, live in the
browser: the simulated human works through coffee making and a cube-stacking run with a wrong
step, then the script starts again."""

from __future__ import annotations

import argparse

from testbed.app.loop import App
from testbed.cli._serve import add_server_options, check_record, perception_for, recording_for, serve
from testbed.paths import tasks_dir
from testbed.tasks.scenario import load_scenario
from testbed.viewer.server import Viewer

DEMO = "tabletop/scenarios/demo.yaml"


def register(subparsers) -> None:
    p = subparsers.add_parser("run", help="the main job: the full tabletop scene, live in the browser")
    p.add_argument("--scenario", default=None, help=f"the script to play (default tasks/{DEMO})")
    add_server_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario or tasks_dir() / DEMO)
    from testbed.predict.loading import load_predictor

    load_predictor(args.predictor)  # a predictor that does not load: exit 2 before any port is taken
    check_record(args)
    viewer = Viewer(host=args.host, port=args.port, read_only=args.read_only)
    try:
        # --- the teddy bear (HBKN intention reading): its agent in the loop, its panel in the viewer
        from testbed.app.bear_agent import BearAgent
        from testbed.viewer.hbkn_panel import HBKNPanel

        viewer.add_panel(HBKNPanel(viewer))
        agents, meter = recording_for(args, perception_for(viewer, args.predictor) + [BearAgent()])
        # ---
        app = App(scenario.task.path, seed=scenario.seed, viewer=viewer, scenario=scenario, replay=True,
                  agents=agents, latency=meter)
    except BaseException:
        viewer.close()
        raise
    return serve(args, app, viewer)
