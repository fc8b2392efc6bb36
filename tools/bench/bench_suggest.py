"""Benchmark: suggestion latency per camera frame, beside the perception that feeds it.

    .venv/bin/python tools/bench/bench_suggest.py [--scenario tasks/cube_stacking/scenarios/fig10.yaml]

Plays the scenario in the real scene (headless) and times, for every camera frame, the
perception agent (hand, close-up render, gesture CNN, object layer) and the intention agent
(Observation -> SceneReading -> state tracker -> policy lookup -> suggestion text) side by
side in the same run. The latency a user sees from a frame to its suggestion is their sum.
Prints one JSON object (milliseconds). Not a test.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from testbed.app.headless import Headless
from testbed.app.intent_agent import IntentAgent
from testbed.app.perception_agent import PerceptionAgent
from testbed.machine import describe_machine
from testbed.paths import tasks_dir
from testbed.tasks.scenario import load_scenario


class Timed:
    """Wraps an agent's on_frame with a timer (the rest passes through)."""

    def __init__(self, agent, after=None):
        self.agent, self.after, self.ms = agent, after, []

    def __getattr__(self, name):
        return getattr(self.agent, name)

    def on_frame(self, frame) -> None:
        t = time.perf_counter()
        self.agent.on_frame(frame)
        if self.after is not None:
            self.after()
        self.ms.append(1e3 * (time.perf_counter() - t))


def stats(ms: list[float]) -> dict:
    a = np.asarray(ms[1:])  # the first frame pays for warm-up
    return {"frames": int(a.size), "median_ms": round(float(np.median(a)), 3),
            "p95_ms": round(float(np.percentile(a, 95)), 3), "max_ms": round(float(a.max()), 3)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default=str(tasks_dir() / "cube_stacking/scenarios/fig10.yaml"))
    args = ap.parse_args(argv)
    scenario = load_scenario(args.scenario)
    perception = PerceptionAgent()
    intent = IntentAgent(perception)
    tp = Timed(perception)
    ti = Timed(intent, after=intent.suggestion)  # the suggestion as the viewer asks for it
    with Headless(scenario.task, scenario.seed, [tp, ti]) as run:
        for step in scenario.steps:
            if step.human:
                run.perform(step.human)
    p, i = stats(tp.ms), stats(ti.ms)
    print(json.dumps({"benchmark": "suggestion latency per frame", "scenario": scenario.name,
                      "perception": p, "intent": i,
                      "intent_share_of_frame": round(i["median_ms"] / (p["median_ms"] + i["median_ms"]), 4),
                      "machine": describe_machine()}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
