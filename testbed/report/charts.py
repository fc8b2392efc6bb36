"""Figures as PNG, drawn with OpenCV: lines with their 95 % intervals against a level, and a scatter.

`lines`: one line per series over x (a noise level, say), each point with a bar for its
interval; the series are set a few pixels apart so that equal values stay visible; the legend
names each series (and a note, such as its runs per point). `scatter`: one labelled point per
item over two rates (correction recall against false alarms). Both return RGB images;
`write` saves one.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

WIDTH, HEIGHT = 960, 560
LEFT, RIGHT, TOP, BOTTOM = 80, 300, 60, 80  # margins; the legend sits in the right one
#: Distinct colours (RGB) for up to ten series, then again.
COLOURS = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
           (140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207))
FONT = cv2.FONT_HERSHEY_SIMPLEX
INK, GRID = (30, 30, 30), (225, 225, 225)


@dataclass(frozen=True)
class Point:
    x: float
    y: float | None  # None: nothing to show (no runs)
    low: float
    high: float


@dataclass(frozen=True)
class Series:
    name: str
    points: tuple[Point, ...]
    note: str = ""  # after the name in the legend


def percent(x: float) -> str:
    return f"{100 * x:g} %"


def lines(series: Sequence[Series], title: str, y_label: str, x_label: str,
          x_text: Callable[[float], str] = percent) -> np.ndarray:
    """Each series' y (a rate in [0, 1], shown in %) against x. WIDTH wide, or wider where a
    legend line needs it (the plot's own area stays the same)."""
    x0, x1, y0, y1 = LEFT, WIDTH - RIGHT, HEIGHT - BOTTOM, TOP
    labels = [f"{s.name} {s.note}".strip() for s in series]
    longest = max([cv2.getTextSize(t, FONT, 0.45, 1)[0][0] for t in labels] or [0])
    img = np.full((HEIGHT, max(WIDTH, x1 + 52 + longest + 12), 3), 255, np.uint8)
    xs = sorted({p.x for s in series for p in s.points}) or [0.0]
    span = (xs[-1] - xs[0]) or 0.1
    lo, hi = xs[0] - 0.06 * span, xs[-1] + 0.06 * span

    def px(x: float, y: float) -> tuple[int, int]:
        return (int(round(x0 + (x - lo) / (hi - lo) * (x1 - x0))), int(round(y0 + y * (y1 - y0))))

    for pct in range(0, 101, 20):
        y = px(lo, pct / 100)[1]
        cv2.line(img, (x0, y), (x1, y), GRID, 1)
        _text(img, f"{pct}", (x0 - 8, y + 5), align="right")
    for x in xs:
        at = px(x, 0)[0]
        cv2.line(img, (at, y0), (at, y0 + 5), INK, 1)
        _text(img, x_text(x), (at, y0 + 22), align="centre")
    cv2.rectangle(img, (x0, y1), (x1, y0), INK, 1)
    _text(img, title, (x0, 30), scale=0.6, thick=2)
    _text(img, y_label, (x0 - 60, y1 - 14))
    _text(img, x_label, ((x0 + x1) // 2, y0 + 50), align="centre")
    for k, (s, label) in enumerate(zip(series, labels)):
        colour = COLOURS[k % len(COLOURS)]
        shift = int(round((k - (len(series) - 1) / 2) * 5))
        mine = sorted((p for p in s.points if p.y is not None), key=lambda p: p.x)
        points = [(px(p.x, p.y)[0] + shift, px(p.x, p.y)[1]) for p in mine]
        for a, b in zip(points, points[1:]):
            cv2.line(img, a, b, colour, 2, cv2.LINE_AA)
        for p, (x, y) in zip(mine, points):
            top, bottom = px(p.x, p.high)[1], px(p.x, p.low)[1]
            cv2.line(img, (x, top), (x, bottom), colour, 1, cv2.LINE_AA)
            cv2.line(img, (x - 4, top), (x + 4, top), colour, 1)
            cv2.line(img, (x - 4, bottom), (x + 4, bottom), colour, 1)
            cv2.circle(img, (x, y), 4, colour, -1, cv2.LINE_AA)
        ly = y1 + 10 + 24 * k
        cv2.line(img, (x1 + 20, ly), (x1 + 44, ly), colour, 2, cv2.LINE_AA)
        cv2.circle(img, (x1 + 32, ly), 4, colour, -1, cv2.LINE_AA)
        _text(img, label, (x1 + 52, ly + 5))
    return img


def scatter(items: Sequence[tuple[str, float, float]], title: str, x_label: str, y_label: str) -> np.ndarray:
    """One point per (name, x, y), both rates in [0, 1], named in the legend by colour."""
    x0, x1, y0, y1 = LEFT, WIDTH - RIGHT, HEIGHT - BOTTOM, TOP
    img = np.full((HEIGHT, WIDTH, 3), 255, np.uint8)

    def px(x: float, y: float) -> tuple[int, int]:
        return (int(round(x0 + x * (x1 - x0))), int(round(y0 + y * (y1 - y0))))

    for pct in range(0, 101, 20):
        y, x = px(0, pct / 100)[1], px(pct / 100, 0)[0]
        cv2.line(img, (x0, y), (x1, y), GRID, 1)
        cv2.line(img, (x, y0), (x, y1), GRID, 1)
        _text(img, f"{pct}", (x0 - 8, y + 5), align="right")
        _text(img, f"{pct}", (x, y0 + 22), align="centre")
    cv2.rectangle(img, (x0, y1), (x1, y0), INK, 1)
    _text(img, title, (x0, 30), scale=0.6, thick=2)
    _text(img, y_label, (x0 - 60, y1 - 14))
    _text(img, x_label, ((x0 + x1) // 2, y0 + 50), align="centre")
    for k, (name, x, y) in enumerate(items):
        colour = COLOURS[k % len(COLOURS)]
        cv2.circle(img, px(x, y), 6, colour, -1, cv2.LINE_AA)
        ly = y1 + 10 + 24 * k
        cv2.circle(img, (x1 + 32, ly), 6, colour, -1, cv2.LINE_AA)
        _text(img, name, (x1 + 52, ly + 5))
    return img


def _text(img, text: str, at: tuple[int, int], scale: float = 0.45, thick: int = 1, align: str = "left") -> None:
    (w, _), _ = cv2.getTextSize(text, FONT, scale, thick)
    x = at[0] - (w if align == "right" else w // 2 if align == "centre" else 0)
    cv2.putText(img, text, (x, at[1]), FONT, scale, INK, thick, cv2.LINE_AA)


def write(img: np.ndarray, path: Path) -> Path:
    if not cv2.imwrite(str(path), img[:, :, ::-1]):
        raise OSError(f"could not write {path}")
    return path
