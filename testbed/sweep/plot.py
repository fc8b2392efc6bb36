"""Pass rate against perception noise, one line per scenario, as a PNG (drawn with OpenCV, as
`testbed task diagram` draws its PNGs: no plotting library to install).

Each point is a scenario's pass rate at one noise level, with a bar for its 95 % interval
(`summary.wilson`); the lines of different scenarios are set a few pixels apart so that equal
values stay visible. The legend names each scenario and its runs per point.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from testbed.sweep.summary import Cell

WIDTH, HEIGHT = 960, 560
LEFT, RIGHT, TOP, BOTTOM = 80, 300, 60, 80  # margins; the legend sits in the right one
#: Distinct colours (RGB) for up to ten scenarios, then again.
COLOURS = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
           (140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207))
FONT = cv2.FONT_HERSHEY_SIMPLEX
INK, GRID = (30, 30, 30), (225, 225, 225)


def draw(cells: list[Cell], title: str = "pass rate against perception noise") -> np.ndarray:
    """The figure as an RGB image: WIDTH wide, or wider where a legend line needs it (the
    plot's own area stays the same)."""
    x0, x1, y0, y1 = LEFT, WIDTH - RIGHT, HEIGHT - BOTTOM, TOP
    longest = max([cv2.getTextSize(f"{c.scenario} (99-99 runs)", FONT, 0.45, 1)[0][0] for c in cells] or [0])
    img = np.full((HEIGHT, max(WIDTH, x1 + 52 + longest + 12), 3), 255, np.uint8)
    noises = sorted({c.noise for c in cells}) or [0.0]
    span = (noises[-1] - noises[0]) or 0.1
    lo, hi = noises[0] - 0.06 * span, noises[-1] + 0.06 * span

    def px(noise: float, rate: float) -> tuple[int, int]:
        return (int(round(x0 + (noise - lo) / (hi - lo) * (x1 - x0))), int(round(y0 + rate * (y1 - y0))))

    for pct in range(0, 101, 20):
        y = px(lo, pct / 100)[1]
        cv2.line(img, (x0, y), (x1, y), GRID, 1)
        _text(img, f"{pct}", (x0 - 8, y + 5), align="right")
    for noise in noises:
        x = px(noise, 0)[0]
        cv2.line(img, (x, y0), (x, y0 + 5), INK, 1)
        _text(img, f"{100 * noise:g} %", (x, y0 + 22), align="centre")
    cv2.rectangle(img, (x0, y1), (x1, y0), INK, 1)
    _text(img, title, (x0, 30), scale=0.6, thick=2)
    _text(img, "pass rate, %", (x0 - 60, y1 - 14))
    _text(img, "perception noise: share of frames whose reading is replaced by a wrong one",
          ((x0 + x1) // 2, y0 + 50), align="centre")
    scenarios = list(dict.fromkeys(c.scenario for c in cells))
    for k, name in enumerate(scenarios):
        colour = COLOURS[k % len(COLOURS)]
        shift = int(round((k - (len(scenarios) - 1) / 2) * 5))
        mine = sorted((c for c in cells if c.scenario == name and c.rate is not None), key=lambda c: c.noise)
        points = [(px(c.noise, c.rate)[0] + shift, px(c.noise, c.rate)[1]) for c in mine]
        for a, b in zip(points, points[1:]):
            cv2.line(img, a, b, colour, 2, cv2.LINE_AA)
        for c, (x, y) in zip(mine, points):
            top, bottom = px(c.noise, c.high)[1], px(c.noise, c.low)[1]
            cv2.line(img, (x, top), (x, bottom), colour, 1, cv2.LINE_AA)
            cv2.line(img, (x - 4, top), (x + 4, top), colour, 1)
            cv2.line(img, (x - 4, bottom), (x + 4, bottom), colour, 1)
            cv2.circle(img, (x, y), 4, colour, -1, cv2.LINE_AA)
        runs = sorted({c.runs for c in mine})
        per = "-" if not runs else str(runs[0]) if len(runs) == 1 else f"{runs[0]}-{runs[-1]}"
        ly = y1 + 10 + 24 * k
        cv2.line(img, (x1 + 20, ly), (x1 + 44, ly), colour, 2, cv2.LINE_AA)
        cv2.circle(img, (x1 + 32, ly), 4, colour, -1, cv2.LINE_AA)
        _text(img, f"{name} ({per} runs)", (x1 + 52, ly + 5))
    return img


def _text(img, text: str, at: tuple[int, int], scale: float = 0.45, thick: int = 1, align: str = "left") -> None:
    (w, _), _ = cv2.getTextSize(text, FONT, scale, thick)
    x = at[0] - (w if align == "right" else w // 2 if align == "centre" else 0)
    cv2.putText(img, text, (x, at[1]), FONT, scale, INK, thick, cv2.LINE_AA)


def write(cells: list[Cell], path: Path, title: str = "pass rate against perception noise") -> Path:
    if not cv2.imwrite(str(path), draw(cells, title)[:, :, ::-1]):
        raise OSError(f"could not write {path}")
    return path
