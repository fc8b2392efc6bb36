"""`testbed evaluate`, run: every job on a pool, the rows kept as they come, the leaderboard and its figures.

Files in the output folder:

- `rows.jsonl`: one line per finished job (the job, and its per-episode or per-case rows),
  appended as jobs finish: an interrupted evaluation resumes from it, running only the jobs
  without a line (a job is keyed by everything it was made from, the predictor's source
  digest included: an edited predictor file is evaluated again). Each line carries the digest
  of the code that made it (`code`, `testbed.batch.code_digest`): lines another version of
  the testbed made are refused, with how many, rather than mixed in (`force` runs every job
  again);
- `leaderboard.md`, `leaderboard.json`: one row per predictor, task and noise level
  (`leaderboard.py`), the same whichever backend ran the jobs and in whatever order they
  finished (the rows are sorted by job first);
- `top1_against_noise.png` (top-1 over every task, per predictor, against the noise level) and
  `recall_against_false_alarms.png` (each predictor's correction recall against its false
  alarms, over every task, at the lowest noise level).

One evaluation at a time writes a folder: it holds `out/.lock` (`testbed.batch.folder_lock`)
from before it reads `rows.jsonl` to after the figures; a second one is refused, naming the
process that holds it.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from testbed.batch import folder_lock
from testbed.batch.code_digest import code_digest, made_by
from testbed.batch.pool import Pool
from testbed.batch.scheduler import run_jobs
from testbed.errors import BadInput, Problem
from testbed.evaluate import leaderboard
from testbed.evaluate.jobs import EvalJob, run_job
from testbed.report import charts

ROWS = "rows.jsonl"


@dataclass
class Evaluation:
    jobs: int
    ran: int
    kept: int
    board: list[dict]
    rows: list[dict]
    out: Path
    seconds: float
    failed: list[str] = field(default_factory=list)  # jobs whose worker died or timed out
    files: dict[str, str] = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {"jobs": self.jobs, "ran": self.ran, "kept": self.kept, "seconds": round(self.seconds, 1),
                "failed": self.failed, "files": self.files, "leaderboard": self.board}


def _key(head: dict) -> tuple:
    return tuple(head[k] for k in ("predictor", "digest", "model", "demonstration", "noise", "kind", "fold",
                                   "folds", "seed", "train", "test"))


def _read(path: Path) -> dict[tuple, dict]:
    done = {}
    if path.exists():
        for line in path.read_text().splitlines():
            try:
                entry = json.loads(line)
                done[_key(entry["job"])] = entry
            except (json.JSONDecodeError, KeyError, TypeError):
                continue  # a line cut short by an interrupt
    return done


def evaluate(jobs: list[EvalJob], out: Path, pool: Callable[[], Pool], force: bool = False,
             progress: Callable[[int, int], None] | None = None) -> Evaluation:
    """Run the jobs without a line in `out/rows.jsonl` (every job with `force`) on the pool
    `pool()` makes, holding the folder's lock throughout, and write the leaderboard and figures."""
    out.mkdir(parents=True, exist_ok=True)
    with folder_lock.hold(folder_lock.lock_of(out)):
        return _evaluate(jobs, out, pool, force, progress)


def _evaluate(jobs: list[EvalJob], out: Path, pool: Callable[[], Pool], force: bool,
              progress: Callable[[int, int], None] | None) -> Evaluation:
    started = time.perf_counter()
    path = out / ROWS
    code = code_digest()
    done = {} if force else _read(path)
    wanted = {job.key: job for job in jobs}
    kept = {k: v for k, v in done.items() if k in wanted}
    other = [v.get("code") for v in kept.values() if v.get("code") != code]
    if other:
        raise BadInput(path, Problem("", f"lines made by this code ({code}) to reuse: the evaluation would have "
                                         f"reused {len(other)} job(s) made by other code (pass `force` to run every "
                                         "job again, or give another `out`)",
                                     f"{len(other)} line(s) with {made_by(other)}"))
    todo = [job for job in jobs if job.key not in kept]
    if force or not path.exists():
        path.write_text("".join(json.dumps(v, sort_keys=True) + "\n" for v in kept.values()))
    failed: list[str] = []
    if progress is not None:
        progress(len(kept), len(jobs))
    if todo:
        with path.open("a") as f:
            for outcome in run_jobs(pool(), run_job, todo):
                job = outcome.job
                if outcome.ok:
                    entry = {"job": job.head(), "rows": outcome.value, "code": code}
                    f.write(json.dumps(entry, sort_keys=True) + "\n")
                    f.flush()
                    kept[job.key] = entry
                else:
                    failed.append(f"{job.predictor} {job.model} noise {job.noise:g} {job.kind} {job.fold}: "
                                  f"{outcome.error}")
                if progress is not None:
                    progress(len(kept), len(jobs))
    rows = [row for key in sorted(kept) for row in kept[key]["rows"]]
    board = leaderboard.summarise(rows)
    md, js = leaderboard.write(board, out)
    files = {"rows": str(path), "markdown": str(md), "json": str(js), **_figures(board, out)}
    return Evaluation(len(jobs), len(todo), len(jobs) - len(todo), board, rows, out,
                      time.perf_counter() - started, failed, files)


def _figures(board: list[dict], out: Path) -> dict[str, str]:
    overall = [r for r in board if r["task"] == "all" and not r.get("error") and r["population"] is None
               and not r["in_scene"]]
    if not overall:
        return {}
    predictors = list(dict.fromkeys(r["predictor"] for r in overall))
    series = [charts.Series(p, tuple(charts.Point(r["noise"], r["top1"]["value"], r["top1"]["low"], r["top1"]["high"])
                                     for r in overall if r["predictor"] == p)) for p in predictors]
    top1 = charts.write(charts.lines(series, "next action, held out: top-1 against perception noise", "top-1, %",
                                     "perception noise: share of frames whose reading is replaced by a wrong one"),
                        out / "top1_against_noise.png")
    lowest = min(r["noise"] for r in overall)
    points = [(r["predictor"], r["false_alarm_rate"]["value"] or 0.0, r["correction_recall"]["value"] or 0.0)
              for r in overall if r["noise"] == lowest]
    recall = charts.write(charts.scatter(points, f"wrong steps: correction recall against false alarms "
                                         f"(noise {100 * lowest:g} %)", "false alarms on the plain plans, %",
                                         "correction recall, %"), out / "recall_against_false_alarms.png")
    return {"top1_plot": str(top1), "recall_plot": str(recall)}
