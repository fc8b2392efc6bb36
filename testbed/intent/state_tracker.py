"""From a stream of per-frame readings to MDP steps: the `StateTracker`.

Perception reads a state in every camera frame, and now and then it misreads one (a hand
over the cup, a cube half hidden). The tracker turns the stream into the (state, action,
next_state) steps the model learns from and the suggestion is checked against:

- a new state is believed from evidence over time, not from one frame: once it has been read
  in at least `HOLD_FRAMES` of the last `VOTE_FRAMES` readable frames, including the latest,
  since at least `HOLD_SECONDS` ago (a frame that encodes to no state is no evidence either
  way). Without misreads that is `HOLD_FRAMES` frames in a row, as before; with them, a frame
  or two read wrong in between neither makes a state (a grasp misread as the hand opens, a
  random reading) nor delays the one the scene is in;
- the action of a change a -> b is the action whose effect takes a to b (the task model's
  preconditions and effects); when b is two steps from a (a state too brief to be held),
  the shortest way there; a change no action explains is adopted without a step (counted
  in `unexplained`);
- actions that leave the state unchanged (a second spoonful, more water) are seen by their
  cues (`encoders.Cue`): the prop in hand goes to its place and leaves it again; such a cue
  gives a self-loop step unless a state change already accounted for the action.

- `stop` (Table 1: the Empty gesture) shows as the free, open hand held still for
  `STOP_SECONDS` where the task allows stopping, once the human has worked: a stop is a
  step only after some other step (or state change) since the start or the last stop. A
  human who has done nothing yet has taken no step, however long the hand rests, and a
  second rest with nothing done in between is the same pause. A recorded demonstration's end
  marks it too (`close_trial`), if it was not seen already. A rest survives up to
  `MISREAD_FRAMES` frames in a row that do not show it (a hand read as holding something, a
  state change read for a frame): the rest's time counts on, and the stop is taken on a frame
  that shows the rest, within `REST_RADIUS_PX` of where the rest is (a late frame, the last one
  delivered again, is still for a frame, even while the hand moves on); a dropped frame
  allows the hand twice the move of one frame. While the robot arm is at work
  (`arm_busy`: the arm knows what it is doing) a resting hand is a human waiting for the
  team, not a stop; and after a step of the arm's (`arm_stepped`) the human has to work
  again before a rest is a stop, as at the start.
- **Home.** The hand's home is where it first rested (the start's rest, the mean of its
  frames, before the human worked), and then where the last stop was taken. A scripted human only
  ever pauses there, between actions; a person in the browser's seat also stops to think
  with the open hand over a cube. With `stop_at_home` (the intention agent sets it while a
  person drives the hand, `feed`), a rest is a stop only within `HOME_RADIUS_PX` of home: a
  pause anywhere else is a person thinking, and the stop is the hand brought back home and
  kept still (the seat's rest key). Without it, the rule is the scripts' (any rest).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

from testbed.intent.encoders import Cue, StateEncoder
from testbed.intent.episodes import Step
from testbed.intent.scene_reading import SceneReading

HOLD_SECONDS = 0.2
"""How long a new state must be read, frame after frame, before it is believed."""

HOLD_FRAMES = 3
"""... and in at least this many frames of the last `VOTE_FRAMES` (in a row, without misreads)."""

VOTE_FRAMES = 5
"""The readable frames a new state's evidence is counted over."""

MISREAD_FRAMES = 3
"""The most frames in a row that may contradict a rest without ending it (0.3 s at 10 Hz: a
hand that really moves on moves for longer)."""

MAX_GAP = 2
"""The most actions one observed change may stand for."""

STOP_SECONDS = 1.2
"""How long the open, empty hand must rest for a stop."""

STILL_PX = 1.5
"""The most the hand may move between two frames (overhead pixels, per camera period) and
count as still."""

REST_RADIUS_PX = 4.0
"""... and the most it may be from where the rest is (the mean of the rest's frames): a frame
the camera delivered twice looks still, wherever the hand is going."""

HOME_RADIUS_PX = 8.0
"""With `stop_at_home`: the most a stop's rest may be from the hand's home (overhead pixels;
5 cm at the overview's 6.2 mm a pixel, a palm's width)."""


