"""The object layer's wrong frames in the perception benchmark's scripted runs, one by one.

    python tools/trace_object_layer.py TASK [--fault NAME=LEVEL] [--seeds 0,1,2]

`tools/bench/bench_perception.py` scores every 10 Hz frame of a task's scripted run (its RUNS)
against ground truth and gives the shares right; this prints, for the same runs, each frame
whose stack, cup content or held prop is wrong: when, during which action, and what was read
beside the truth (gesture included). One JSON object: per seed, the frames and the wrong ones.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "bench"))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bench_perception import RUNS, object_layer_run  # noqa: E402

from testbed.errors import BadInput  # noqa: E402
from testbed.perception.faults import parse_faults  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("task", choices=sorted(RUNS))
    parser.add_argument("--fault", default=None, help="one image fault and its level, as NAME=LEVEL (default: none)")
    parser.add_argument("--seeds", default="0,1,2", help="comma-separated run seeds (the bench's are 0,1,2)")
    args = parser.parse_args()
    fault, level = None, 0.0
    if args.fault:
        try:
            levels = parse_faults([args.fault])
        except BadInput as error:
            parser.error(str(error))
        if len(levels) != 1:
            parser.error(f"--fault: one fault, as NAME=LEVEL, not {args.fault!r}")
        (fault, level), = levels.items()
    out = {"task": args.task, "fault": args.fault, "runs": {}}
    for seed in (int(s) for s in args.seeds.split(",")):
        wrong: list = []
        scores = object_layer_run(args.task, seed, fault, level, wrong=wrong)
        out["runs"][seed] = {"frames": scores["frames"], "wrong": wrong}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
