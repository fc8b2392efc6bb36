"""A sweep from its jobs to its files: the rows, the summary and the plot in the output folder.

    out/results.jsonl    one row per job (`job.py`), sorted by job once the sweep ends
    out/summary.json     the pass rate per scenario and noise level (`summary.py`)
    out/pass_rate.png    pass rate against noise, one line per scenario (`plot.py`)

The jobs that have a row already are kept (`results.to_run`); the others go to the pool. A
job the backend could not finish (its worker died twice, it ran past the job timeout, the
function itself raised) still gets a row, with its error: nothing is lost, and a resumed sweep
does not run it again unless asked (`retry_errors`).

Each row is stamped with the digest of the code that made it (`code`, from
`testbed.batch.code_digest`), and rows made by other code are not reused without `force`.
One sweep at a time writes a folder: the sweep holds `out/.lock` (`testbed.batch.folder_lock`)
from before it reads the rows on file to after it writes the plot; a second one on the same
folder is refused, naming the process that holds it.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from testbed.batch import folder_lock
from testbed.batch.code_digest import code_digest
from testbed.batch.pool import Pool
from testbed.batch.scheduler import run_jobs
from testbed.sweep import plot, results
from testbed.sweep.grid import SweepJob, key_of
from testbed.sweep.job import MEASURED, error_row, run_job
from testbed.sweep.summary import Cell, pooled, summarise


@dataclass
class SweepResult:
    out: Path
    jobs: int
    ran: int = 0
    kept: int = 0
    errors: int = 0
    retried: int = 0  # jobs that needed a second try (their first worker died)
    seconds: float = 0.0
    rows: list[dict] = field(default_factory=list)  # this sweep's rows, sorted by job
    cells: list[Cell] = field(default_factory=list)

    @property
    def results(self) -> Path:
        return self.out / results.FILE

    @property
    def plot(self) -> Path:
        return self.out / "pass_rate.png"

    def to_dict(self) -> dict:
        return {"out": str(self.out), "results": str(self.results), "plot": str(self.plot), "jobs": self.jobs,
                "ran": self.ran, "kept": self.kept, "errors": self.errors, "retried": self.retried,
                "seconds": round(self.seconds, 2), "summary": [c.to_dict() for c in self.cells]}


Progress = Callable[[int, int, int, int], None]  # done, failed, errors, total


def sweep(jobs: list[SweepJob], out: Path, pool_factory: Callable[[], Pool], timeout: float | None = None,
          force: bool = False, retry_errors: bool = False, progress: Progress | None = None,
          fn: Callable[[SweepJob], dict] = run_job) -> SweepResult:
    """Run the jobs that have no row in `out` yet, on the pool `pool_factory()` makes (made
    only when there is something to run), and write the results, the summary and the plot,
    holding the folder's lock throughout."""
    with folder_lock.hold(folder_lock.lock_of(out)):
        return _sweep(jobs, out, pool_factory, timeout, force, retry_errors, progress, fn)


def _sweep(jobs: list[SweepJob], out: Path, pool_factory: Callable[[], Pool], timeout: float | None,
           force: bool, retry_errors: bool, progress: Progress | None, fn: Callable[[SweepJob], dict]) -> SweepResult:
    started = time.perf_counter()
    path = out / results.FILE
    code = code_digest()
    rows = results.read_rows(path)
    todo = results.to_run(jobs, rows, path, force, retry_errors, code)
    result = SweepResult(out, len(jobs), kept=len(jobs) - len(todo))
    mine = {j.key: rows[j.key] for j in jobs if j.key in rows}
    counts = _Counts(mine.values())
    if progress is not None:
        progress(*counts.tuple(len(jobs)))
    if todo:
        with results.Appender(path) as appender:
            for outcome in run_jobs(pool_factory(), fn, todo, timeout):
                row = outcome.value if outcome.ok else error_row(outcome.job, outcome.error, outcome.seconds)
                row[MEASURED].update(worker=outcome.worker, attempts=outcome.attempts)
                row["code"] = code
                appender.write(row)
                counts.replace(mine.get(outcome.job.key), row)
                rows[outcome.job.key] = mine[outcome.job.key] = row
                result.ran += 1
                result.retried += outcome.attempts > 1
                if progress is not None:
                    progress(*counts.tuple(len(jobs)))
    results.write_sorted(path, rows.values())
    result.rows = sorted(mine.values(), key=key_of)
    result.errors = sum(bool(r.get("error")) for r in result.rows)
    result.cells = summarise(result.rows)
    if any(r.get("fault") for r in result.rows):  # and the pass rate against each fault, all scenarios
        result.cells += pooled(result.rows)
    (out / "summary.json").write_text(json.dumps([c.to_dict() for c in result.cells], indent=1) + "\n")
    plot.write(result.cells, result.plot)
    result.seconds = time.perf_counter() - started
    return result


class _Counts:
    """Rows done, failed (a step mismatched) and errors (the job did not finish)."""

    def __init__(self, rows):
        self.done = self.failed = self.errors = 0
        for row in rows:
            self.replace(None, row)

    def _add(self, row: dict, sign: int) -> None:
        self.done += sign
        if row.get("error"):
            self.errors += sign
        elif not row.get("passed"):
            self.failed += sign

    def replace(self, old: dict | None, new: dict) -> None:
        if old is not None:
            self._add(old, -1)
        self._add(new, 1)

    def tuple(self, total: int) -> tuple[int, int, int, int]:
        return self.done, self.failed, self.errors, total
