"""The simulated human: performs the task actions of both papers as physical hand motions.

Each action of a task's vocabulary (`grasp pot`, `place blue`, `Pu toy_car`) becomes a script of
minimum-jerk reaches tracked by the hand's PD motors, with the gesture that goes with each
phase (IRL paper, Table 1) and the motion-level action of Table 4 (transport empty, grasp,
transport loaded, release, stop) as ground-truth labels. Props are held by a constraint made
at grasp and removed at release; pouring tilts the pot over the cup and spooning dips the
spoon into the can, and the cup's content changes only if that really happened
(`containers.py`). The eight arm behaviours of the HBKN paper live in `behaviours.py`.

Every run varies in speed, amplitude and timing, drawn from the world's seeded generator.
The human gets the world's `Stage` (stage.py), never the world itself.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

from testbed.contract.snapshot import Pose
from testbed.errors import BadInput, Problem
from testbed.sim import behaviours
from testbed.sim.bodies import Body
from testbed.sim.gestures import gesture_vector
from testbed.sim.hand import YAW_FORWARD, Hand, palm_down
from testbed.sim.motion import Do, Motion, Phase, Script, Until, Wait
from testbed.sim.person import PersonHand
from testbed.sim.poses import from_euler, upright, yaw_of
from testbed.sim.stage import Stage
from testbed.sim.trajectory import wrap_near
from testbed.tasks.motions import MOTIONS, motion
from testbed.tasks.spec import TaskAction

#: The gesture a hand closes into, and carries a prop with, when the task's action names none
#: (each action's `gesture` in the task file: Table 1's Hold for the cup, GripTrans the pot ...).
DEFAULT_GRIP = "Grip"
#: Gestures that wrap the fingers round a prop: the palm is placed so that the fingertips
#: close on the prop's far side (from the hand's forward kinematics), not at a fixed frame.
WRAP_GESTURES = ("Grip", "Hold")

#: Base durations of the movement parts, seconds (divided by the run's speed factor).
REACH, DESCEND, CLOSE, LIFT, CARRY, LOWER, OPEN, RETREAT = 1.2, 0.5, 0.35, 0.5, 1.4, 0.5, 0.3, 1.0
#: How high over the grasp point the hand arrives before coming straight down (m).
APPROACH_HEIGHT = 0.07
#: Palm heights above the table top: empty-handed travel, and held props' clearance.
EMPTY_TRAVEL = 0.22
CARRY_CLEARANCE = 0.17
HOLD_CLEARANCE = 0.13
#: How far the human reaches, from a point 25 cm behind the working hand's rest position.
REACH_LIMIT = 1.1
#: The least height the open fingertips keep over a prop just let go of on the way to the rest.
BACK_OFF_CLEARANCE = 0.01

# Motion-level actions of the IRL paper's Table 4.
TRANSPORT_EMPTY, TRANSPORT_LOADED, GRASP, RELEASE, STOP = (
    "transport empty", "transport loaded", "grasp", "release", "stop")


@dataclass(frozen=True)
class Variation:
    """Per-run variation of one action: speed factor, amplitude factor, extra pause (s),
    finger-shape jitter (rad) and a small offset of where the hand aims (m)."""

    speed: float = 1.0
    amplitude: float = 1.0
    pause: float = 0.0
    jitter: float = 0.0
    aim: tuple[float, float] = (0.0, 0.0)

    @classmethod
    def draw(cls, rng: np.random.Generator, spread: float) -> Variation:
        if spread <= 0:
            return cls()
        return cls(speed=float(rng.uniform(1 - 0.2 * spread, 1 + 0.25 * spread)),
                   amplitude=float(rng.uniform(1 - 0.15 * spread, 1 + 0.15 * spread)),
                   pause=float(rng.uniform(0.0, 0.25 * spread)),
                   jitter=float(0.06 * spread),
                   aim=tuple(float(v) for v in rng.uniform(-0.004 * spread, 0.004 * spread, 2)))

    def t(self, seconds: float) -> float:
        return seconds / self.speed


@dataclass
class ActionRecord:
    """One performed action, with the simulated times it started and ended."""

    name: str
    start: float
    end: float | None = None
    behaviour: str | None = None
    target: str | None = None


@dataclass
class SimulatedHuman:
    """The human's two hands on the stage (the world hands it the stage, not itself)."""

    stage: Stage
    hands: dict[str, Hand]
    working_side: str
    rng: np.random.Generator
    spread: float = 1.0  # 0 gives the nominal motion every time
    script: Script | None = None
    action: TaskAction | None = None
    variation: Variation = field(default_factory=Variation)
    history: list[ActionRecord] = field(default_factory=list)
    #: The working hand under a person's control (the browser seat; person.py), and whether a
    #: person waits for the scripted action under way to end before they take it.
    person: PersonHand | None = None
    seat_wanted: bool = False

    # ------------------------------------------------------------------ interface

    @property
    def hand(self) -> Hand:
        return self.hands[self.working_side]

    @property
    def busy(self) -> bool:
        return self.script is not None

    def holding(self) -> dict[str, str | None]:
        return {h.name: (h.held.name if h.held else None) for h in self.hands.values()}

    def phase(self) -> Phase:
        if self.script:
            return self.script.phase
        if self.person is not None and self.person.phase is not None:
            return self.person.phase
        return Phase(self.hand.gesture, STOP)

    @property
    def seated(self) -> bool:
        """Whether a person has the working hand, or waits for the scripted action to end."""
        return self.person is not None or self.seat_wanted

    def take_seat(self) -> None:
        """A person takes the working hand: at once if the human is idle, else once the
        scripted action under way has ended (the scripts wait while a person drives)."""
        self.seat_wanted = True
        self._seat_person()

    def hand_back(self) -> None:
        """The person leaves: the scripts go on from wherever the hand was left (a move under
        way stops where its set-point is; what the hand holds, it still holds)."""
        if self.person is not None and self.person.busy:
            self.hand.drive_velocity = np.zeros(6)
            self.hand.finger_velocity = np.zeros_like(self.hand.finger_velocity)
        self.person, self.seat_wanted = None, False

    def _seat_person(self) -> None:
        if not self.seat_wanted or self.script is not None or self.person is not None:
            return
        task = self.stage.task
        rest = np.array(task.human.rest[self.working_side])
        sources = tuple(self.stage.props[p.name] for p in task.props
                        if p.supplies is not None and task.substances.form(p.supplies) == "solid")
        self.person = PersonHand(self.hand, dict(self.stage.props), task.table.height,
                                 (rest[:2] + np.array([0.0, -0.25]), REACH_LIMIT), sources)
        self.seat_wanted = False

    def start(self, name: str) -> None:
        """Begin the named action; BadInput if it is unknown or physically impossible right now
        (whether it is allowed is the intention model's `when:`, never checked here)."""
        if self.busy:
            raise BadInput(f"action {name!r}", Problem("human", "an idle human",
                                                       f"still doing {self.action.name!r}"))
        if self.seated:
            raise BadInput(f"action {name!r}", Problem("human", "the human's hand free for the script",
                                                       "a person in the seat drives it"))
        action = self.stage.task.actions.get(" ".join(name.split()))
        if action is None:
            raise BadInput(f"action {name!r}", Problem(
                "action", f"an action of task {self.stage.task.name} "
                          f"({', '.join(self.stage.task.actions)})", repr(name)))
        self._check_physics(action)
        self.variation = Variation.draw(self.rng, self.spread)
        self.action = action
        self.script = Script(action.name, self._script(action), started_at=self.stage.time)
        self.history.append(ActionRecord(action.name, self.stage.time, behaviour=action.behaviour,
                                         target=action.target))

    def tick(self, now: float) -> None:
        if self.script is not None and self.script.tick(now):
            self.history[-1].end = now
            self.script, self.action = None, None
            self._seat_person()
        if self.person is not None:
            self.person.tick(now)
        for hand in self.hands.values():
            hand.apply()

    def after_step(self) -> None:
        """After each physics step: the fingers posed where the gestures put them."""
        for hand in self.hands.values():
            hand.pose_fingers()

    # ------------------------------------------------------------------ what is physically possible

    def _check_physics(self, a: TaskAction) -> None:
        """Refuse what no hand can do, whatever a task allows: reach a prop beyond the arm's
        length, take a prop with a hand that holds another, take one that another hand (or the
        arm, or the bear) holds or that fell off the table, act with a prop the hand does not
        hold (the motion's `takes` and `needs_held`, testbed/tasks/motions.py)."""
        entry = motion(a.motion)
        where = f"action {a.name!r}"
        held = self.hand.held.name if self.hand.held else None

        def refuse(field_: str, expected: str, got: str) -> None:
            raise BadInput(where, Problem(field_, expected, got))

        if a.target is None:
            return
        self._check_reach(where, self.stage.props[a.target])
        if entry.takes:
            if held is not None:
                refuse("hand", f"a free hand to take {a.target} (a hand holding a prop cannot close on another)",
                       f"holding {held}")
            area = self.stage.task_state().areas[a.target]
            if area == "held":
                refuse("target", f"{a.target} free to take", "another hand holds it")
            if area == "off_table":
                refuse("target", f"{a.target} on the table", "it fell off")
        if entry.needs_held and held != a.target:
            refuse("hand", f"{a.target} in hand (grasp it first)", f"holding {held or 'nothing'}")

    def _check_reach(self, where: str, target: Body) -> None:
        rest = np.array(self.stage.task.human.rest[self.working_side])
        shoulder = rest + np.array([0.0, -0.25, 0.0])
        distance = float(np.linalg.norm(np.array(target.pose().position)[:2] - shoulder[:2]))
        if distance > REACH_LIMIT:
            raise BadInput(where, Problem("target", f"{target.name} within the human's reach "
                                          f"({REACH_LIMIT} m)", f"{distance:.2f} m away"))

    # ------------------------------------------------------------------ scripts

    def _script(self, a: TaskAction) -> Iterator[Motion]:
        """The motion's script (its registry entry's parts, each one of BLOCKS), in the
        action's gesture or, where it names none, the motion's."""
        entry = motion(a.motion)
        gesture = a.gesture or entry.gesture
        for part in entry.script:
            yield from BLOCKS[part.block](self, a, gesture, **part.options)

    # Building blocks, shared by the task actions and the HBKN behaviours ---------------

    def table(self) -> float:
        return self.stage.task.table.height

    def grasp_yaw(self, prop: Body) -> float:
        """Palm yaw for grasping: the prop's grasp frame turned by the quarter turn that
        points the fingers most nearly away from the human."""
        yaw = yaw_of(prop.link_pose("grasp").orientation)
        options = [yaw + k * np.pi / 2 for k in range(4)]
        return min(options, key=lambda v: abs(wrap_near(v, YAW_FORWARD) - YAW_FORWARD) + abs(v - yaw) * 1e-6)

    def reach(self, hand: Hand, goal, seconds: float, gesture: str | None = None,
              over: float | None = None, phase: Phase | None = None) -> Motion:
        """A reaching arc to `goal` (6 drive values) whose mid-way palm height is at least `over`."""
        goal = np.asarray(goal, float)
        arc = 0.0
        if over is not None:
            mid = (hand.drive[2] + goal[2]) / 2
            arc = max(0.0, over - mid)
        return hand.move(goal, self.variation.t(seconds), gesture, arc * self.variation.amplitude
                         if arc else 0.0, phase)

    def rest_drive(self, side: str | None = None) -> np.ndarray:
        """The drive set-point (x, y, z, yaw, pitch, roll) of a hand at rest: the task's rest
        for that hand, palm down."""
        return np.array([*self.stage.task.human.rest[side or self.working_side], *palm_down()], float)

    def rest(self, side: str | None = None, phase: Phase | None = None) -> Iterator[Motion]:
        hand = self.hands[side or self.working_side]
        yield self.reach(hand, self.rest_drive(hand.side), RETREAT, "Empty", over=self.table() + EMPTY_TRAVEL,
                         phase=phase or Phase("Empty", TRANSPORT_EMPTY))

    def grasp(self, prop: Body, hold: bool, gesture: str | None = None) -> Iterator[Motion]:
        """Reach over `prop`, come down on its grasp frame, close the hand and take it."""
        hand, v, table = self.hand, self.variation, self.table()
        gesture = gesture or DEFAULT_GRIP
        fingers = self._jittered(gesture)
        g, yaw = self.grasp_point(prop, gesture, fingers)
        g = g + np.array([*v.aim, 0.0])
        above = [g[0], g[1], g[2] + APPROACH_HEIGHT, yaw, 0.0, 0.0]
        yield self.reach(hand, above, REACH, "Empty", over=table + EMPTY_TRAVEL,
                         phase=Phase("Empty", TRANSPORT_EMPTY))
        yield Do(lambda: hand.body.set_collision_with(prop, False))
        yield hand.move([*g, yaw, 0.0, 0.0], v.t(DESCEND), phase=Phase("Empty", GRASP))
        yield hand.shape(gesture, v.t(CLOSE), Phase(gesture, GRASP), fingers, at_half=lambda: hand.attach(prop))
        lift = hand.drive.copy()
        yield hand.move(lift + [0, 0, 0.12 * v.amplitude, 0, 0, 0], v.t(LIFT),
                        phase=Phase(gesture, TRANSPORT_LOADED))
        if hold:
            yield self.reach(hand, self.hold_point(prop), CARRY, phase=Phase(gesture, TRANSPORT_LOADED))
            yield Wait(0.2 + v.pause, Phase(gesture, STOP))

    def grasp_point(self, prop: Body, gesture: str, fingers: np.ndarray | None = None) -> tuple[np.ndarray, float]:
        """Where the palm closes on `prop` in `gesture`, and its yaw: round the prop for a
        wrapping gesture, at its grasp frame (the pot's handle, the spoon's) for the others."""
        yaw = self.grasp_yaw(prop)
        if gesture in WRAP_GESTURES:
            return self.wrap_palm(prop, yaw, gesture_vector(gesture) if fingers is None else fingers), yaw
        return np.array(prop.link_pose("grasp").position), yaw

    def approach(self, prop: Body) -> np.ndarray:
        """The drive over `prop` from which the hand comes straight down on it, in the gesture
        the task takes it with (the action that takes it names it; else DEFAULT_GRIP)."""
        takes = [a for a in self.stage.task.actions.values() if a.target == prop.name and motion(a.motion).takes]
        gesture = next((a.gesture or motion(a.motion).gesture for a in takes), None) or DEFAULT_GRIP
        g, yaw = self.grasp_point(prop, gesture)
        return np.array([g[0], g[1], g[2] + APPROACH_HEIGHT, yaw, 0.0, 0.0])

    def wrap_palm(self, prop: Body, yaw: float, fingers: np.ndarray) -> np.ndarray:
        """Palm position for a wrapping grasp: fingertips just beyond the prop's far side,
        a quarter of its height above its middle."""
        lo, hi = prop.aabb()
        centre, half = (lo + hi) / 2, (hi - lo) / 2
        d = np.array([np.cos(yaw), np.sin(yaw)])
        reach = abs(d[0]) * half[0] + abs(d[1]) * half[1]
        tip_xy = centre[:2] + d * (reach + self.hand.finger_radius() + 0.002)
        tip_z = centre[2] + 0.25 * half[2]
        forward, up = self.hand.fingertip_offset(fingers)
        return np.array([*(tip_xy - d * forward), tip_z - up])

    def hold_point(self, prop: Body) -> np.ndarray:
        """Where a grasped prop waits: above the inside area, in front of the human."""
        inside = self.stage.task.areas.inside
        drop = self.palm_above_bottom(prop)
        x, y = inside.centre[0] - 0.02, inside.min[1] + 0.05
        return np.array([x, y, self.table() + HOLD_CLEARANCE + drop, *self.hand.drive[3:]])

    def palm_above_bottom(self, prop: Body) -> float:
        """How far the palm is above the lowest point of the held prop and the fingers."""
        lowest = min(float(prop.aabb()[0][2]), self.hand.lowest_point())
        return float(self.hand.palm().position[2] - lowest)

    def put_down(self, prop: Body, to: str | None, carry: str | None = None) -> Iterator[Motion]:
        """Carry the held prop to a place (or its home) and let go of it there, the hand in the
        `carry` gesture (default: the one it holds the prop with)."""
        hand, v, table = self.hand, self.variation, self.table()
        carry = carry or hand.gesture
        home = self.stage.homes[prop.name]
        going_home = to in ("home", None)
        xy = home.position[:2] if going_home else self.stage.task.places[to]
        base_above_bottom = float(prop.pose().position[2] - prop.aabb()[0][2])
        z = self.stage.support_height(xy, exclude=prop.name) + base_above_bottom + 0.004
        orientation = home.orientation if going_home else upright(prop.pose().orientation)
        target = Pose((float(xy[0]), float(xy[1]), z), orientation)
        low = hand.drive_holding(target)
        above = low + [0, 0, 0.05, 0, 0, 0]
        drop = self.palm_above_bottom(prop)
        yield self.reach(hand, above, CARRY, carry, over=table + CARRY_CLEARANCE + drop,
                         phase=Phase(carry, TRANSPORT_LOADED))
        yield hand.move(low, v.t(LOWER), phase=Phase(carry, TRANSPORT_LOADED))
        yield Until(lambda: np.abs(hand.measured_drive()[:3] - hand.drive[:3]).max() < 0.004, 0.4)
        # open while rising a little, so uncurling fingertips lift off instead of sweeping what
        # is below; the grip lets go half-way open
        yield hand.move(low + [0, 0, 0.012, 0, 0, 0], v.t(OPEN), "Empty", phase=Phase("Empty", RELEASE),
                        finger_goal=self._jittered("Empty"), at_half=hand.release)
        yield hand.move(low + [0, 0, 0.07, 0, 0, 0], v.t(LIFT), phase=Phase("Empty", RELEASE))
        yield Do(lambda: hand.restore_contacts(prop))
        yield from self.back_off(prop)
        yield from self.rest(phase=Phase("Empty", TRANSPORT_EMPTY))

    def back_off(self, prop: Body) -> Iterator[Motion]:
        """Draw the open hand back at its height if the straight way down to the rest would
        pass its fingertips less than BACK_OFF_CLEARANCE over the prop just let go of (the
        top of a four-cube stack; a three-cube stack is cleared by 3 cm, the pot by 2 cm)."""
        hand = self.hand
        start = hand.drive[:3].copy()
        rest = np.array(self.stage.task.human.rest[hand.side], float)
        forward, up = hand.fingertip_offset(gesture_vector("Empty"))
        yaw = float(hand.drive[3])
        d = np.array([np.cos(yaw), np.sin(yaw)])
        lo, hi = prop.aabb()
        radius = hand.finger_radius()
        path = start[None, :] + np.linspace(0.0, 1.0, 101)[:, None] * (rest - start)[None, :]
        tips = path[:, :2] + forward * d
        over = ((tips >= lo[:2] - radius) & (tips <= hi[:2] + radius)).all(axis=1)
        clearance = path[:, 2] + up - radius - hi[2]
        if not (over & (clearance < BACK_OFF_CLEARANCE)).any():
            return
        depth = abs(d[0]) * (hi[0] - lo[0]) + abs(d[1]) * (hi[1] - lo[1])
        back = start.copy()
        back[:2] -= d * (forward + depth + radius)
        yield hand.move([*back, *hand.drive[3:]], self.variation.t(0.6 * RETREAT),
                        phase=Phase("Empty", TRANSPORT_EMPTY))

    def pour(self, pot: Body, cup: Body, gesture: str) -> Iterator[Motion]:
        """Bring the spout over the cup, tilt the pot until what it holds runs, tilt back."""
        hand, v = self.hand, self.variation
        mouth = np.array(cup.link_pose("opening").position)
        yaw = yaw_of(pot.pose().orientation)
        phase = Phase(gesture, TRANSPORT_LOADED)

        def spout_at(height: float, tilt_deg: float) -> np.ndarray:
            pose = from_euler((mouth[0], mouth[1], mouth[2] + height), pitch=np.radians(tilt_deg), yaw=yaw)
            return hand.drive_holding(pose, link="spout")

        drop = self.palm_above_bottom(pot)
        # Come in high (the pot's bottom clears the rim), then tilt about the spout while
        # lowering it, so that the pot's body swings up and back, away from the cup.
        yield self.reach(hand, spout_at(0.17, 0), CARRY, gesture, over=self.table() + CARRY_CLEARANCE + drop,
                         phase=phase)
        tilt = 75.0 * min(v.amplitude, 1.1)
        for height, fraction in ((0.12, 0.45), (0.085, 0.75), (0.06, 1.0)):
            yield hand.move(spout_at(height, tilt * fraction), v.t(0.35), phase=phase)
        yield Wait(0.8 + v.pause, phase)
        for height, fraction in ((0.09, 0.5), (0.17, 0.0)):
            yield hand.move(spout_at(height, tilt * fraction), v.t(0.4), phase=phase)
        yield self.reach(hand, self.hold_point(pot), CARRY, phase=phase)
        yield Wait(0.2, Phase(gesture, STOP))

    def spoon(self, spoon: Body, can: Body, cup: Body, gesture: str) -> Iterator[Motion]:
        """Dip the spoon into the can, carry the spoonful to the cup and turn it over."""
        hand, v = self.hand, self.variation
        can_mouth = np.array(can.link_pose("opening").position)
        powder = np.array(can.link_pose("powder").position)
        cup_mouth = np.array(cup.link_pose("opening").position)
        yaw = yaw_of(spoon.pose().orientation)
        phase = Phase(gesture, TRANSPORT_LOADED)

        def bowl_at(point, pitch: float = 0.0, roll: float = 0.0) -> np.ndarray:
            return hand.drive_holding(from_euler(point, roll=roll, pitch=pitch, yaw=yaw), link="bowl")

        drop = self.palm_above_bottom(spoon)
        yield self.reach(hand, bowl_at(can_mouth + [0, 0, 0.06]), CARRY, gesture,
                         over=self.table() + CARRY_CLEARANCE + drop, phase=phase)
        yield Do(lambda: (spoon.set_collision_with(can, False), hand.body.set_collision_with(can, False)))
        yield hand.move(bowl_at(powder + [0, 0, 0.006], pitch=0.6), v.t(0.6), phase=phase)
        yield Wait(0.3 + v.pause, phase)
        yield hand.move(bowl_at(can_mouth + [0, 0, 0.06]), v.t(0.6), phase=phase)
        yield Do(lambda: (spoon.set_collision_with(can, True), hand.body.set_collision_with(can, True)))
        above_cup = cup_mouth + [0, 0, 0.075]  # high enough for the turning fingers to clear the rim
        yield self.reach(hand, bowl_at(above_cup), CARRY * 0.8, phase=phase)
        yield hand.move(bowl_at(above_cup, roll=-1.7), v.t(0.5), phase=phase)
        yield Wait(0.3, phase)
        yield hand.move(bowl_at(above_cup + [0, 0, 0.01]), v.t(0.45), phase=phase)
        yield self.reach(hand, self.hold_point(spoon), CARRY, phase=phase)
        yield Wait(0.2, Phase(gesture, STOP))

    def _jittered(self, gesture: str) -> np.ndarray:
        return gesture_vector(gesture, self.variation.jitter, self.rng)



