"""A sweep's rows summed up: the pass rate per scenario and noise level, with its 95 % interval.

The interval is Wilson's score interval (`report.intervals.wilson`: 20 of 20 gives
[0.839, 1], where the normal approximation says [1, 1]). Runs that did not finish (an error) are counted
apart and left out of the rate: they say nothing about the suggestions.
"""

from __future__ import annotations

import statistics
from collections import Counter
from dataclasses import asdict, dataclass
from pathlib import PurePosixPath

from testbed.report.intervals import wilson

def label(file: str) -> str:
    """`cube_stacking/fig10` for tasks/cube_stacking/scenarios/fig10.yaml, else the file's stem."""
    path = PurePosixPath(file)
    if path.parent.name == "scenarios" and path.parent.parent.name:
        return f"{path.parent.parent.name}/{path.stem}"
    return path.stem


@dataclass(frozen=True)
class Cell:
    """One scenario at one noise level."""

    scenario: str
    file: str
    noise: float
    runs: int  # finished runs
    passed: int
    errors: int
    rate: float | None
    low: float
    high: float
    first_failure: str | None  # the commonest first failing step, "step 2: suggested X, not Y (n times)"
    latency_ms: float | None  # median over the runs' steps, wall ms from a frame to its suggestion
    lag_s: float | None  # mean over the runs' steps, simulated s from the scene's change to the suggestion

    def to_dict(self) -> dict:
        return asdict(self)


def summarise(rows: list[dict]) -> list[Cell]:
    """One Cell per (file, noise), in file order of first appearance, noise ascending."""
    groups: dict[tuple[str, float], list[dict]] = {}
    for row in rows:
        groups.setdefault((row["file"], float(row["noise"])), []).append(row)
    order = list(dict.fromkeys(r["file"] for r in rows))
    cells = []
    for (file, noise), group in sorted(groups.items(), key=lambda kv: (order.index(kv[0][0]), kv[0][1])):
        finished = [r for r in group if not r.get("error")]
        passed = sum(bool(r["passed"]) for r in finished)
        low, high = wilson(passed, len(finished))
        failures = Counter(_failure(r["first_failure"]) for r in finished if r["first_failure"])
        common = None
        if failures:
            text, count = failures.most_common(1)[0]
            common = f"{text} ({count} of {len(finished) - passed})"
        latencies = [ms for r in finished for ms in (r.get("run") or {}).get("latency_ms") or [] if ms is not None]
        lags = [s for r in finished for s in r.get("lag_s") or [] if s is not None]
        cells.append(Cell(label(file), file, noise, len(finished), passed, len(group) - len(finished),
                          passed / len(finished) if finished else None, low, high, common,
                          round(statistics.median(latencies), 1) if latencies else None,
                          round(statistics.fmean(lags), 3) if lags else None))
    return cells


def _failure(first: dict) -> str:
    """A first failing step in a few words: the wrong suggestion, the right one shown with the
    wrong warning (a correction expected and not shown, or the reverse), or the step's message."""
    step, expected, suggested = first["step"], first.get("expected"), first.get("suggested")
    if expected is not None and suggested != expected:
        return f"step {step}: suggested {suggested!r}, not {expected!r}"
    wanted = first.get("expected_correction")
    if wanted is not None and bool(first.get("correction")) != wanted:
        how = "without the correction expected" if wanted else "as a correction, where none was expected"
        return f"step {step}: {suggested!r} shown {how}"
    return f"step {step}: {first['message']}"


def table(cells: list[Cell]) -> list[str]:
    """The summary as lines of a fixed-width table."""
    width = max([len("scenario"), *(len(c.scenario) for c in cells)])
    lines = [f"{'scenario':<{width}}  noise  runs  pass  rate    95 % interval  errors  lag s  "
             f"latency ms  commonest first failure"]
    for c in cells:
        rate = "  -  " if c.rate is None else f"{100 * c.rate:5.1f}"
        interval = f"[{100 * c.low:5.1f}, {100 * c.high:5.1f}]"
        lag = "  -  " if c.lag_s is None else f"{c.lag_s:5.2f}"
        latency = "     -    " if c.latency_ms is None else f"{c.latency_ms:10.1f}"
        lines.append(f"{c.scenario:<{width}}  {c.noise:5.2f}  {c.runs:4d}  {c.passed:4d}  {rate} %  {interval}  "
                     f"{c.errors:6d}  {lag}  {latency}  {c.first_failure or '-'}")
    return lines
