"""`testbed task diagram`: the state diagram of a compiled model, IRL and frequency side by side.

The IRL paper's Fig. 9 draws the coffee model's states with each method's policy; this draws
any compiled model (`compile.py`'s JSON) the same way: states in columns by their distance
from the start (as the viewer's intent panel does), an arrow from each state to where the
policy's action leads (a small loop for an action that stays, such as stop), the IRL panel's
nodes filled by the learned reward (orange above zero, blue below), the start ringed twice,
the goal in green, and every state where the two policies differ ringed and drawn in red in
both panels. Below, a legend: each state's name and the two actions, the differences first.

The same drawing is written as SVG (text, scalable) or PNG (OpenCV), from one list of
primitives, so both show the same thing.
"""

from __future__ import annotations

import html
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from testbed.contract.palette import reward_colour
from testbed.errors import BadInput, Problem

PANEL_W = 560
ROW_H = 18
RADIUS = 13
RED = (200, 40, 40)
GREEN = (40, 150, 70)
GREY = (140, 140, 140)
DARK = (30, 30, 30)
#: The legend lists every state up to this many; beyond it, the differences only.
LEGEND_MAX = 40


@dataclass
class Drawing:
    """Primitives in pixel coordinates; `svg()` and `png()` draw them."""

    width: int
    height: int
    items: list[tuple] = field(default_factory=list)

    def circle(self, x, y, r, fill=None, stroke=DARK, width=1.0) -> None:
        self.items.append(("circle", x, y, r, fill, stroke, width))

    def arrow(self, x1, y1, x2, y2, colour=GREY, width=1.0) -> None:
        self.items.append(("arrow", x1, y1, x2, y2, colour, width))

    def text(self, x, y, text, size=12, colour=DARK, anchor="start", bold=False) -> None:
        self.items.append(("text", x, y, text, size, colour, anchor, bold))

    def svg(self) -> str:
        rgb = lambda c: f"rgb({c[0]},{c[1]},{c[2]})"  # noqa: E731
        out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{self.width}" height="{self.height}" '
               f'viewBox="0 0 {self.width} {self.height}" font-family="Helvetica, Arial, sans-serif">',
               '<defs><marker id="head" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" '
               'orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="context-stroke"/></marker></defs>',
               f'<rect width="{self.width}" height="{self.height}" fill="rgb(250,250,250)"/>']
        for item in self.items:
            kind = item[0]
            if kind == "circle":
                _, x, y, r, fill, stroke, width = item
                out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="{r:.1f}" fill="{rgb(fill) if fill else "none"}" '
                           f'stroke="{rgb(stroke)}" stroke-width="{width:g}"/>')
            elif kind == "arrow":
                _, x1, y1, x2, y2, colour, width = item
                out.append(f'<line x1="{x1:.1f}" y1="{y1:.1f}" x2="{x2:.1f}" y2="{y2:.1f}" stroke="{rgb(colour)}" '
                           f'stroke-width="{width:g}" marker-end="url(#head)"/>')
            else:
                _, x, y, text, size, colour, anchor, bold = item
                weight = ' font-weight="bold"' if bold else ""
                out.append(f'<text x="{x:.1f}" y="{y:.1f}" font-size="{size}" fill="{rgb(colour)}" '
                           f'text-anchor="{anchor}"{weight}>{html.escape(text)}</text>')
        out.append("</svg>")
        return "\n".join(out) + "\n"

    def png(self) -> np.ndarray:
        img = np.full((self.height, self.width, 3), 250, np.uint8)
        font = cv2.FONT_HERSHEY_SIMPLEX
        for item in self.items:
            kind = item[0]
            if kind == "circle":
                _, x, y, r, fill, stroke, width = item
                centre = (int(round(x)), int(round(y)))
                if fill is not None:
                    cv2.circle(img, centre, int(round(r)), fill, -1, cv2.LINE_AA)
                cv2.circle(img, centre, int(round(r)), stroke, max(1, int(round(width))), cv2.LINE_AA)
            elif kind == "arrow":
                _, x1, y1, x2, y2, colour, width = item
                length = max(float(np.hypot(x2 - x1, y2 - y1)), 1.0)
                cv2.arrowedLine(img, (int(x1), int(y1)), (int(x2), int(y2)), colour, max(1, int(round(width))),
                                cv2.LINE_AA, tipLength=min(0.4, 8.0 / length))
            else:
                _, x, y, text, size, colour, anchor, bold = item
                scale = size / 30.0
                thick = 2 if bold else 1
                (tw, _), _ = cv2.getTextSize(text, font, scale, thick)
                dx = {"start": 0, "middle": -tw / 2, "end": -tw}[anchor]
                cv2.putText(img, text, (int(x + dx), int(y)), font, scale, colour, thick, cv2.LINE_AA)
        return img


