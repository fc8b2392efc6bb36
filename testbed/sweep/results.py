"""The results file of a sweep: `results.jsonl` in the output folder, one row a line.

Rows are appended as jobs finish (in whatever order they finish), each line flushed, so an
interrupted sweep keeps every finished job; a damaged last line (the interrupt came while it
was written) is dropped on reading. When the sweep ends the file is written again sorted by
job (file, method, noise, seed), one row per job, through a temporary file and a rename. A
job with a row is not run again unless asked (`--force` runs every job again, `--retry-errors`
the ones whose row is an error); a row made from other scenario or task files than the
sweep's (another digest) is refused rather than mixed in.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

from testbed.errors import BadInput, Problem
from testbed.sweep.grid import SweepJob, key_of

FILE = "results.jsonl"


def line(row: dict) -> str:
    return json.dumps(row, separators=(",", ":"), sort_keys=True) + "\n"


def read_rows(path: Path) -> dict[tuple, dict]:
    """Every job's row on file (the last one where a job has several), by job key."""
    rows: dict[tuple, dict] = {}
    if not path.exists():
        return rows
    with path.open() as f:
        for text in f:
            try:
                row = json.loads(text)
                rows[key_of(row)] = row
            except (json.JSONDecodeError, KeyError, TypeError, ValueError):
                continue  # a line cut short by an interrupt, or not a row
    return rows


def to_run(jobs: list[SweepJob], rows: dict[tuple, dict], path: Path, force: bool = False,
           retry_errors: bool = False) -> list[SweepJob]:
    """The jobs that have no row yet (all of them with `force`; also those whose row is an
    error with `retry_errors`). A row of a job made from other files is a BadInput."""
    if force:
        return list(jobs)
    stale = [j for j in jobs if j.key in rows and rows[j.key].get("digest") != j.digest]
    if stale:
        raise BadInput(path, Problem("", "rows made from the same scenario and task files as this sweep "
                                         "(pass `force` to run those jobs again, or give another `out`)",
                                     f"{len(stale)} row(s) of {stale[0].file} made from other versions"))
    return [j for j in jobs if j.key not in rows or (retry_errors and rows[j.key].get("error"))]


class Appender:
    """Appends rows to the results file as jobs finish, one flushed line each."""

    def __init__(self, path: Path):
        path.parent.mkdir(parents=True, exist_ok=True)
        self.file = path.open("a")

    def write(self, row: dict) -> None:
        self.file.write(line(row))
        self.file.flush()

    def close(self) -> None:
        self.file.close()

    def __enter__(self) -> Appender:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def write_sorted(path: Path, rows: Iterable[dict]) -> None:
    """The finished file: one row per job, sorted by job."""
    ordered = sorted(rows, key=key_of)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text("".join(line(r) for r in ordered))
    tmp.replace(path)
