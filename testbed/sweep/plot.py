"""Pass rate against perception noise, one line per scenario, as a PNG (`report.charts`).

Each point is a scenario's pass rate at one noise level, with a bar for its 95 % interval
(`report.intervals.wilson`); the legend names each scenario and its runs per point.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from testbed.report import charts
from testbed.sweep.summary import Cell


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


def write(cells: list[Cell], path: Path, title: str = "pass rate against perception noise") -> Path:
    return charts.write(draw(cells, title), path)