@dataclass
class _CueState:
    cue: Cue
    inside: bool = False
    entered_at_step: int = 0


@dataclass
class StateTracker:
    encoder: StateEncoder
    hold_seconds: float = HOLD_SECONDS
    hold_frames: int = HOLD_FRAMES
    state: int | None = None
    steps: list[Step] = field(default_factory=list)
    step_times: list[float] = field(default_factory=list)
    unexplained: int = 0
    frames: int = 0
    unreadable: int = 0
    _recent: deque = field(default_factory=lambda: deque(maxlen=VOTE_FRAMES))  # (time, state) of readable frames
    _cues: list[_CueState] = field(default_factory=list)
    _hand: tuple[float, float] | None = None
    _still_since: float | None = None
    _unrested: int = 0  # frames in a row since the last one that showed the rest
    _rest_at: tuple[float, float] = (0.0, 0.0)  # where the rest is: the mean of its frames' hands
    _rested: int = 0  # frames of the rest so far
    _hand_time: float | None = None  # when the hand last seen was seen
    _period: float | None = None  # the camera's period: the shortest gap between two frames with a hand
    _worked: bool = False  # a step or a state change since the start or the last stop
    _home: tuple[float, float] | None = None  # where the hand rests: see the module doc
    _home_open: bool = True  # the first rest: home follows it until it ends or the human works

    def __post_init__(self) -> None:
        self._cues = [_CueState(c) for c in self.encoder.cues]

    @property
    def task(self):
        return self.encoder.task

    @property
    def last_step(self) -> Step | None:
        return self.steps[-1] if self.steps else None

    def feed(self, reading: SceneReading, arm_busy: bool = False, stop_at_home: bool = False) -> list[Step]:
        """One frame's reading; returns the steps it completed (usually none). `arm_busy`: the
        robot arm is carrying out a move (a resting hand then waits, it does not stop);
        `stop_at_home`: a rest is a stop only at the hand's home (a person drives the hand:
        the module doc)."""
        self.frames += 1
        new: list[Step] = []
        s = self.encoder.encode(reading)
        if s is None:
            self.unreadable += 1
        else:
            self._recent.append((reading.time, s))
            if s != self.state:
                new += self._hold(s, reading.time, adopt=self.state is None)
        self._record(new, reading.time)
        cued = self._watch_cues(reading) + self._watch_stop(reading, arm_busy, stop_at_home)
        self._record(cued, reading.time)
        return new + cued

    def _record(self, steps: list[Step], time: float) -> None:
        self.steps.extend(steps)
        self.step_times.extend([time] * len(steps))
        stop = self.task.stop
        if any(st.action != stop for st in steps):
            self._work()

    @property
    def home(self) -> tuple[float, float] | None:
        """Where the hand rests (overhead pixels; the module doc), if it has rested yet."""
        return self._home

    def _work(self) -> None:
        self._worked, self._home_open = True, False

    def arm_stepped(self) -> None:
        """The last step was the arm's: the human waits for the team, and a rest is a stop
        only once the human has worked again."""
        self._worked, self._still_since = False, None

    @property
    def pending(self) -> bool:
        """A state other than the believed one is gathering evidence (read in more than one of
        the recent frames): a rest is not a stop while the scene may be changing."""
        counts: dict[int, int] = {}
        for _, s in self._recent:
            if s != self.state:
                counts[s] = counts.get(s, 0) + 1
        return any(n > 1 for n in counts.values())

    def close_trial(self) -> Step | None:
        """The demonstration ended: a `stop` step where the task allows one."""
        task = self.task
        if self.state is None or not task.available[self.state, task.stop]:
            return None
        step = Step(self.state, task.stop, self.state)
        if self.steps and self.steps[-1] == step:
            return None  # the rest at the end was seen
        self.steps.append(step)
        self.step_times.append(self.step_times[-1] if self.step_times else 0.0)
        return step

    # ------------------------------------------------------------------ state changes

    def _hold(self, s: int, now: float, adopt: bool = False) -> list[Step]:
        """The latest frame read `s`: believe it if the recent frames bear it out."""
        times = [t for t, r in self._recent if r == s]
        if len(times) < self.hold_frames or now - times[0] < self.hold_seconds - 1e-9:
            return []
        previous, self.state = self.state, s
        self._recent.clear()
        self._recent.append((now, s))
        if adopt:
            return []
        self._work()
        steps = self.explain(previous, s)
        if not steps:
            self.unexplained += 1
        return steps

    def explain(self, a: int, b: int) -> list[Step]:
        """The fewest actions (at most MAX_GAP) that take state a to b, as steps."""
        task = self.task
        frontier = deque([(a, [])])
        seen = {a}
        while frontier:
            s, path = frontier.popleft()
            if len(path) >= MAX_GAP:
                continue
            for act in range(task.n_actions):
                s2 = task.effects.get((s, act))
                if s2 is None or s2 == s or s2 in seen:
                    continue
                steps = path + [Step(s, act, s2)]
                if s2 == b:
                    return steps
                seen.add(s2)
                frontier.append((s2, steps))
        return []

    # ------------------------------------------------------------------ self-loop cues

    def _watch_cues(self, reading: SceneReading) -> list[Step]:
        out = []
        for cs in self._cues:
            inside = _in_zone(cs.cue, reading)
            if inside and not cs.inside:
                cs.inside, cs.entered_at_step = True, len(self.steps)
            elif not inside and cs.inside:
                cs.inside = False
                out += self._cue_done(cs)
        return out

    def _cue_done(self, cs: _CueState) -> list[Step]:
        task = self.task
        act = task.action_index(cs.cue.action)
        if any(step.action == act for step in self.steps[cs.entered_at_step:]):
            return []  # a state change already stood for it
        if self.state is not None and task.effects.get((self.state, act)) == self.state:
            return [Step(self.state, act, self.state)]
        return []


    def _watch_stop(self, reading: SceneReading, arm_busy: bool = False, stop_at_home: bool = False) -> list[Step]:
        hand, previous, then = reading.hand, self._hand, self._hand_time
        if hand is not None:  # stillness is against the hand last seen (a frame without it is a misread)
            if then is not None and reading.time > then:
                self._period = min(self._period or math.inf, reading.time - then)
            self._hand, self._hand_time = hand, reading.time
        free = reading.held is None and reading.gesture == "Empty" and hand is not None
        if arm_busy:
            self._still_since = None
            return []
        # STILL_PX per camera period (the shortest gap between frames: a dropped frame doubles it)
        frames = max(1.0, (reading.time - then) / self._period) if then is not None and self._period else 1.0
        still = free and previous is not None and math.dist(hand, previous) <= STILL_PX * frames
        if still and self._still_since is not None and math.dist(hand, self._rest_at) > REST_RADIUS_PX:
            still = False  # still for a frame, but away from where the rest is (a frame delivered twice)
        if not still:
            self._unrested += 1
            if self._unrested > MISREAD_FRAMES:
                self._still_since = None
                self._home_open = self._home_open and self._home is None
            return []
        self._unrested = 0
        if self._still_since is None:
            self._still_since, self._rest_at, self._rested = reading.time, hand, 1
        else:  # where the rest is: the mean of its frames' hands
            self._rested += 1
            self._rest_at = tuple(a + (h - a) / self._rested for a, h in zip(self._rest_at, hand))
        if self._home_open:
            self._home = self._rest_at
        task = self.task
        if (not self._worked or self.state is None or self.pending
                or reading.time - self._still_since < STOP_SECONDS - 1e-9
                or not task.available[self.state, task.stop]):
            return []
        if stop_at_home and self._home is not None and math.dist(self._rest_at, self._home) > HOME_RADIUS_PX:
            return []  # a person's pause away from home: thinking, not the end
        self._worked, self._home = False, self._rest_at
        return [Step(self.state, task.stop, self.state)]


def _in_zone(cue: Cue, reading: SceneReading) -> bool:
    if reading.held != cue.prop or cue.prop not in reading.positions:
        return False
    if cue.near not in reading.positions:
        return False
    x, y, z = reading.positions[cue.prop]
    nx, ny, nz = reading.positions[cue.near]
    if math.hypot(x - nx, y - ny) > cue.radius:
        return False
    return cue.rise is None or z - nz >= cue.rise