# ------------------------------------------------------------------------------ the blocks
# The building blocks the motions' scripts are made of (testbed/tasks/motions.py names them):
# each takes the human, the action and its gesture, and yields the motion's movements.


def _grasp(human: SimulatedHuman, a: TaskAction, gesture: str | None, hold: bool) -> Iterator[Motion]:
    yield from human.grasp(human.stage.props[a.target], hold=hold, gesture=gesture)


def _put_down(human: SimulatedHuman, a: TaskAction, gesture: str | None, to: str | None = None) -> Iterator[Motion]:
    yield from human.put_down(human.stage.props[a.target], to or a.to, carry=gesture)


def _pour(human: SimulatedHuman, a: TaskAction, gesture: str | None) -> Iterator[Motion]:
    yield from human.pour(human.stage.props[a.target], human.stage.props[a.into], gesture)


def _spoon(human: SimulatedHuman, a: TaskAction, gesture: str | None) -> Iterator[Motion]:
    props = human.stage.props
    yield from human.spoon(props[a.target], props[a.source], props[a.into], gesture)


def _behaviour(human: SimulatedHuman, a: TaskAction, gesture: str | None) -> Iterator[Motion]:
    yield from behaviours.perform(human, a.behaviour, human.stage.props[a.target])


def _rest(human: SimulatedHuman, a: TaskAction, gesture: str | None) -> Iterator[Motion]:
    phase = Phase(gesture or "Empty", STOP)
    yield from human.rest(phase=phase)
    yield Wait(0.3 + human.variation.pause, phase)


BLOCKS = {"grasp": _grasp, "put_down": _put_down, "pour": _pour, "spoon": _spoon, "behaviour": _behaviour,
          "rest": _rest}
missing = {part.block for entry in MOTIONS.values() for part in entry.script} - set(BLOCKS)
assert not missing, f"testbed/tasks/motions.py names blocks the human has not: {sorted(missing)}"
