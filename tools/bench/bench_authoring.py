"""Benchmark: recording and compiling each task, on one process and on two, side by side.

    .venv/bin/python tools/bench/bench_authoring.py [--tasks table_setting,cube_stacking,coffee_making]
        [--trials 100] [--demonstrations all|learn_from] [--out DIR] [--keep]

For each task and demonstration, the same seeded trials are recorded twice, into two fresh
folders: by this process, then by two worker processes (`testbed.authoring.record` on
testbed.batch's serial and processes pools, what `testbed task record --jobs N` runs). Reported: wall time and simulated time of each, trials a minute, the
speed-up, and whether the two files are byte for byte the same (they must be: the same seed
gives the same file whatever the number of workers). Then the compile of each recording
(`testbed.intent.compiled`: tracking every trial's frames, counting P, the IRL LP and the
frequency baseline) is timed. `--keep` leaves the recordings in --out. Prints one JSON object.
Not a test: 100 trials of a task take the better part of an hour on one core.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from testbed.authoring.record import plan_jobs, record  # noqa: E402
from testbed.batch.backends import make_pool  # noqa: E402
from testbed.intent.compiled import compile_demonstration  # noqa: E402
from testbed.intent.task_model import models_of  # noqa: E402
from testbed.machine import describe_machine  # noqa: E402
from testbed.tasks.loader import load_task  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", default="table_setting,cube_stacking,coffee_making")
    ap.add_argument("--trials", type=int, default=100)
    ap.add_argument("--demonstrations", choices=("all", "learn_from"), default="all")
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--keep", action="store_true")
    args = ap.parse_args(argv)
    out = args.out or Path(tempfile.mkdtemp(prefix="bench_authoring_"))
    rows = []
    for name in args.tasks.split(","):
        task = load_task(name)
        for model in models_of(task):
            demos = list(model.demonstrations) if args.demonstrations == "all" else [model.learn_from]
            for demo in demos:
                jobs = plan_jobs(task, model, demo, args.trials, seed=0)
                row = {"task": name, "demonstration": demo, "trials": args.trials,
                       "actions": sum(len(j.actions) for j in jobs)}
                files = {}
                for workers in (1, 2):
                    folder = out / name / f"{workers}_process"
                    folder.mkdir(parents=True, exist_ok=True)
                    final = folder / f"{demo}.jsonl.gz"
                    final.unlink(missing_ok=True)
                    pool = (lambda w=workers: make_pool("processes" if w > 1 else "serial", w))
                    result = record(jobs, final, pool, force=True)
                    files[workers] = final
                    row[f"record_{workers}_process_s"] = round(result.seconds, 1)
                    row[f"trials_per_minute_{workers}_process"] = round(60 * args.trials / result.seconds, 2)
                    row["simulated_s"] = round(result.sim_seconds, 1)
                    row[f"failed_{workers}_process"] = len(result.failed)
                    print(json.dumps(row), file=sys.stderr, flush=True)
                row["speed_up"] = round(row["record_1_process_s"] / row["record_2_process_s"], 3)
                row["same_file"] = files[1].read_bytes() == files[2].read_bytes()
                # compile from the recording, in a scratch copy of the task folder
                scratch = out / name / "task"
                if scratch.exists():
                    shutil.rmtree(scratch)
                shutil.copytree(Path(task.path).parent, scratch, ignore=shutil.ignore_patterns("compiled"))
                shutil.copy(files[2], scratch / "demonstrations" / f"{demo}.jsonl.gz")
                copy = load_task(scratch)
                copy_model = next(m for m in models_of(copy) if m.name == model.name)
                started = time.perf_counter()
                compiled, _ = compile_demonstration(copy_model, demo, "recorded", force=True)
                row["compile_s"] = round(time.perf_counter() - started, 2)
                row["differences"] = list(compiled.differences)
                rows.append(row)
                print(json.dumps(row), file=sys.stderr, flush=True)
    if not args.keep and args.out is None:
        shutil.rmtree(out, ignore_errors=True)
    print(json.dumps({"benchmark": "record and compile each task, one process against two", "rows": rows,
                      "machine": describe_machine()}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
