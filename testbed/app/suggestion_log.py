"""What the intention agent suggested at each camera frame, and how long it took to say it.

Two small agents bracket the perception and intention agents in the loop: the first notes the
wall clock when a frame arrives, the last asks the intention agent for its suggestion and
notes the time again. Per frame that gives the suggestion (action and whether it is shown as
a correction), the frame's simulated time, the state the scene is really in (the active
model's predicates on the simulator's ground truth: for scoring only, as in
`scenario_runner._states`) and the wall milliseconds perception and the intention model took
to turn the frame into the suggestion (the lag a person sees on top of the render;
`tools/bench/bench_suggest.py` measures the same two parts). A scenario step asks it two
things, and `testbed sweep` reports both per step:

- `lag_s(since, acted)`: simulated seconds from the scene reaching the step's outcome (the last
  change of the true state since `since`, or `acted`, the end of the step's action, when the
  state did not change) until the suggestion took the value it had at the step's check; 0 when
  it had it already. It is read from simulated time: the same on every machine for one seed;
- `latency_ms(since)`: the median wall milliseconds per frame, which depends on the machine.
"""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass

from testbed.app.intent_agent import IntentAgent
from testbed.app.loop import Agent
from testbed.app.readings import reading_from_truth


@dataclass(frozen=True)
class Said:
    """One frame: its simulated time, what was suggested (and whether as a correction), the
    true state (model, state), and the wall milliseconds from the frame to the suggestion."""

    time: float
    action: str | None
    correction: bool
    truth: tuple[str, int] | None
    ms: float


class SuggestionLog:
    def __init__(self, intent: IntentAgent):
        self.intent = intent
        self.entries: list[Said] = []
        self._arrived = 0.0

    def around(self, agents: list[Agent]) -> list[Agent]:
        """The agents, with the log's clock before them and its reader after them."""
        return [_FrameArrives(self), *agents, _SuggestionRead(self)]

    def mark(self) -> int:
        """Where a step begins: pass it to `lag_s` and `latency_ms`."""
        return len(self.entries)

    def lag_s(self, since: int, acted: float) -> float:
        entries = self.entries[since:]
        if not entries:
            return 0.0  # no frame came (a step that only checks): the suggestion stayed as it was
        settled = _last_change(entries, lambda e: (e.action, e.correction))
        changed = _last_change(entries, lambda e: e.truth)
        reached = changed if changed > entries[0].time else acted
        return round(max(0.0, settled - reached), 4)

    def latency_ms(self, since: int) -> float | None:
        entries = self.entries[since:]
        return round(statistics.median(e.ms for e in entries), 3) if entries else None


def _last_change(entries: list[Said], value) -> float:
    """The time of the first frame of the last run of equal values."""
    final, at = value(entries[-1]), entries[0].time
    for before, entry in zip(entries, entries[1:]):
        if value(before) != final:
            at = entry.time
    return at


class _FrameArrives(Agent):
    name = "suggestion-log-clock"

    def __init__(self, log: SuggestionLog):
        self.log = log

    def on_frame(self, frame) -> None:
        self.log._arrived = time.perf_counter()


class _SuggestionRead(Agent):
    name = "suggestion-log"

    def __init__(self, log: SuggestionLog):
        self.log = log
        self.world = None

    def reset(self, world) -> None:
        self.world = world

    def on_frame(self, frame) -> None:
        intent = self.log.intent
        s = intent.current()
        ms = (time.perf_counter() - self.log._arrived) * 1000.0
        watch, truth = intent.active, None
        if watch is not None and self.world is not None:
            # None while the scene is between two of the model's states (a cube in the hand,
            # with no feature value for it): the ground truth has no state there
            code = watch.tracker.encoder.encode(reading_from_truth(self.world))
            truth = None if code is None else (watch.fitted.name, int(code))
        self.log.entries.append(Said(frame.time, s.action_name if s else None, bool(s and s.off_plan), truth, ms))
