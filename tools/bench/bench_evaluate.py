"""Benchmark: `testbed evaluate` of the seven shipped predictors on the three manipulation tasks.

    .venv/bin/python tools/bench/bench_evaluate.py [--workers 2] [--folds 5] [--noise 0,0.1] [--compare serial]

Five folds, the symbolic wrong-step suites, two noise levels: every job of
`testbed evaluate --predictors irl,frequency,markov,bayes,gru,oracle,uniform --tasks
coffee_making,cube_stacking,table_setting --folds 5 --noise 0,0.1 --jobs 2`, run through
`testbed.evaluate.runner.evaluate` into a fresh folder on worker processes (their imports and
the recordings' tracking count, as they would for a user: the recordings are read, not
re-simulated). Reported: the wall time, the jobs, each predictor's top-1 over every task per
noise level, and, with `--compare B`, whether backend B gives the same rows (it must). Prints one JSON object, the machine included. Not a test.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from testbed.batch.backends import make_pool  # noqa: E402
from testbed.evaluate.jobs import plan_jobs  # noqa: E402
from testbed.evaluate.runner import evaluate  # noqa: E402
from testbed.machine import describe_machine  # noqa: E402

PREDICTORS = ["irl", "frequency", "markov", "bayes", "gru", "oracle", "uniform"]
TASKS = ["coffee_making", "cube_stacking", "table_setting"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--folds", type=int, default=5)
    parser.add_argument("--noise", default="0,0.1")
    parser.add_argument("--compare", default=None, help="also run on this backend and compare the rows")
    args = parser.parse_args()
    noises = tuple(float(x) for x in args.noise.split(","))
    jobs = plan_jobs(PREDICTORS, TASKS, noises, args.folds, 0)
    report = {"benchmark": "testbed evaluate: 7 predictors x 3 tasks x folds + suites x noise levels",
              "jobs": len(jobs), "folds": args.folds, "noise": list(noises), "workers": args.workers}
    with tempfile.TemporaryDirectory(prefix="bench-evaluate-") as tmp:
        started = time.perf_counter()
        result = evaluate(jobs, Path(tmp) / "processes", lambda: make_pool("processes", args.workers))
        report["wall_s"] = round(time.perf_counter() - started, 1)
        report["failed"] = result.failed
        report["errors"] = sorted({r["error"] for r in result.rows if r.get("error")})
        report["top1_overall"] = {}
        for r in result.board:
            if r["task"] == "all":
                report["top1_overall"].setdefault(r["predictor"], {})[str(r["noise"])] = r["top1"]["value"]
        if args.compare:
            started = time.perf_counter()
            other = evaluate(jobs, Path(tmp) / args.compare, lambda: make_pool(args.compare, args.workers))
            report[f"{args.compare}_wall_s"] = round(time.perf_counter() - started, 1)
            report[f"same_rows_as_{args.compare}"] = other.rows == result.rows and other.board == result.board
    report["machine"] = describe_machine()
    print(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
