"""A person's hand: the working hand of the simulated human, driven by someone in the browser seat.

While a person holds the seat, the human's scripts wait and the working hand goes where the
person sends it, at a human pace: each new goal (a point clicked on the table, a nudge of a
key, the palm's gizmo) becomes a minimum-jerk move of the hand's PD-driven palm from where
its set-point is now, lasting as long as a person's reach of that length takes (PACE_LINEAR,
PACE_ANGULAR, never under MIN_MOVE). Nothing is teleported: the palm is slowed by what it
touches and pushes what is in its way, exactly as under the scripts.

The hand closes into the IRL paper's gestures (Table 1: Grip, GripTrans, Spoon, Hold) and
opens (Empty). A grasp forms only where the fingers really close on a prop: once the hand is
closed, a prop is held if at least GRASP_FINGERS of the four fingers' tips end within
GRASP_REACH of its bounds (measured from the scripted grasps of the cube, the cup, the pot's
handle and the spoon: 0 to 1.7 cm). Contacts between the hand and the props round the closing
fingers are off while they close (the scripts turn them off before the hand comes down), so
posed fingers do not shove what they close on; they come back once the hand is clear of the
prop (CLEAR). Pouring and spooning are the containers' own geometry (containers.py): a pour
happens only with the spout over the cup past the angle, a spoonful only where the bowl dipped
under the can's rim; a held spoon (and the hand) pass into a solid's source as the scripted
spooning lets them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from testbed.errors import BadInput, Problem
from testbed.sim.bodies import Body
from testbed.sim.gestures import FINGERS
from testbed.sim.hand import Hand, Move
from testbed.sim.motion import Phase

#: A person's reach: palm speed (m/s) and wrist turn (rad/s) of a move, and the shortest move (s).
PACE_LINEAR = 0.35
PACE_ANGULAR = np.radians(120.0)
MIN_MOVE = 0.25
#: The fingers' closing and opening, seconds (the scripted human's CLOSE and OPEN).
CLOSE_TIME, OPEN_TIME = 0.35, 0.3
#: A prop is taken when this many fingertips end within GRASP_REACH (m) of its bounds.
GRASP_FINGERS = 2
GRASP_REACH = 0.02
#: Props whose bounds come within this (a finger's length, m) of the palm or a fingertip have their contacts with
#: the hand turned off while the fingers close; they come back once the hand is CLEAR of them.
NEAR = 0.12
CLEAR = 0.01
#: The gestures a person can close the hand into, and the open hand.
PERSON_GESTURES = ("Grip", "GripTrans", "Spoon", "Hold")
OPEN = "Empty"
#: Where the palm may be sent: above the table top (m), and the drive's tilt limits (rad).
MIN_PALM_HEIGHT = 0.02
MAX_PALM_HEIGHT = 0.6
TILT_LIMIT = np.radians(120.0)
#: Labels of the motion-level actions (IRL paper, Table 4) a person's moves carry.
TRANSPORT_EMPTY, TRANSPORT_LOADED, GRASP, RELEASE = "transport empty", "transport loaded", "grasp", "release"


@dataclass
class PersonHand:
    """The working hand under a person's control: goals in, moves and grasps out."""

    hand: Hand
    props: dict[str, Body]
    table_height: float
    reach: tuple[np.ndarray, float]  # (the shoulder's x, y) and how far the arm reaches (m)
    spoon_sources: tuple[Body, ...] = ()  # props a held spoon may dip into (a solid's source)
    motion: Move | None = None  # the palm's move under way
    fingers: Move | None = None  # the fingers' closing or opening under way (alongside a move)
    _pending_gesture: str | None = None  # a gesture whose close ends in a grasp check
    _unclear: set[str] = field(default_factory=set)  # props whose contacts wait to come back
    events: list[str] = field(default_factory=list)  # what the person's hand did, for whoever drives

    # ------------------------------------------------------------------ the person's inputs

    @property
    def busy(self) -> bool:
        return self.motion is not None or self.fingers is not None

    def goal(self) -> np.ndarray:
        """Where the palm is going (its drive set-point's goal, or where it is)."""
        return (self.motion.goal if self.motion is not None and self.motion.goal is not None
                else self.hand.drive).copy()

    def move_to(self, drive, now: float) -> np.ndarray:
        """Send the palm to a drive goal (x, y, z, yaw, pitch, roll), clipped to what the arm
        can reach; the move starts from the hand's set-point now. Returns the goal taken."""
        goal = self._clip(np.asarray(drive, float))
        start = self.hand.drive
        linear = float(np.linalg.norm(goal[:3] - start[:3]))
        angular = float(np.abs(goal[3:] - start[3:]).max())
        duration = max(MIN_MOVE, linear / PACE_LINEAR, angular / PACE_ANGULAR)
        held = self.hand.held is not None
        phase = Phase(self.hand.gesture, TRANSPORT_LOADED if held else TRANSPORT_EMPTY)
        self.motion = self.hand.move(goal, duration, phase=phase)
        self.motion.begin(now)
        return goal

    def nudge(self, delta, now: float) -> np.ndarray:
        """Move by (dx, dy, dz, dyaw, dpitch, droll) from where the palm is going."""
        return self.move_to(self.goal() + np.asarray(delta, float), now)

    def shape(self, gesture: str, now: float) -> None:
        """Close the hand into `gesture` (one of PERSON_GESTURES) or open it (OPEN)."""
        if gesture != OPEN and gesture not in PERSON_GESTURES:
            raise BadInput("hand", Problem("gesture", f"one of {', '.join(PERSON_GESTURES)} or {OPEN}",
                                           repr(gesture)))
        hand = self.hand
        self._pending_gesture = None  # a new shape replaces an unfinished close
        if gesture == OPEN:
            phase = Phase(OPEN, RELEASE if hand.held is not None else TRANSPORT_EMPTY)
            self._shape(hand.shape(OPEN, OPEN_TIME, phase, at_half=self._let_go), now)
            return
        if hand.held is None:
            for name in self._near_props():
                hand.body.set_collision_with(self.props[name], False)
                self._unclear.add(name)
            self._pending_gesture = gesture
        self._shape(hand.shape(gesture, CLOSE_TIME, Phase(gesture, GRASP)), now)

    # ------------------------------------------------------------------ each step

    @property
    def phase(self) -> Phase | None:
        """What the hand is doing: the fingers' closing or opening, else the palm's move."""
        for motion in (self.fingers, self.motion):
            if motion is not None and motion.phase is not None:
                return motion.phase
        return None

    def tick(self, now: float) -> None:
        """Advance the palm's move and the fingers' shape (each on its own: a person may close
        the hand on the way); a finished close checks what the fingers closed on."""
        if self.fingers is not None and self.fingers.tick(now):  # (a finished Move zeroes both rates:
            self.fingers = None                                   # the palm's is set again just below)
            if self._pending_gesture is not None:
                self._grasp_check()
        if self.motion is not None and self.motion.tick(now):
            self.motion = None
        self._restore_clear()

    def _shape(self, motion: Move, now: float) -> None:
        self.fingers = motion
        motion.begin(now)

    # ------------------------------------------------------------------ grasping

    def fingertip_gaps(self, prop: Body) -> dict[str, float]:
        """How far each finger's tip is from `prop`'s bounds (m; 0 inside them)."""
        lo, hi = prop.aabb()
        gaps = {}
        for finger in FINGERS:
            tip = np.array(self.hand.body.link_pose(f"{finger}_tip").position)
            gaps[finger] = float(np.linalg.norm(np.maximum(0.0, np.maximum(lo - tip, tip - hi))))
        return gaps

    def _grasp_check(self) -> None:
        self._pending_gesture = None
        hand = self.hand
        best, touching = None, 0
        for name in sorted(self._unclear):
            prop = self.props[name]
            count = sum(gap <= GRASP_REACH for gap in self.fingertip_gaps(prop).values())
            if count >= GRASP_FINGERS and count > touching:
                best, touching = name, count
        if best is None:
            self.events.append(f"closed into {hand.gesture} on nothing")
            return
        hand.attach(self.props[best])
        self._unclear.discard(best)  # contacts stay off while it is held (as under the scripts)
        self._spoon_passes(True)
        self.events.append(f"took {best} ({hand.gesture}, {touching} fingertips on it)")

    def _let_go(self) -> None:
        prop = self.hand.release()
        if prop is not None:
            self._spoon_passes(False, prop)
            self._unclear.add(prop.name)
            self.events.append(f"let go of {prop.name}")

    def _spoon_passes(self, on: bool, prop: Body | None = None) -> None:
        """A held spoon, and the hand, pass into a solid's source (the scripted dip's contacts)."""
        spoon = prop if prop is not None else self.hand.held
        if spoon is None or "bowl" not in spoon.links:
            return
        for source in self.spoon_sources:
            spoon.set_collision_with(source, not on)
            self.hand.body.set_collision_with(source, not on)

    def _near_props(self) -> list[str]:
        points = [np.array(self.hand.palm().position)] + [
            np.array(self.hand.body.link_pose(f"{f}_tip").position) for f in FINGERS]
        near = []
        for name, prop in self.props.items():
            lo, hi = prop.aabb()
            if min(np.linalg.norm(np.maximum(0.0, np.maximum(lo - x, x - hi))) for x in points) <= NEAR:
                near.append(name)
        return near

    def _restore_clear(self) -> None:
        """Contacts back with each prop the hand is now clear of (its lowest point is no longer
        within CLEAR of the prop's bounds), unless the hand holds it or is closing on it."""
        if not self._unclear or self._pending_gesture is not None:
            return
        lo_h, hi_h = self.hand.body.aabb()
        for name in list(self._unclear):
            if self.hand.held is not None and self.hand.held.name == name:
                self._unclear.discard(name)
                continue
            lo, hi = self.props[name].aabb()
            gap = np.maximum(0.0, np.maximum(lo - hi_h, lo_h - hi))
            if float(np.linalg.norm(gap)) > CLEAR:
                self.hand.body.set_collision_with(self.props[name], True)
                self._unclear.discard(name)

    # ------------------------------------------------------------------ limits

    def _clip(self, goal: np.ndarray) -> np.ndarray:
        if goal.shape != (6,) or not np.isfinite(goal).all():
            raise BadInput("hand", Problem("goal", "six finite numbers (x, y, z, yaw, pitch, roll)",
                                           repr(goal.tolist())))
        shoulder, reach = self.reach
        offset = goal[:2] - shoulder
        distance = float(np.linalg.norm(offset))
        if distance > reach:
            goal[:2] = shoulder + offset * (reach / distance)
        goal[2] = float(np.clip(goal[2], self.table_height + MIN_PALM_HEIGHT, self.table_height + MAX_PALM_HEIGHT))
        goal[4:] = np.clip(goal[4:], -TILT_LIMIT, TILT_LIMIT)
        return goal

