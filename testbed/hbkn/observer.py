"""What the bear perceives of the human and its toys, from marker samples alone.

The HBKN paper's robot "senses object information and human arm behavior information" with
its vision system (Fig. 1). `HumanObserver` takes the tracker's samples (the contract's
`MarkerSample`: the human's palms and the props, with noise and dropouts) and keeps:

- motion on every marker (testbed/hbkn/motion.py), the input of attention's eq. 1;
- the last position seen of each marker, each toy's resting height, where each palm first
  rested (its home);
- cuts of the palms' trajectories at pauses (testbed/hbkn/segment.py), each recognised by DTW
  against the bear's own recorded behaviours (testbed/hbkn/templates.py). A cut whose hand
  came nearer to some other prop than to the bear's toys, or stayed further than GATE from
  them (the human making coffee on the same table), is not addressed to the bear; a cut that
  only brings the palms back home (`way_home`) is no behaviour at all.

It does not decide anything (testbed/hbkn/bear_mind.py does) and never sees a simulator:
samples in, recognised behaviours out. Testable on hand-written samples.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from testbed.contract.markers import MarkerSample
from testbed.hbkn.motion import MotionDetector
from testbed.hbkn.segment import PauseSegmenter
from testbed.hbkn.templates import BehaviourRecognizer, nearest_object

GATE = 0.5  # m: a behaviour addressed to the bear comes at least this close to one of its toys
HOME_RADIUS = 0.08  # m: a palm this close to where it first rested is back at rest
HOME_DETOUR = 0.03  # m: how much further from home than where it set off a palm on its way home goes
HELD_LIFT = 0.03  # m above its resting height, near a palm: the object is in the human's hand
HELD_REACH = 0.13  # m: how near a palm an object in the human's hand is
BUFFER_SECONDS = 40.0  # recent samples kept, for the objects' tracks during a cut
PALMS = ("hand_right", "hand_left")


@dataclass
class Recognised:
    """One cut of the human's motion, recognised: when it ended, the behaviour DTW found and
    its distance, the toy it came nearest, and whether it was addressed to the bear."""

    time: float
    behaviour: str
    distance: float
    target: str | None
    accepted: bool
    note: str = ""

    def to_dict(self) -> dict:
        return {"time": round(self.time, 2), "behaviour": self.behaviour, "distance": round(self.distance, 3),
                "object": self.target, "accepted": self.accepted, "note": self.note}


class HumanObserver:
    """Marker samples -> motion, positions and recognised behaviours.

    `markers`: every marker the tracker reports (palms and props); `toys`: the bear's own
    objects among them; `rate_hz`: the tracker's rate.
    """

    def __init__(self, markers: Sequence[str], toys: Sequence[str], rate_hz: float,
                 recognizer: BehaviourRecognizer | None = None, log: list[str] | None = None):
        self.markers = list(markers)
        self.toys = list(toys)
        self.recognizer = recognizer or BehaviourRecognizer()
        self.detectors = {name: MotionDetector(rate_hz=rate_hz) for name in self.markers}
        self.segmenter = PauseSegmenter()
        self.buffer: deque[MarkerSample] = deque(maxlen=int(BUFFER_SECONDS * rate_hz))
        self.last_seen: dict[str, np.ndarray] = {}
        self.rest_height: dict[str, float] = {}
        self.home: dict[str, np.ndarray] = {}  # where each palm was first seen resting
        self.recognised: list[Recognised] = []
        self.log = [] if log is None else log  # what it ignored and why
        self._ignoring = False  # the human's motion is not a behaviour until the hands are home
        self._ignored = 0

    # ------------------------------------------------------------------ sensing

    def push(self, sample: MarkerSample, listening: bool = True) -> list[Recognised]:
        """Take in one sample; the cuts it finished, recognised (accepted or not). While not
        `listening` (the bear waits for an object it asked for) a cut is no behaviour."""
        self.buffer.append(sample)
        for name, pos in sample.positions.items():
            self.detectors[name].push(pos)
            if not np.isnan(pos).any():
                self.last_seen[name] = pos
                if name in self.toys and name not in self.rest_height:
                    self.rest_height[name] = float(pos[2])
                if name in PALMS and name not in self.home:
                    self.home[name] = pos
        nan = np.full(3, np.nan)
        row = np.concatenate([sample.positions.get(p, nan) for p in PALMS])
        found = []
        for start, end, hands in self.segmenter.push(sample.time, row):
            item = self._cut(start, end, hands, listening)
            if item is not None:
                found.append(item)
        if self._ignoring and self._ignored and not self.segmenter.active and self.hands_home():
            self._ignoring = False
        return found

    def _cut(self, start: float, end: float, hands: np.ndarray, listening: bool) -> Recognised | None:
        samples = [s for s in self.buffer if start - 1e-9 <= s.time <= end + 1e-9]
        if len(samples) != len(hands):  # the buffer and the cut disagree: align on the cut's length
            samples = samples[-len(hands):]
        props = [n for n in self.markers if n not in PALMS]
        tracks = {n: np.array([s.positions[n] for s in samples]) for n in props}
        acting = hands[:, :3]
        if self._ignoring or not listening:
            self._ignored += 1
            self.log.append(f"{end:.1f}s: the human's motion {start:.1f}-{end:.1f}s is not a behaviour (ignored)")
            return None
        if self.way_home(hands):
            self.log.append(f"{end:.1f}s: the human's hand going home {start:.1f}-{end:.1f}s is not a behaviour")
            return None
        near = nearest_object(acting, [tracks[n] for n in props]) if props else None
        nearest = props[near] if near is not None else None
        toys = [n for n in self.toys if n in tracks]
        result = self.recognizer.recognise(hands, [tracks[n] for n in toys])
        toy = toys[nearest_object(acting, [tracks[n] for n in toys])] if toys else None
        gap = np.inf
        if toy is not None:
            d = np.linalg.norm(tracks[toy] - acting, axis=1)
            gap = float(np.nanmin(d)) if not np.isnan(d).all() else np.inf
        accepted = nearest in self.toys and gap <= GATE
        note = "" if accepted else f"not addressed to the bear (nearest {nearest}, {gap:.2f} m from its toys)"
        item = Recognised(end, result.label, result.distance, toy, accepted, note)
        self.recognised.append(item)
        return item

    def ignore_motion(self) -> None:
        """The human's next motion, until the hands are back at rest, is not a behaviour for the
        bear (a script's stand-in for the paper's colour patches, which marked behaviours)."""
        self._ignoring, self._ignored = True, 0

    # ------------------------------------------------------------------ what it knows

    @property
    def human_active(self) -> bool:
        """A cut is open: the human's hands are moving."""
        return self.segmenter.active

    def moving(self) -> dict[str, bool]:
        """Motion on the human (either palm) and on each toy, for attention (eq. 1)."""
        right = self.detectors["hand_right"]
        left = self.detectors.get("hand_left", right)
        out = {"human": right.moving or left.moving}
        out.update({toy: self.detectors[toy].moving for toy in self.toys})
        return out

    def hands_home(self) -> bool:
        """Are the human's palms back where they rest (within HOME_RADIUS of where first seen)?"""
        return all(np.linalg.norm(self.last_seen[h] - self.home[h]) < HOME_RADIUS
                   for h in self.home if h in self.last_seen)

    def way_home(self, hands: np.ndarray) -> bool:
        """Is a cut (rows of both palms, PALMS' order) only the palms going back home? Every
        palm with a home ends within HOME_RADIUS of it, one of them set off further away, and
        none went more than HOME_DETOUR further from home than where it set off.

        A script's behaviour sets off from home and comes back to it in one cut. A person in the
        seat who holds a behaviour's end (a point held) for longer than the segmenter's pause
        cuts it there, and the way back (the rest key) is a cut of its own, which DTW would
        otherwise read as the nearest behaviour (a throw)."""
        set_off = False
        for k, palm in enumerate(PALMS):
            if palm not in self.home:
                continue
            track = hands[:, 3 * k:3 * k + 3]
            seen = track[~np.isnan(track).any(axis=1)]
            if len(seen) == 0:
                continue
            away = np.linalg.norm(seen - self.home[palm], axis=1)
            if away[-1] >= HOME_RADIUS or away.max() > away[0] + HOME_DETOUR:
                return False
            set_off = set_off or away[0] >= HOME_RADIUS
        return set_off

    def held_by_human(self, obj: str) -> bool:
        """Is the object near a palm and lifted above where it rested?"""
        pos = self.last_seen.get(obj)
        if pos is None or obj not in self.rest_height:
            return False
        palms = [self.last_seen[h] for h in PALMS if h in self.last_seen]
        near = any(np.linalg.norm(pos - p) < HELD_REACH for p in palms)
        return near and pos[2] > self.rest_height[obj] + HELD_LIFT
