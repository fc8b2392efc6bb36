"""Scripts of motions that run inside the physics loop, one tick at a time.

An action (a human's `place blue`, the robot's pick and place, a bear's throw) is a generator
that yields `Motion`s. The runner starts each motion when the previous one ends, so the code
between two `yield`s sees the world as it is at that moment (where the cube really is now).
Every motion is advanced from the world's fixed-rate clock, so scripts are deterministic.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Phase:
    """What the actor is doing: its gesture and its motion-level action (IRL paper, Table 4)."""

    gesture: str = "Empty"
    motion: str = "stop"
    behaviour: str | None = None  # an HBKN arm behaviour in progress, for ground truth


class Motion:
    """One step of a script. Subclasses implement `begin` and `tick` (True when done)."""

    phase: Phase | None = None

    def begin(self, now: float) -> None:  # pragma: no cover - interface
        pass

    def tick(self, now: float) -> bool:  # pragma: no cover - interface
        return True


@dataclass
class Wait(Motion):
    duration: float
    phase: Phase | None = None
    _end: float = 0.0

    def begin(self, now: float) -> None:
        self._end = now + self.duration

    def tick(self, now: float) -> bool:
        return now >= self._end - 1e-9


@dataclass
class Do(Motion):
    """An instantaneous effect (attach a prop, switch collisions, change a colour)."""

    effect: Callable[[], None]
    phase: Phase | None = None

    def begin(self, now: float) -> None:
        self.effect()

    def tick(self, now: float) -> bool:
        return True


@dataclass
class Until(Motion):
    """Wait until `condition()` holds, at most `timeout` seconds."""

    condition: Callable[[], bool]
    timeout: float
    phase: Phase | None = None
    _end: float = 0.0

    def begin(self, now: float) -> None:
        self._end = now + self.timeout

    def tick(self, now: float) -> bool:
        return self.condition() or now >= self._end


@dataclass
class Script:
    """Runs a generator of motions; `tick` returns True once the generator is exhausted."""

    name: str
    motions: Iterator[Motion]
    current: Motion | None = None
    finished: bool = False
    phase: Phase = field(default_factory=Phase)
    started_at: float = 0.0

    def tick(self, now: float) -> bool:
        while not self.finished:
            if self.current is None:
                try:
                    self.current = next(self.motions)
                except StopIteration:
                    self.finished = True
                    break
                if self.current.phase is not None:
                    self.phase = self.current.phase
                self.current.begin(now)
            if not self.current.tick(now):
                return False
            self.current = None
        return True


@dataclass
class Parallel(Motion):
    """Several motions at once (both hands waving); done when all are done."""

    motions: tuple[Motion, ...]
    phase: Phase | None = None

    def begin(self, now: float) -> None:
        self._done = [False] * len(self.motions)
        for m in self.motions:
            m.begin(now)

    def tick(self, now: float) -> bool:
        for k, m in enumerate(self.motions):
            if not self._done[k]:
                self._done[k] = m.tick(now)
        return all(self._done)
