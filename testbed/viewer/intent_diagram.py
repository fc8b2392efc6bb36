"""The intention model as a state diagram image (OpenCV drawing, no PyBullet, no viser).

Nodes are the MDP states, in columns by their distance from the start (the cube stacks by
height, the coffee states by step), filled by the learned reward (orange above zero, blue
below, grey without one: `contract.palette`, as `testbed task diagram` fills them); an arrow from each state to where its policy's action leads
(a ring for actions that stay, such as stop); the current state ringed in the warning
yellow, its arrow drawn in yellow too.
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np

from testbed.contract.palette import reward_colour

WIDTH, HEIGHT = 420, 260
RADIUS = 13
YELLOW = (214, 158, 46)  # the panel's WARNING_COLOUR (#d69e2e), RGB
GREY = (150, 150, 150)


def layout(layers: Sequence[int], width: int = WIDTH, height: int = HEIGHT) -> list[tuple[int, int]]:
    """Pixel centres: one column per layer, the states of a column spread evenly."""
    columns = sorted(set(layers))
    by_column = {c: [i for i, layer in enumerate(layers) if layer == c] for c in columns}
    xs = np.linspace(RADIUS + 14, width - RADIUS - 14, max(len(columns), 2))
    out: list[tuple[int, int]] = [(0, 0)] * len(layers)
    for ci, c in enumerate(columns):
        members = by_column[c]
        ys = np.linspace(0, height, len(members) + 2)[1:-1]
        for i, y in zip(members, ys):
            out[i] = (int(xs[ci] if len(columns) > 1 else width / 2), int(y))
    return out


def draw(numbers: Sequence[int], layers: Sequence[int], next_state: Sequence[int | None], current: int | None,
         reward: Sequence[float] | None = None) -> np.ndarray:
    """The diagram as an RGB image (HEIGHT x WIDTH x 3, uint8)."""
    img = np.full((HEIGHT, WIDTH, 3), 250, np.uint8)
    centres = layout(layers)
    scale = max((abs(r) for r in reward), default=0.0) if reward is not None else 0.0
    for s, s2 in enumerate(next_state):
        if s2 is None:  # a predictor whose answer is not its state's alone: no arrow to draw
            continue
        colour = YELLOW if s == current else GREY
        thick = 2 if s == current else 1
        (x, y), (x2, y2) = centres[s], centres[s2]
        if s2 == s:
            cv2.circle(img, (x + RADIUS, y - RADIUS), 6, colour, thick, cv2.LINE_AA)
            continue
        d = np.array([x2 - x, y2 - y], float)
        d /= max(np.linalg.norm(d), 1e-9)
        a = (int(x + d[0] * RADIUS), int(y + d[1] * RADIUS))
        b = (int(x2 - d[0] * (RADIUS + 2)), int(y2 - d[1] * (RADIUS + 2)))
        length = max(float(np.hypot(b[0] - a[0], b[1] - a[1])), 1.0)
        cv2.arrowedLine(img, a, b, colour, thick, cv2.LINE_AA, tipLength=min(0.4, 7.0 / length))
    for s, (x, y) in enumerate(centres):
        cv2.circle(img, (x, y), RADIUS, reward_colour(None if reward is None else reward[s], scale), -1, cv2.LINE_AA)
        edge, width = (YELLOW, 3) if s == current else ((90, 90, 90), 1)
        cv2.circle(img, (x, y), RADIUS, edge, width, cv2.LINE_AA)
        label = str(numbers[s])
        (tw, th), _ = cv2.getTextSize(label, cv2.FONT_HERSHEY_SIMPLEX, 0.4, 1)
        cv2.putText(img, label, (x - tw // 2, y + th // 2), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (20, 20, 20), 1,
                    cv2.LINE_AA)
    return img
