"""The robot arm (Franka Panda from pybullet_data): picks a named prop and puts it at a place.

A prop that a human hand holds when the gripper gets to it is not taken: the arm goes back
home empty (it never pulls a prop out of a person's hand). Cartesian minimum-jerk paths of the gripper, solved to joint targets by PyBullet's damped
least-squares IK every step (null space pulled to a home posture), tracked by the joint PD
motors. The gripper holds by friction: its fingers close on the prop with a set force, no
constraint. Travel happens at TRAVEL_HEIGHT above the table, so nothing on it is knocked.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
import pybullet as p

from testbed.errors import BadInput, Problem
from testbed.sim.bodies import Body
from testbed.sim.joint_motion import JointMove, JointTargets
from testbed.sim.motion import Do, Motion, Phase, Script, Wait
from testbed.sim.poses import yaw_of
from testbed.sim.stage import Stage
from testbed.sim.trajectory import min_jerk

ARM = tuple(f"panda_joint{k}" for k in range(1, 8))
FINGERS = ("panda_finger_joint1", "panda_finger_joint2")
GRIPPER_LINK = "panda_grasptarget"
HOME = (0.0, -1.15, 0.0, -2.9, 0.0, 1.85, 0.785)
ARM_FORCES = (87.0,) * 4 + (12.0,) * 3
GRIP_FORCE = 40.0  # N per finger
MAX_OPENING = 0.08  # m between the fingers
TRAVEL_HEIGHT = 0.28  # gripper above the table top while carrying
REACH = 0.80  # m from the base axis
#: A pick-and-place, phase by phase, and how long each takes (s): always the same, wherever the
#: prop and the goal are (the environments' symbolic mode times the arm's moves by them).
MOVE_PHASES = ("open", "over the prop", "down to it", "close", "lift", "over the goal", "down to the goal",
               "settle", "release", "up", "home")
MOVE_SECONDS = (0.3, 1.6, 1.0, 0.6, 1.0, 1.6, 1.0, 0.2, 0.4, 0.8, 1.5)
#: From the start of a move until the prop is let go at its goal, and until the arm is home.
RELEASED_AFTER = sum(MOVE_SECONDS[:MOVE_PHASES.index("release") + 1])
MOVE_TOTAL = sum(MOVE_SECONDS)
#: A move that finds its prop in a human hand: down to it, then up and home, empty.
ABORTED_TOTAL = sum(MOVE_SECONDS[:MOVE_PHASES.index("down to it") + 1]) + sum(
    MOVE_SECONDS[MOVE_PHASES.index("up"):])


@dataclass
class CartesianMove(Motion):
    robot: RobotArm
    goal: np.ndarray
    yaw: float
    duration: float
    phase: Phase | None = None

    def begin(self, now: float) -> None:
        self.t0 = now
        self.start = self.robot.gripper_target.copy()

    def tick(self, now: float) -> bool:
        u = (now - self.t0) / self.duration
        s, _ = min_jerk(u)
        point = self.start + s * (self.goal - self.start)
        self.robot.gripper_target = point
        self.robot.track(point, self.yaw)
        return u >= 1.0


@dataclass
class RobotArm:
    """The arm on the stage (the world hands it the stage, not itself)."""

    stage: Stage
    body: Body
    rng: np.random.Generator
    targets: JointTargets = field(default_factory=JointTargets)
    script: Script | None = None
    held: str | None = None
    #: the task action the current move carries out (None when idle, or a move that is no action)
    action: str | None = None
    #: the last move's action and when it ended (simulated s): the arm knows what it did
    last_action: str | None = None
    finished_at: float | None = None
    gripper_target: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        client = self.body.client
        for name, q in zip(ARM, HOME):
            p.resetJointState(self.body.uid, self.body.joint_index(name), q, physicsClientId=client)
        for name in FINGERS:
            p.resetJointState(self.body.uid, self.body.joint_index(name), MAX_OPENING / 2, physicsClientId=client)
            p.changeDynamics(self.body.uid, self.body.joint_index(name), lateralFriction=1.5,
                             physicsClientId=client)
        self.targets.set(ARM, HOME)
        self.targets.set(FINGERS, [MAX_OPENING / 2] * 2)
        self.gripper_target = np.array(self.body.link_pose(GRIPPER_LINK).position)
        info = [p.getJointInfo(self.body.uid, self.body.joint_index(n), physicsClientId=client) for n in ARM]
        self._lower = [i[8] for i in info]
        self._upper = [i[9] for i in info]
        self._movable = [j for j in range(p.getNumJoints(self.body.uid, physicsClientId=client))
                         if p.getJointInfo(self.body.uid, j, physicsClientId=client)[2] != p.JOINT_FIXED]

    @property
    def busy(self) -> bool:
        return self.script is not None

    def tick(self, now: float) -> None:
        if self.script is not None and self.script.tick(now):
            self.script = None
            self.last_action, self.action, self.finished_at = self.action, None, now
        names = ARM + FINGERS
        self.body.drive(names, [self.targets.positions[n] for n in names],
                        [self.targets.velocities[n] for n in names],
                        ARM_FORCES + (GRIP_FORCE, GRIP_FORCE), position_gain=0.3, velocity_gain=1.0)

    def track(self, point: np.ndarray, yaw: float) -> None:
        """IK: joint targets that put the gripper at `point`, pointing down, turned by `yaw`."""
        orn = p.getQuaternionFromEuler([np.pi, 0.0, yaw])
        n = len(self._movable)
        lower = self._lower + [0.0] * (n - 7)
        upper = self._upper + [0.04] * (n - 7)
        rest = list(HOME) + [0.02] * (n - 7)
        q = p.calculateInverseKinematics(
            self.body.uid, self.body.link_index(GRIPPER_LINK), list(point), orn,
            lowerLimits=lower, upperLimits=upper, jointRanges=[u - l for l, u in zip(lower, upper)],
            restPoses=rest, maxNumIterations=60, residualThreshold=1e-5, physicsClientId=self.body.client)
        self.targets.set(ARM, q[:7])

    # ------------------------------------------------------------------ commands

    def start(self, prop: str, to: str, action: str | None = None) -> None:
        """Pick `prop` and put it at place `to` ('home' is where it started); `action`: the task
        action this carries out, if any."""
        stage = self.stage
        where = f"robot assist {prop} -> {to}"
        if prop not in stage.props:
            raise BadInput(where, Problem("prop", f"a prop of task {stage.task.name} "
                                          f"({', '.join(stage.props)})", repr(prop)))
        if to != "home" and to not in stage.task.places:
            raise BadInput(where, Problem("to", f"'home' or a place ({', '.join(stage.task.places)})", repr(to)))
        body = stage.props[prop]
        lo, hi = body.aabb()
        width = float(min(hi[0] - lo[0], hi[1] - lo[1]))
        if width > MAX_OPENING - 0.005:
            raise BadInput(where, Problem("prop", f"a prop narrower than the gripper ({MAX_OPENING} m)",
                                          f"{width:.3f} m"))
        goal = np.array(stage.homes[prop].position[:2] if to == "home" else stage.task.places[to])
        base = np.array(self.body.pose().position[:2])
        for label, xy in (("prop", np.array(body.pose().position[:2])), ("to", goal)):
            if np.linalg.norm(xy - base) > REACH:
                raise BadInput(where, Problem(label, f"within the arm's reach ({REACH} m from its base)",
                                              f"{np.linalg.norm(xy - base):.2f} m"))
        if stage.task_state().areas[prop] == "held":
            raise BadInput(where, Problem("prop", f"{prop} free on the table", "it is held"))
        self.script = Script(where, self._pick_and_place(body, goal))
        self.action = action

    def _pick_and_place(self, prop: Body, goal: np.ndarray) -> Iterator[Motion]:
        table = self.stage.table_height
        travel = table + TRAVEL_HEIGHT
        pos = np.array(prop.pose().position)
        bottom_to_centre = float(pos[2] - prop.aabb()[0][2])
        yaw = self._grip_yaw(prop)
        phase = Phase(motion=TRANSPORT)
        t = dict(zip(MOVE_PHASES, MOVE_SECONDS))
        yield self._fingers(MAX_OPENING, t["open"])
        yield CartesianMove(self, np.array([pos[0], pos[1], travel]), yaw, t["over the prop"], phase)
        yield CartesianMove(self, np.array([pos[0], pos[1], pos[2] + 0.004]), yaw, t["down to it"], phase)
        if prop.name in set(self.stage.hands_holding().values()):  # a person has it: never take it from a hand
            yield CartesianMove(self, np.array([pos[0], pos[1], travel]), yaw, t["up"], phase)
            yield JointMove(self.targets, ARM, np.array(HOME), t["home"], phase)
            yield Do(lambda: setattr(self, "gripper_target", np.array(self.body.link_pose(GRIPPER_LINK).position)))
            return
        yield self._fingers(0.0, t["close"])
        yield Do(lambda: setattr(self, "held", prop.name))
        yield CartesianMove(self, np.array([pos[0], pos[1], travel]), yaw, t["lift"], phase)
        z = self.stage.support_height(goal, exclude=prop.name) + bottom_to_centre + 0.006
        yield CartesianMove(self, np.array([goal[0], goal[1], travel]), yaw, t["over the goal"], phase)
        yield CartesianMove(self, np.array([goal[0], goal[1], z]), yaw, t["down to the goal"], phase)
        yield Wait(t["settle"])
        yield self._fingers(MAX_OPENING, t["release"])
        yield Do(lambda: setattr(self, "held", None))
        yield CartesianMove(self, np.array([goal[0], goal[1], travel]), yaw, t["up"], phase)
        yield JointMove(self.targets, ARM, np.array(HOME), t["home"], phase)
        yield Do(lambda: setattr(self, "gripper_target", np.array(self.body.link_pose(GRIPPER_LINK).position)))

    def _fingers(self, opening: float, seconds: float) -> Motion:
        return JointMove(self.targets, FINGERS, np.array([opening / 2] * 2), seconds)

    def _grip_yaw(self, prop: Body) -> float:
        """Close the fingers across the prop's faces: its yaw, turned a quarter at a time
        towards the gripper's present heading."""
        current = yaw_of(self.body.link_pose(GRIPPER_LINK).orientation)
        base = yaw_of(prop.pose().orientation)
        options = [base + k * np.pi / 2 for k in range(-4, 5)]
        return min(options, key=lambda v: abs(v - current))


TRANSPORT = "transport loaded"
