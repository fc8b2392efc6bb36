"""Pass rate against perception noise, one line per scenario, as a PNG (`report.charts`); for a
sweep with image faults, pass rate against each fault's level, one line per fault.

Each point is a scenario's pass rate at one noise level, with a bar for its 95 % interval
(`report.intervals.wilson`); the legend names each scenario and its runs per point. With
faults, each point pools every scenario's runs at one fault's level (`summary.pooled`); the
runs without a fault are every line's level 0, and each noise rate has lines of its own.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from testbed.report import charts
from testbed.sweep.summary import ALL, Cell


def draw(cells: list[Cell], title: str = "pass rate against perception noise") -> np.ndarray:
    series = []
    for name in dict.fromkeys(c.scenario for c in cells):
        mine = [c for c in cells if c.scenario == name]
        runs = sorted({c.runs for c in mine if c.rate is not None})
        per = "-" if not runs else str(runs[0]) if len(runs) == 1 else f"{runs[0]}-{runs[-1]}"
        series.append(charts.Series(name, tuple(charts.Point(c.noise, c.rate, c.low, c.high) for c in mine),
                                    f"({per} runs)"))
    return charts.lines(series, title, "pass rate, %",
                        "perception noise: share of frames whose reading is replaced by a wrong one")


def draw_faults(pooled: list[Cell], title: str = "pass rate against image faults") -> np.ndarray:
    series = []
    noises = sorted({c.noise for c in pooled})
    for noise in noises:
        mine = [c for c in pooled if c.noise == noise]
        base = [c for c in mine if not c.fault]
        for name in dict.fromkeys(c.fault_name for c in mine if c.fault):
            points = sorted([*base, *(c for c in mine if c.fault_name == name)], key=lambda c: c.level)
            runs = sorted({c.runs for c in points if c.rate is not None})
            per = "-" if not runs else str(runs[0]) if len(runs) == 1 else f"{runs[0]}-{runs[-1]}"
            tag = f"{name}, noise {noise:g}" if len(noises) > 1 else name
            series.append(charts.Series(tag, tuple(charts.Point(c.level, c.rate, c.low, c.high) for c in points),
                                        f"({per} runs)"))
    return charts.lines(series, title, "pass rate, %", "fault level (0 none, 0.5 moderate, 1 severe)")


def write(cells: list[Cell], path: Path, title: str = "pass rate against perception noise") -> Path:
    """The plot of a sweep's cells: against the faults' levels where it has faults (from its
    pooled cells), else against noise."""
    if any(c.fault for c in cells):
        return charts.write(draw_faults([c for c in cells if c.scenario == ALL]), path)
    return charts.write(draw(cells, title), path)
