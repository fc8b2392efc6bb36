"""The results file of a sweep: `results.jsonl` in the output folder, one row a line.

Rows are appended as jobs finish (in whatever order they finish), each line flushed, so an
interrupted sweep keeps every finished job; a damaged last line (the interrupt came while it
was written) is dropped on reading. When the sweep ends the file is written again sorted by
job (file, method, noise, seed), one row per job, through a temporary file and a rename. A
job with a row is not run again unless asked (`--force` runs every job again, `--retry-errors`
the ones whose row is an error); a row made from other scenario or task files than the
sweep's (another `digest`) is refused rather than mixed in, and so is a row made by other code
(another `code`, `testbed.batch.code_digest`, or none: a row from before rows named their code),
saying how many rows the sweep would have reused: `force` runs those jobs again.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

from testbed.batch.code_digest import made_by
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
           retry_errors: bool = False, code: str | None = None) -> list[SweepJob]:
    """The jobs that have no row yet (all of them with `force`; also those whose row is an
    error with `retry_errors`). A row of a job made from other files is a BadInput; so is,
    where `code` (the digest of the code this sweep runs) is given, a row that would be kept
    but was made by other code."""
    if force:
        return list(jobs)
    stale = [j for j in jobs if j.key in rows and rows[j.key].get("digest") != j.digest]
    if stale:
        raise BadInput(path, Problem("", "rows made from the same scenario and task files as this sweep "
                                         "(pass `force` to run those jobs again, or give another `out`)",
                                     f"{len(stale)} row(s) of {stale[0].file} made from other versions"))
    todo = [j for j in jobs if j.key not in rows or (retry_errors and rows[j.key].get("error"))]
    if code is not None:
        running = {j.key for j in todo}
        other = [rows[j.key].get("code") for j in jobs if j.key in rows and j.key not in running
                 and rows[j.key].get("code") != code]
        if other:
            raise BadInput(path, Problem("", f"rows made by this code ({code}) to reuse: the sweep would have "
                                             f"reused {len(other)} row(s) made by other code (pass `force` to run "
                                             "those jobs again, or give another `out`)",
                                         f"{len(other)} row(s) with {made_by(other)}"))
    return todo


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
