"""What `testbed view` and `testbed run` share: the server options and the serving loop."""

from __future__ import annotations

import argparse
import signal
import sys
from pathlib import Path

from testbed.cli._common import emit
from testbed.viewer.server import DEFAULT_HOST
from testbed.viewer.state import SPEED_RANGE


def _speed(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not SPEED_RANGE[0] <= value <= SPEED_RANGE[1]:
        raise argparse.ArgumentTypeError(f"a multiple of real time from {SPEED_RANGE[0]} to {SPEED_RANGE[1]}, "
                                         f"got {text!r}")
    return value


def add_server_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--host", default=DEFAULT_HOST,
                        help=f"address to serve on (default {DEFAULT_HOST}: this machine only; "
                             "0.0.0.0 serves every machine that can reach this one)")
    parser.add_argument("--port", type=int, default=8080, help="port (default 8080; 0 picks a free one)")
    parser.add_argument("--read-only", action="store_true", help="hide the controls (for audiences)")
    parser.add_argument("--steps", type=int, default=None, help="exit after this many physics steps")
    parser.add_argument("--speed", type=_speed, default=1.0,
                        help=f"the scene's pace, a multiple of real time ({SPEED_RANGE[0]} to {SPEED_RANGE[1]}; "
                             "default 1): below 1 gives a person in the seat time to think")
    parser.add_argument("--record", type=Path, default=None, metavar="DIR",
                        help="write each person's session in the seat to DIR/sessions/ (inputs, perception's "
                             "readings, tracked steps, suggestions, latency); one that carries out a "
                             "demonstrated task also to DIR/demonstrations/ for `task compile --include-sessions`")
    parser.add_argument("--json", action="store_true", help="print one JSON summary when it exits")
    parser.add_argument("--predictor", default="irl", metavar="PREDICTOR",
                        help="who suggests: irl (default), frequency, markov, bayes, gru, oracle, uniform, "
                             "package.module:Class or path/to/file.py:Class")


def perception_for(viewer, predictor: str = "irl") -> list:
    """The perception agent (gestures and the object layer from the camera) and the intention
    agent that reads it (with `predictor` suggesting), their panels added to the viewer: every
    served scene has them."""
    from testbed.app.perception_agent import PerceptionAgent
    from testbed.viewer.perception_panel import PerceptionPanel

    viewer.add_panel(PerceptionPanel())
    perception = PerceptionAgent()
    return [perception] + intention_for(viewer, perception, predictor)


def intention_for(viewer, perception, predictor: str = "irl") -> list:
    """The intention agent (MDP states from perception, the predictor's suggestion, robot
    assists to approve), its diagram panel added to the viewer."""
    from testbed.app.intent_agent import IntentAgent
    from testbed.viewer.intent_panel import IntentPanel

    viewer.add_panel(IntentPanel())
    return [IntentAgent(perception, predictor)]


def check_record(args: argparse.Namespace) -> None:
    """A `--record` folder that cannot be written is exit 2 before any port is taken."""
    if args.record is None:
        return
    from testbed.errors import BadInput, Problem

    try:
        (args.record / "sessions").mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise BadInput(args.record, Problem("--record", "a folder the sessions can be written to", str(err))) from None


def recording_for(args: argparse.Namespace, agents: list) -> tuple[list, object]:
    """The agents with the session recorder after them where `--record` asks for it, and the
    latency meter the app and the recorder share."""
    from testbed.app.latency import LatencyMeter
    from testbed.app.perception_agent import PerceptionAgent

    meter = LatencyMeter()
    if args.record is None:
        return agents, meter
    from testbed.app.intent_agent import IntentAgent
    from testbed.app.session_recorder import SessionRecorder

    check_record(args)
    perception = next(a for a in agents if isinstance(a, PerceptionAgent))
    intent = next((a for a in agents if isinstance(a, IntentAgent)), None)
    from testbed.batch.code_digest import code_digest

    return agents + [SessionRecorder(args.record, perception, intent, meter, code_digest())], meter


def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt


def serve(args: argparse.Namespace, app, viewer) -> int:
    """Print where to look, tick until interrupted (or --steps), then say what happened."""
    app.speed = args.speed
    print(f"testbed: serving {app.task_name} at {viewer.url}", file=sys.stderr, flush=True)
    if viewer.seat_url is not None:  # the invited browser's address, a new token at every start
        print(f"seat: {viewer.seat_url}", file=sys.stderr, flush=True)
    if args.record is not None:
        print(f"testbed: recording each session in the seat to {args.record}", file=sys.stderr, flush=True)
    if args.host not in ("127.0.0.1", "localhost", "::1"):
        print(f"testbed: listening on {args.host}: any machine that can reach this one can watch"
              + ("" if args.read_only else " and drive the scene"), file=sys.stderr, flush=True)
    signal.signal(signal.SIGTERM, _interrupt)  # a polite kill ends as Ctrl-C does: sessions closed, summary said
    try:
        app.run(max_steps=args.steps)
    except KeyboardInterrupt:
        pass
    finally:
        world = app.world
        summary = {"task": app.task_name, "url": viewer.url, "steps": world.step_count,
                   "time": round(world.time, 3), "ticks": app.stats.ticks, "clients": viewer.clients(),
                   "stack": list(world.task_state().stack), "contents": world.task_state().contents,
                   "latency": app.latency.summary()}
        recorders = [a for a in app.agents if type(a).__name__ == "SessionRecorder"]
        app.close()
        viewer.close()
        if recorders:
            summary["sessions"] = [str(p) for r in recorders for p in r.written]
    emit(args, summary, [f"served {summary['steps']} steps ({summary['time']} s) of {summary['task']}"])
    return 0
