"""One simulated human hand: PD-driven palm pose, finger shapes, grasping by constraint.

The hand model (urdf/hand_*.urdf) hangs from a fixed anchor through six world-aligned joints
(x, y, z, yaw, pitch, roll); PyBullet's position-control motors are PD controllers on those
joints, so the palm follows a set-point trajectory physically: it is slowed by what it
touches and it pushes what is in its way. A grasped prop is held by a fixed constraint made
at the moment of grasping (the relative pose the fingers closed at) and is released by
removing it; contacts between the hand and the prop it holds are off while it holds it.

The fingers are posed, not motor-driven: after every step their joints are set to the
gesture's set-points and rates (`Body.pose_joints`), their motors off. They never push a prop (the
hand's contacts with the prop it grasps are off before the fingers close), so what a motor
gave them was a lag of at most 0.03 rad behind the set-point (measured over `place blue`),
and what it cost was most of the scene's physics: 20 motors on one serial chain that
PyBullet's solver never converged on in its 40 iterations (README, Speed). Posed fingers
carry the sag of each step in their joint velocities, so the engine never sees a resting
hand as still: a hand whose set-points have not changed for REST_BEFORE_SLEEP is put to
sleep, and a new set-point wakes it (as the engine itself does with the other bodies).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pybullet as p

from testbed.contract.snapshot import Pose
from testbed.sim.bodies import Body
from testbed.sim.gestures import HAND_JOINTS, gesture_vector
from testbed.sim.motion import Motion, Phase
from testbed.sim.poses import IDENTITY, compose, invert
from testbed.sim.trajectory import min_jerk, wrap_near

DRIVE_JOINTS = ("x", "y", "z", "yaw", "pitch", "roll")
#: PD motor limits: N for the three slides, N m for the three wrist joints.
DRIVE_FORCES = (300.0, 300.0, 300.0, 40.0, 40.0, 40.0)
#: PyBullet motor gains (position and velocity error weights of its PD motor).
DRIVE_KP, DRIVE_KD = 0.25, 1.0
#: Palm yaw that points the fingers away from the human, along +y.
YAW_FORWARD = np.pi / 2
#: Physics steps of unchanged set-points after which a hand sleeps (2 s at 240 Hz, the
#: engine's own timeout for the other bodies).
REST_BEFORE_SLEEP = 480


def palm_down(yaw: float = YAW_FORWARD, pitch: float = 0.0, roll: float = 0.0) -> np.ndarray:
    return np.array([yaw, pitch, roll])


@dataclass
class Hand:
    body: Body
    side: str
    client: int
    drive: np.ndarray = field(default_factory=lambda: np.zeros(6))
    drive_velocity: np.ndarray = field(default_factory=lambda: np.zeros(6))
    fingers: np.ndarray = field(default_factory=lambda: gesture_vector("Empty"))
    finger_velocity: np.ndarray = field(default_factory=lambda: np.zeros(len(HAND_JOINTS)))
    gesture: str = "Empty"
    held: Body | None = None
    _constraint: int | None = None
    _grip: Pose | None = None  # the held prop's pose in the palm frame
    _resting: int = 0  # steps since a set-point last changed

    def __post_init__(self) -> None:
        self.body.free_joints(HAND_JOINTS)  # posed every step (apply), not driven

    @property
    def grip(self) -> Pose | None:
        """Where the held prop sits in the palm frame (None with nothing held)."""
        return self._grip

    @property
    def name(self) -> str:
        return self.body.name

    # ------------------------------------------------------------------ state

    def place(self, position, angles=None, gesture: str = "Empty") -> None:
        """Put the hand somewhere at once (scene building only, never during an action)."""
        self.drive = np.concatenate([np.asarray(position, float), angles if angles is not None else palm_down()])
        self.drive_velocity = np.zeros(6)
        self.fingers = gesture_vector(gesture)
        self.gesture = gesture
        for name, value in zip(DRIVE_JOINTS + HAND_JOINTS, np.concatenate([self.drive, self.fingers])):
            p.resetJointState(self.body.uid, self.body.joint_index(name), float(value), physicsClientId=self.client)
        self.apply()
        self.pose_fingers()

    def apply(self) -> None:
        """Before each physics step: the drive's set-points to its motors."""
        if self.body.drive(DRIVE_JOINTS, self.drive, self.drive_velocity, DRIVE_FORCES, DRIVE_KP, DRIVE_KD):
            self._resting = 0

    def pose_fingers(self) -> None:
        """After each physics step: the fingers at their set-points (so every frame and
        snapshot shows them there); a hand whose set-points have rested for
        REST_BEFORE_SLEEP steps goes to sleep."""
        if self.body.pose_joints(HAND_JOINTS, self.fingers, self.finger_velocity):
            self._resting = 0
        self._resting += 1
        if self._resting == REST_BEFORE_SLEEP:
            self.body.sleep()

    def palm(self) -> Pose:
        return self.body.link_pose("palm")

    def fingertip_offset(self, fingers: np.ndarray, finger: str = "middle") -> np.ndarray:
        """Where a finger's tip is in the palm frame (forward x, up z) for given finger joint
        angles: planar forward kinematics over the finger's flexion joints, read from the
        model (the finger's spread is ignored: it barely moves the tip forward or down)."""
        flexions = [f"{finger}_mcp", f"{finger}_pip", f"{finger}_dip"]
        angles = [fingers[HAND_JOINTS.index(n)] for n in flexions]
        knuckle = self._joint_origin(f"{finger}_abd") + self._joint_origin(f"{finger}_mcp")
        lengths = [float(np.linalg.norm(self._joint_origin(n))) for n in (f"{finger}_pip", f"{finger}_dip",
                                                                           f"{finger}_tip")]
        point = np.array(knuckle[[0, 2]])
        phi = 0.0
        for angle, length in zip(angles, lengths):
            phi += angle
            point = point + length * np.array([np.cos(phi), -np.sin(phi)])
        return point

    def finger_radius(self) -> float:
        shape = p.getCollisionShapeData(self.body.uid, self.body.link_index("middle_distal"),
                                        physicsClientId=self.client)[0]
        return float(shape[3][1])  # a capsule's dimensions are (length, radius, -)

    def _joint_origin(self, name: str) -> np.ndarray:
        """A joint's origin in its parent link's frame (tip frames are fixed joints)."""
        index = self.body.joints.get(name)
        if index is None:
            index = self.body.link_index(name)
        return np.array(p.getJointInfo(self.body.uid, index, physicsClientId=self.client)[14])

    def lowest_point(self) -> float:
        """Height of the lowest point of the palm and fingers (their collision shapes)."""
        return float(self.body.aabb()[0][2])

    def measured_drive(self) -> np.ndarray:
        return self.body.joint_positions(list(DRIVE_JOINTS))

    def drive_for(self, palm_position, palm_orientation) -> np.ndarray:
        """Drive joint values that put the palm at a world pose (quaternion x, y, z, w)."""
        roll, pitch, yaw = p.getEulerFromQuaternion(palm_orientation)
        yaw = wrap_near(yaw, self.drive[3])
        roll = wrap_near(roll, self.drive[5])
        return np.array([*palm_position, yaw, pitch, roll])

    def drive_holding(self, link_pose: Pose, link: str = "") -> np.ndarray:
        """Drive values that put the held prop's `link` (or its base) at `link_pose`."""
        assert self.held is not None and self._grip is not None
        prop_to_link = self._link_offset(link)
        world_prop = compose(link_pose, invert(prop_to_link))
        palm = compose(world_prop, invert(self._grip))
        return self.drive_for(palm.position, palm.orientation)

    # ------------------------------------------------------------------ grasping

    def attach(self, prop: Body) -> None:
        """Hold `prop` where it is now relative to the palm (the fingers have closed on it)."""
        if self.held is not None:
            raise RuntimeError(f"{self.name} already holds {self.held.name}")
        palm_index = self.body.link_index("palm")
        palm = self.palm()
        obj = prop.pose()
        self._grip = compose(invert(palm), obj)  # prop pose in the palm frame
        self.body.set_collision_with(prop, False)
        self._constraint = p.createConstraint(
            self.body.uid, palm_index, prop.uid, -1, p.JOINT_FIXED, [0, 0, 0],
            parentFramePosition=self._grip.position, childFramePosition=[0, 0, 0],
            parentFrameOrientation=self._grip.orientation, childFrameOrientation=[0, 0, 0, 1],
            physicsClientId=self.client)
        p.changeConstraint(self._constraint, maxForce=500, physicsClientId=self.client)
        self.held = prop

    def release(self) -> Body | None:
        """Let go (contacts with the released prop stay off until `restore_contacts`)."""
        prop = self.held
        if self._constraint is not None:
            p.removeConstraint(self._constraint, physicsClientId=self.client)
        self._constraint, self.held, self._grip = None, None, None
        return prop

    def restore_contacts(self, prop: Body) -> None:
        self.body.set_collision_with(prop, True)

    def _link_offset(self, link: str) -> Pose:
        if not link:
            return IDENTITY
        return compose(invert(self.held.pose()), self.held.link_pose(link))

    # ------------------------------------------------------------------ motions

    def move(self, goal, duration: float, gesture: str | None = None, arc: float = 0.0,
             phase: Phase | None = None, finger_goal: np.ndarray | None = None,
             at_half: Callable[[], None] | None = None) -> Move:
        """A minimum-jerk move of the drive to `goal` (6 values), optionally lifting by `arc`
        metres at mid-way (a reaching arc) and changing gesture on the way. `at_half` runs
        once, half-way, the moment the gesture becomes the new one: a grip takes hold, or lets
        go, as the fingers pass half-way (so what the camera sees and what holds agree)."""
        return Move(self, np.asarray(goal, float), duration, gesture, arc, phase, finger_goal, at_half)

    def shape(self, gesture: str, duration: float, phase: Phase | None = None,
              finger_goal: np.ndarray | None = None, at_half: Callable[[], None] | None = None) -> Move:
        return Move(self, None, duration, gesture, 0.0, phase, finger_goal, at_half)

    def follow(self, path: Callable[[float], np.ndarray], duration: float, phase: Phase | None = None) -> Follow:
        """Track an arbitrary drive path `path(t)` for `duration` s (a wave, a throw)."""
        return Follow(self, path, duration, phase)