def draw(doc: dict) -> Drawing:
    """The drawing of one compiled model (`compile.py`'s JSON document)."""
    states = doc["states"]
    numbers = [s["number"] for s in states]
    index = {n: i for i, n in enumerate(numbers)}
    differ = set(doc["differences"])
    depths = [s["depth"] for s in states]
    columns = sorted(set(depths))
    by_column = {c: [i for i, d in enumerate(depths) if d == c] for c in columns}
    tallest = max(len(v) for v in by_column.values())
    graph_h = max(220, 34 * tallest + 40)
    rows = [i for i in range(len(states)) if numbers[i] in differ]
    listed = rows + [i for i in range(len(states)) if numbers[i] not in differ]
    if len(states) > LEGEND_MAX:
        listed = rows
    legend_y = 60 + graph_h + 24
    height = legend_y + ROW_H * (len(listed) + 3)
    d = Drawing(2 * PANEL_W, int(height))
    title = f"{doc['model']} / {doc['demonstration']}: {doc['trials']} {doc['source']} trials"
    d.text(12, 22, title, size=15, bold=True)
    d.text(12, 42, f"{len(differ)} state(s) where the two policies differ: "
                   f"{', '.join(map(str, sorted(differ))) or 'none'} (red)", size=12, colour=RED if differ else DARK)
    xs = np.linspace(RADIUS + 24, PANEL_W - RADIUS - 24, max(len(columns), 2))
    centre = {}
    for ci, c in enumerate(columns):
        members = by_column[c]
        ys = np.linspace(60, 60 + graph_h, len(members) + 2)[1:-1]
        for i, y in zip(members, ys):
            centre[i] = (float(xs[ci] if len(columns) > 1 else PANEL_W / 2), float(y))
    rewards = [s["reward"] for s in states]
    scale = max((abs(r) for r in rewards if r is not None), default=0.0)
    goal = set(doc["goal"])
    for panel, key, label in ((0, "irl", "IRL (eq. 4)"), (1, "frequency", "frequency-based")):
        ox = panel * PANEL_W
        d.text(ox + PANEL_W / 2, 60 + graph_h + 4, f"{label} policy", size=13, anchor="middle", bold=True)
        for i, s in enumerate(states):
            j = index[s[f"next_{key}"]]
            colour, width = (RED, 2.0) if s["number"] in differ else (GREY, 1.0)
            (x, y), (x2, y2) = centre[i], centre[j]
            if i == j:
                d.circle(ox + x + RADIUS, y - RADIUS, 6, None, colour, width)
                continue
            v = np.array([x2 - x, y2 - y]) / max(np.hypot(x2 - x, y2 - y), 1e-9)
            d.arrow(ox + x + v[0] * RADIUS, y + v[1] * RADIUS, ox + x2 - v[0] * (RADIUS + 2),
                    y2 - v[1] * (RADIUS + 2), colour, width)
        for i, s in enumerate(states):
            x, y = centre[i]
            fill = reward_colour(s["reward"], scale) if key == "irl" else (225, 225, 225)
            edge, width = (RED, 3.0) if s["number"] in differ else ((GREEN, 2.5) if s["number"] in goal else (DARK, 1))
            d.circle(ox + x, y, RADIUS, fill, edge, width)
            if s["number"] == doc["start"]:
                d.circle(ox + x, y, RADIUS + 4, None, DARK, 1)
            d.text(ox + x, y + 4, str(s["number"]), size=11, anchor="middle")
    y = legend_y
    d.text(12, y, "state", size=12, bold=True)
    d.text(60, y, "name", size=12, bold=True)
    d.text(PANEL_W + 20, y, "IRL", size=12, bold=True)
    d.text(PANEL_W + 270, y, "frequency", size=12, bold=True)
    for i in listed:
        y += ROW_H
        s = states[i]
        colour = RED if s["number"] in differ else DARK
        d.text(12, y, str(s["number"]), size=12, colour=colour)
        d.text(60, y, s["name"][:70], size=12, colour=colour)
        d.text(PANEL_W + 20, y, s["irl"], size=12, colour=colour)
        d.text(PANEL_W + 270, y, s["frequency"], size=12, colour=colour)
    if len(listed) < len(states):
        d.text(12, y + ROW_H, f"({len(states) - len(listed)} states where both agree are not listed)", size=11)
    return d


def write(doc: dict, out: Path) -> Path:
    """Draw the compiled model into `out` (.svg or .png)."""
    suffix = out.suffix.lower()
    if suffix not in (".svg", ".png"):
        raise BadInput("out", Problem("", "a file ending in .svg or .png", str(out)))
    if not out.parent.exists():
        raise BadInput("out", Problem("", "a file in an existing folder", str(out)))
    drawing = draw(doc)
    if suffix == ".svg":
        out.write_text(drawing.svg())
    elif not cv2.imwrite(str(out), drawing.png()[:, :, ::-1]):
        raise BadInput("out", Problem("", "a writable .png path", str(out)))
    return out
