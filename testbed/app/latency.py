"""How long the loop takes to answer: a person's inputs and the camera's frames (issue 21).

Measured on the server's clock (`time.perf_counter`), in the loop itself:
- **input to motion**: from the viewer receiving a hand command (`Command.received`: a move,
  a click on the scene, a gesture) to the end of the first physics step after the app
  carried it out: the palm's PD target has moved and the hand with it;
- **frame to suggestion**: from a camera frame's render to the end of the tick that
  published what the agents made of it (perception's reading, the tracker's step, the
  suggestion).

- **input to browser**: the round trip from the viewer receiving a hand command to the seat's
  browser echoing the first state that shows its motion (`Viewer._ask_echo`: a request stamped
  with the push's number follows the state down the websocket, and the page answers it once it
  has read the state).

p50 and p95 go on the status panel and, per session, into the session file.
`tools/bench/bench_seat_latency.py` measures input to visible motion at ten watching clients.
"""

from __future__ import annotations

import time
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from testbed.viewer.state import Command, MoveHand, PointHand, RestHand, ShapeHand

HAND_INPUTS = (MoveHand, PointHand, RestHand, ShapeHand)
#: Samples kept per series (the status panel's p50/p95 are over these).
WINDOW = 5000
#: How often the status panel's line is worked out again (seconds).
LINE_SECONDS = 0.5


@dataclass
class LatencySeries:
    """One latency's samples: (when taken, seconds), the latest WINDOW of them."""

    name: str
    samples: deque = field(default_factory=lambda: deque(maxlen=WINDOW))

    def add(self, seconds: float, at: float | None = None) -> None:
        self.samples.append((time.perf_counter() if at is None else at, float(seconds)))

    def summary(self, since: float | None = None) -> dict:
        """n, p50, p95 and max in milliseconds, over the samples taken since `since` (all: None)."""
        values = np.array([v for t, v in self.samples if since is None or t >= since])
        if values.size == 0:
            return {"n": 0}
        p50, p95 = np.percentile(values, [50, 95])
        return {"n": int(values.size), "p50_ms": round(float(p50) * 1e3, 2), "p95_ms": round(float(p95) * 1e3, 2),
                "max_ms": round(float(values.max()) * 1e3, 2)}


class LatencyMeter:
    """The app's two series; the app tells it what happened, in order."""

    def __init__(self) -> None:
        self.input_to_motion = LatencySeries("input_to_motion")
        self.frame_to_suggestion = LatencySeries("frame_to_suggestion")
        self.input_to_browser = LatencySeries("input_to_browser")
        self._pending: list[tuple[float, int]] = []  # (received, the step count when carried out)
        self._frame_at: float | None = None
        self._line: str | None = None
        self._line_at = 0.0

    def command(self, command: Command, step_count: int, refused: str | None) -> None:
        """A command the app carried out (or refused: not measured)."""
        if refused is None and isinstance(command, HAND_INPUTS):
            self._pending.append((command.received, step_count))

    def stepped(self, step_count: int) -> list[float]:
        """A physics step has ended: the inputs carried out before it have moved the hand
        (their `received` times are returned: the next published state shows them)."""
        if not self._pending:
            return []
        now = time.perf_counter()
        waiting, moved = [], []
        for received, at_step in self._pending:
            if step_count > at_step:
                self.input_to_motion.add(now - received, now)
                moved.append(received)
            else:
                waiting.append((received, at_step))
        self._pending = waiting
        return moved

    def echoed(self, round_trips) -> None:
        """The seat's browser echoed states: (when, seconds) from an input to its echo."""
        for at, seconds in round_trips:
            self.input_to_browser.add(seconds, at)

    def frame(self, rendered_at: float) -> None:
        """A camera frame rendered at `rendered_at` went to the agents."""
        if self._frame_at is None:
            self._frame_at = rendered_at

    def published(self) -> None:
        """The tick's state went out: the oldest unpublished frame's suggestion with it."""
        if self._frame_at is not None:
            now = time.perf_counter()
            self.frame_to_suggestion.add(now - self._frame_at, now)
            self._frame_at = None

    def summary(self, since: float | None = None) -> dict:
        return {s.name: s.summary(since) for s in (self.input_to_motion, self.input_to_browser,
                                                   self.frame_to_suggestion)}

    def line(self) -> str:
        """The status panel's line: p50 / p95 of each series measured so far, worked out again
        at most every LINE_SECONDS (the loop asks at every publish)."""
        now = time.perf_counter()
        if self._line is not None and now - self._line_at < LINE_SECONDS:
            return self._line
        self._line, self._line_at = self._line_text(), now
        return self._line

    def _line_text(self) -> str:
        parts = []
        for label, s in (("input→motion", self.input_to_motion), ("input→browser", self.input_to_browser),
                         ("frame→suggestion", self.frame_to_suggestion)):
            d = s.summary()
            if d["n"]:
                parts.append(f"{label} {d['p50_ms']:.0f}/{d['p95_ms']:.0f} ms")
        return "latency p50/p95: " + " · ".join(parts) if parts else ""