@dataclass
class Move(Motion):
    hand: Hand
    goal: np.ndarray | None
    duration: float
    gesture: str | None
    arc: float
    phase: Phase | None
    finger_goal: np.ndarray | None = None
    at_half: Callable[[], None] | None = None

    def begin(self, now: float) -> None:
        self.t0 = now
        self._half_done = False
        self.start = self.hand.drive.copy()
        self.finger_start = self.hand.fingers.copy()
        self.start_gesture = self.hand.gesture
        if self.finger_goal is None and self.gesture is not None:
            self.finger_goal = gesture_vector(self.gesture)
        if self.goal is not None:
            self.goal = self.goal.copy()
            self.goal[3] = wrap_near(self.goal[3], self.start[3])
            self.goal[5] = wrap_near(self.goal[5], self.start[5])

    def tick(self, now: float) -> bool:
        u = (now - self.t0) / self.duration if self.duration > 0 else 1.0
        s, ds = min_jerk(u)
        rate = ds / self.duration if self.duration > 0 else 0.0
        hand = self.hand
        if self.goal is not None:
            delta = self.goal - self.start
            hand.drive = self.start + s * delta
            hand.drive_velocity = delta * rate
            if self.arc:
                hand.drive[2] += 4 * self.arc * s * (1 - s)
                hand.drive_velocity[2] += 4 * self.arc * (1 - 2 * s) * rate
        if self.finger_goal is not None:
            delta = self.finger_goal - self.finger_start
            hand.fingers = self.finger_start + s * delta
            hand.finger_velocity = delta * rate
            # a transitive frame is labelled with the closer of the two gestures
            hand.gesture = self.gesture if (self.gesture and s >= 0.5) else self.start_gesture
        if self.at_half is not None and not self._half_done and s >= 0.5:
            self._half_done = True
            self.at_half()
        if u >= 1.0:
            hand.drive_velocity = np.zeros(6)
            hand.finger_velocity = np.zeros_like(hand.finger_velocity)
            return True
        return False


@dataclass
class Follow(Motion):
    hand: Hand
    path: Callable[[float], np.ndarray]
    duration: float
    phase: Phase | None = None
    dt: float = 1e-3

    def begin(self, now: float) -> None:
        self.t0 = now

    def tick(self, now: float) -> bool:
        t = min(now - self.t0, self.duration)
        q = self.path(t)
        self.hand.drive_velocity = (self.path(min(t + self.dt, self.duration)) - q) / self.dt if t < self.duration else np.zeros(6)
        self.hand.drive = q
        return now - self.t0 >= self.duration
