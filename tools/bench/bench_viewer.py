"""Benchmark the viewer: pose updates and bytes per second delivered to 1 and to 10 clients,
and the loop's frame rate with and without the viewer attached, side by side in one run.

Clients are headless viser probes (testbed/viewer/probe.py) in a separate process, as
browsers would be: they receive exactly what a browser would, and their decoding does not
share the loop's interpreter. The scene is the full tabletop with the main job's script.

    python tools/bench/bench_viewer.py [--seconds 6] [--ticks 400] [--rounds 8]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import subprocess
import sys
import time

from testbed.app.loop import LOOP_HZ, App
from testbed.machine import describe_machine
from testbed.paths import tasks_dir
from testbed.tasks.scenario import load_scenario
from testbed.viewer.server import Viewer

DEMO = tasks_dir() / "tabletop" / "scenarios" / "demo.yaml"


def _clients(url: str, n: int, seconds: float) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "testbed.viewer.probe", url, str(n), str(seconds)],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)


def delivery(clients: int, seconds: float) -> dict:
    """The real-time loop serving `clients` browsers: what each receives per second."""
    viewer = Viewer(port=0)
    app = App("tabletop", viewer=viewer, scenario=load_scenario(DEMO))
    proc = _clients(viewer.url, clients, seconds)
    try:
        while proc.poll() is None:
            app.run(max_steps=app.world.step_count + 8, realtime=True)
        return json.loads(proc.stdout.read())
    finally:
        app.close()
        viewer.close()


def loop_rate(ticks: int, rounds: int = 4) -> dict:
    """Unpaced loop ticks per second with the viewer attached (one client connected, in
    another process) and without, in alternating blocks so drift on the shared machine
    falls on both alike."""
    viewer = Viewer(port=0)
    served = App("tabletop", viewer=viewer, scenario=load_scenario(DEMO))
    bare = App("tabletop", viewer=None, scenario=load_scenario(DEMO))
    proc = _clients(viewer.url, 1, 3600)
    try:
        while viewer.clients() < 1:
            served.tick(1 / LOOP_HZ)
            time.sleep(0.05)
        for _ in range(60):  # let the client finish loading the scene
            served.tick(1 / LOOP_HZ)
        spent = {"with_viewer": 0.0, "without_viewer": 0.0}
        block = max(1, ticks // rounds)
        for _ in range(rounds):
            for label, app in (("without_viewer", bare), ("with_viewer", served)):
                t0 = time.perf_counter()
                for _ in range(block):
                    app.tick(1 / LOOP_HZ)
                spent[label] += time.perf_counter() - t0
    finally:
        proc.kill()
        served.close()
        bare.close()
        viewer.close()
    rates = {label: block * rounds / seconds for label, seconds in spent.items()}
    return {"ticks_each": block * rounds, **{f"{k}_ticks_per_s": round(v, 1) for k, v in rates.items()},
            "viewer_cost_fraction": round(1 - rates["with_viewer"] / rates["without_viewer"], 3)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=6.0)
    parser.add_argument("--ticks", type=int, default=400)
    parser.add_argument("--rounds", type=int, default=8)
    args = parser.parse_args()
    with contextlib.redirect_stdout(sys.stderr):
        result = {"benchmark": "viewer",
                  "machine": describe_machine(),
                  "delivery": [delivery(n, args.seconds) for n in (1, 10)],
                  "loop": loop_rate(args.ticks, args.rounds)}
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
