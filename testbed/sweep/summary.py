"""A sweep's rows summed up: the pass rate per scenario, noise level and image fault, with its
95 % interval (`pooled` adds every scenario's runs together, per fault and level).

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

ALL = "(all scenarios)"
"""The scenario name of the pooled cells."""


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
    fault: str = ""  # the image faults, `light=0.5` ('' for none)

    @property
    def fault_name(self) -> str:
        """The fault's name ('' without one; `a+b` for faults together)."""
        return "+".join(part.partition("=")[0] for part in self.fault.split("+")) if self.fault else ""

    @property
    def level(self) -> float:
        """The fault's level (0 without one; the highest of faults together)."""
        return max((float(part.partition("=")[2]) for part in self.fault.split("+")), default=0.0) if self.fault else 0.0

    def to_dict(self) -> dict:
        return asdict(self)


def summarise(rows: list[dict]) -> list[Cell]:
    """One Cell per (file, noise, fault), in file order of first appearance, noise ascending,
    then no fault first and the faults by name and level."""
    groups: dict[tuple[str, float, str], list[dict]] = {}
    for row in rows:
        groups.setdefault((row["file"], float(row["noise"]), row.get("fault") or ""), []).append(row)
    order = list(dict.fromkeys(r["file"] for r in rows))
    return [_cell(label(file), file, noise, fault, group) for (file, noise, fault), group in
            sorted(groups.items(), key=lambda kv: (order.index(kv[0][0]), kv[0][1], _fault_order(kv[0][2])))]


def pooled(rows: list[dict]) -> list[Cell]:
    """Every scenario's runs together, one Cell per (noise, fault): the pass rate against each
    fault's level over the whole sweep (scenario `ALL`)."""
    groups: dict[tuple[float, str], list[dict]] = {}
    for row in rows:
        groups.setdefault((float(row["noise"]), row.get("fault") or ""), []).append(row)
    return [_cell(ALL, "", noise, fault, group)
            for (noise, fault), group in sorted(groups.items(), key=lambda kv: (kv[0][0], _fault_order(kv[0][1])))]


def _fault_order(fault: str) -> tuple:
    from testbed.perception.faults import FAULTS, parse_label

    levels = parse_label(fault)
    return (len(levels), tuple(FAULTS.index(n) for n in levels), tuple(levels.values()))


def _cell(scenario: str, file: str, noise: float, fault: str, group: list[dict]) -> Cell:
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
    return Cell(scenario, file, noise, len(finished), passed, len(group) - len(finished),
                passed / len(finished) if finished else None, low, high, common,
                round(statistics.median(latencies), 1) if latencies else None,
                round(statistics.fmean(lags), 3) if lags else None, fault)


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
    faults = any(c.fault for c in cells)
    fwidth = max([len("fault"), *(len(c.fault or "none") for c in cells)]) if faults else 0
    head = f"{'fault':<{fwidth}}  " if faults else ""
    lines = [f"{'scenario':<{width}}  noise  {head}runs  pass  rate    95 % interval  errors  lag s  "
             f"latency ms  commonest first failure"]
    for c in cells:
        rate = "  -  " if c.rate is None else f"{100 * c.rate:5.1f}"
        interval = f"[{100 * c.low:5.1f}, {100 * c.high:5.1f}]"
        lag = "  -  " if c.lag_s is None else f"{c.lag_s:5.2f}"
        latency = "     -    " if c.latency_ms is None else f"{c.latency_ms:10.1f}"
        fault = f"{c.fault or 'none':<{fwidth}}  " if faults else ""
        lines.append(f"{c.scenario:<{width}}  {c.noise:5.2f}  {fault}{c.runs:4d}  {c.passed:4d}  {rate} %  {interval}  "
                     f"{c.errors:6d}  {lag}  {latency}  {c.first_failure or '-'}")
    return lines
