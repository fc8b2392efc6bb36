"""The assistive-robot benchmark: success, relative efficiency, conflicts and the arm's share,
with 95 % intervals, per task, mode and policy (a tool, not a test).

    .venv/bin/python tools/eval_assist.py --tasks cube_stacking,cube_sorting --modes symbolic,physical \\
        --policies none,random,follow,ppo=runs/ppo_cube_sorting.zip --seeds 20 --workers 2 --out runs/assist

Every episode is a job of `testbed.envs.benchmark` (the physical ones on worker processes);
each row goes to `OUT/rows.jsonl` as it finishes, and at the end `OUT/summary.json` and
`OUT/summary.md` hold the table and, per task, Kendall's tau between the symbolic and the
physical ranking of the policies by relative efficiency. A `ppo=` policy trained on another
task is used only on its own task (`PATH.json` says which). Prints one JSON object: the
summary, the rank agreement, the wall time and the machine.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from testbed.envs.benchmark import markdown, plan, rank_agreement, run, summarise  # noqa: E402
from testbed.machine import describe_machine  # noqa: E402


def _trained_for(spec: str) -> str | None:
    if not spec.startswith("ppo="):
        return None
    meta = Path(spec.removeprefix("ppo=")).with_suffix(".json")
    return json.loads(meta.read_text())["task"] if meta.exists() else None


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", default="cube_stacking,cube_sorting")
    parser.add_argument("--modes", default="symbolic,physical")
    parser.add_argument("--policies", default="none,random,follow")
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--first-seed", type=int, default=1000)
    parser.add_argument("--population", default=None)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--out", type=Path, default=Path("runs/assist"))
    args = parser.parse_args()
    tasks, modes, policies = args.tasks.split(","), args.modes.split(","), args.policies.split(",")
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    jobs = [j for j in plan(tasks, modes, policies, seeds, args.population)
            if _trained_for(j[2]) in (None, j[0])]
    # the physical episodes first: they take longest
    jobs.sort(key=lambda j: j[1] != "physical")
    args.out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    rows = []
    with open(args.out / "rows.jsonl", "w") as f:
        for row in run(jobs, args.workers):
            rows.append(row)
            f.write(json.dumps(row) + "\n")
            f.flush()
    summary = summarise(rows)
    result = {"summary": summary, "rank_agreement": rank_agreement(summary), "episodes": len(rows),
              "errors": [r for r in rows if "error" in r][:5], "wall_s": round(time.perf_counter() - started, 1),
              "machine": describe_machine(), "command": " ".join(sys.argv)}
    (args.out / "summary.json").write_text(json.dumps(result, indent=1) + "\n")
    (args.out / "summary.md").write_text(markdown(summary) + "\n")
    print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
