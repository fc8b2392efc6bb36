"""The teddy-bear robot's body: head turning and the eight arm behaviours on a real object.

These are the bear's own motions (the HBKN paper's robot arm behaviour set): waving both
hands or one, pointing, touching, pushing, grasping, releasing and throwing, performed on the
ball or the toy car of the scene. Paw targets are solved with PyBullet's IK on the bear's
three arm joints; a grasped object is held by a constraint to the paw, and throwing lets go
of it mid-swing so it flies with the paw's velocity. What the bear *decides* to do lives in
the HBKN layer and the app; this module only moves it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Iterator

import numpy as np
import pybullet as p

from testbed.errors import BadInput, Problem
from testbed.sim.bodies import Body
from testbed.sim.joint_motion import JointMove, JointPath, JointTargets
from testbed.sim.motion import Do, Motion, Phase, Script, Wait
from testbed.sim.poses import compose, invert
from testbed.tasks.spec import BEHAVIOURS

if TYPE_CHECKING:  # pragma: no cover
    from testbed.sim.world import World

SIDES = ("left", "right")
HEAD = ("head_yaw", "head_pitch")
ARM_JOINTS = {side: (f"{side}_shoulder_pitch", f"{side}_shoulder_roll", f"{side}_elbow") for side in SIDES}
REST_ARM = (0.0, 0.3, 1.9)  # elbows bent, paws up in front of the chest
FORCES = {"head_yaw": 5.0, "head_pitch": 5.0, "shoulder_pitch": 8.0, "shoulder_roll": 8.0, "elbow": 6.0}
PAW_RADIUS = 0.022 * 1.3


@dataclass
class BearRobot:
    world: "World"
    body: Body
    rng: np.random.Generator
    targets: JointTargets = field(default_factory=JointTargets)
    script: Script | None = None
    behaviour: str | None = None
    held: str | None = None
    asking: bool = False  # shows that it asks for more information (raised paws)
    _constraint: int | None = None
    _holding_side: str = "right"

    def __post_init__(self) -> None:
        self.targets.set(HEAD, (0.0, 0.0))
        for side in SIDES:
            self.targets.set(ARM_JOINTS[side], REST_ARM)
        for name, q in self.targets.positions.items():
            p.resetJointState(self.body.uid, self.body.joint_index(name), q, physicsClientId=self.body.client)
        self._movable = [j for j in range(p.getNumJoints(self.body.uid, physicsClientId=self.body.client))
                         if p.getJointInfo(self.body.uid, j, physicsClientId=self.body.client)[2] != p.JOINT_FIXED]

    @property
    def busy(self) -> bool:
        return self.script is not None

    def tick(self, now: float) -> None:
        if self.script is not None and self.script.tick(now):
            self.script, self.behaviour = None, None
        names = tuple(self.targets.positions)
        self.body.drive(names, [self.targets.positions[n] for n in names],
                        [self.targets.velocities[n] for n in names],
                        [FORCES[n.split("_", 1)[1] if n.startswith(("left", "right")) else n] for n in names],
                        position_gain=0.3, velocity_gain=1.0)

    # ------------------------------------------------------------------ geometry

    def to_bear(self, point) -> np.ndarray:
        """A world point in the bear's frame (x forward, y left)."""
        base = self.body.pose()
        inv = invert(base)
        pos, _ = p.multiplyTransforms(inv.position, inv.orientation, list(point), [0, 0, 0, 1])
        return np.array(pos)

    def head_angles(self, point) -> tuple[float, float]:
        local = self.to_bear(point) - np.array([0.0, 0.0, 0.27 + 0.065])
        yaw = float(np.arctan2(local[1], local[0]))
        pitch = float(np.arctan2(-local[2], np.hypot(local[0], local[1])))
        return float(np.clip(yaw, -1.5, 1.5)), float(np.clip(pitch, -0.5, 0.7))

    def side_for(self, point) -> str:
        return "left" if self.to_bear(point)[1] > 0 else "right"

    def arm_for(self, side: str, paw_point) -> np.ndarray:
        """Arm joint values that put the `side` paw at a world point (IK)."""
        paw = self.body.link_index(f"{side}_paw")
        q = p.calculateInverseKinematics(self.body.uid, paw, list(paw_point), maxNumIterations=80,
                                         residualThreshold=1e-5, physicsClientId=self.body.client)
        by_joint = dict(zip(self._movable, q))
        return np.array([by_joint[self.body.joint_index(n)] for n in ARM_JOINTS[side]])

    # ------------------------------------------------------------------ commands

    def look_at(self, point) -> None:
        """Turn the head towards a point at once (the attention of the HBKN paper, eq. 1)."""
        self.targets.set(HEAD, self.head_angles(point))

    def start(self, behaviour: str, target: str | None) -> None:
        where = f"bear behaviour {behaviour} {target or ''}".strip()
        if behaviour not in BEHAVIOURS and behaviour not in ("look", "ask", "rest"):
            raise BadInput(where, Problem("behaviour", f"one of {', '.join(BEHAVIOURS)}, look, ask, rest",
                                          repr(behaviour)))
        if target is not None and target not in self.world.props:
            raise BadInput(where, Problem("target", f"a prop ({', '.join(self.world.props)})", repr(target)))
        if behaviour in ("Po", "Tch", "Pu", "Gr", "Re", "Th", "look") and target is None:
            raise BadInput(where, Problem("target", f"an object for {behaviour}", "none"))
        self.behaviour = behaviour
        self.script = Script(where, self._script(behaviour, target))

    def _script(self, behaviour: str, target: str | None) -> Iterator[Motion]:
        obj = self.world.props[target] if target else None
        if obj is not None:
            yield JointMove(self.targets, HEAD, None, 0.4, goal_fn=lambda: np.array(self.head_angles(obj.pose().position)))
        phase = Phase(motion=behaviour, behaviour=behaviour)
        if behaviour in ("WB", "WO", "ask"):
            sides = SIDES if behaviour in ("WB", "ask") else ("right",)
            yield from self._wave(sides, phase, cycles=1.0 if behaviour == "ask" else 2.5)
        elif behaviour == "Po":
            yield from self._point(obj, phase)
        elif behaviour == "Tch":
            yield from self._touch(obj, phase)
        elif behaviour == "Pu":
            yield from self._push(obj, phase)
        elif behaviour == "Gr":
            yield from self._grasp(obj, phase)
        elif behaviour == "Re":
            yield from self._release(obj, phase)
        elif behaviour == "Th":
            yield from self._throw(obj, phase)
        if behaviour not in ("Gr", "look"):
            yield from self._rest(phase)

    def _rest(self, phase: Phase) -> Iterator[Motion]:
        for side in SIDES:
            if self.held is not None and side == self._holding_side:
                continue
            yield JointMove(self.targets, ARM_JOINTS[side], np.array(REST_ARM), 0.6, phase)

    def _wave(self, sides, phase: Phase, cycles: float) -> Iterator[Motion]:
        names = tuple(n for s in sides for n in ARM_JOINTS[s])
        raised = np.array([2.5, 0.35, 0.6] * len(sides))
        yield JointMove(self.targets, names, raised, 0.5, phase)
        freq = 1.6

        def path(t: float) -> np.ndarray:
            q = raised.copy()
            q[2::3] = 0.6 + 0.55 * np.sin(2 * np.pi * freq * t) ** 2
            return q

        yield JointPath(self.targets, names, path, cycles / freq, phase)

    def _reach(self, side: str, point, seconds: float, phase: Phase) -> Motion:
        return JointMove(self.targets, ARM_JOINTS[side], None, seconds, phase,
                         goal_fn=lambda: self.arm_for(side, point))

    def _object(self, obj: Body) -> tuple[np.ndarray, float]:
        lo, hi = obj.aabb()
        return (lo + hi) / 2, float((hi[2] - lo[2]) / 2)

    def _point(self, obj: Body, phase: Phase) -> Iterator[Motion]:
        centre, _ = self._object(obj)
        side = self.side_for(centre)
        shoulder = np.array(self.body.link_pose(f"{side}_shoulder").position)
        aim = shoulder + 0.85 * 0.24 * _unit(centre + [0, 0, 0.06] - shoulder)
        yield self._reach(side, aim, 0.6, phase)
        yield Wait(0.6, phase)

    def _touch(self, obj: Body, phase: Phase) -> Iterator[Motion]:
        centre, half = self._object(obj)
        side = self.side_for(centre)
        yield self._reach(side, centre + [0, 0, half + PAW_RADIUS + 0.03], 0.6, phase)
        yield self._reach(side, centre + [0, 0, half + PAW_RADIUS - 0.002], 0.3, phase)
        yield Wait(0.25, phase)
        yield self._reach(side, centre + [0, 0, half + PAW_RADIUS + 0.04], 0.3, phase)

    def _push(self, obj: Body, phase: Phase) -> Iterator[Motion]:
        centre, half = self._object(obj)
        side = self.side_for(centre)
        away = _unit(_flat(centre - np.array(self.body.pose().position)))  # from the bear to the object
        behind = centre - away * (half + PAW_RADIUS + 0.02)
        yield self._reach(side, behind + [0, 0, 0.05], 0.5, phase)
        yield self._reach(side, behind, 0.3, phase)
        yield self._reach(side, centre + away * 0.08, 0.35, phase)
        yield self._reach(side, centre + away * 0.06 + [0, 0, 0.06], 0.4, phase)

    def _grasp(self, obj: Body, phase: Phase) -> Iterator[Motion]:
        if self.held == obj.name:
            return
        centre, half = self._object(obj)
        side = self.side_for(centre)
        top = centre + [0, 0, half + PAW_RADIUS - 0.004]
        yield self._reach(side, top + [0, 0, 0.04], 0.5, phase)
        yield self._reach(side, top, 0.3, phase)
        yield Do(lambda: self._attach(side, obj))
        yield self._reach(side, top + [0, 0, 0.06], 0.4, phase)

    def _release(self, obj: Body, phase: Phase) -> Iterator[Motion]:
        centre, half = self._object(obj)
        side = self._holding_side if self.held == obj.name else self.side_for(centre)
        if self.held == obj.name:
            table = self.world.task.table.height
            paw = np.array(self.body.link_pose(f"{side}_paw").position)
            yield self._reach(side, [paw[0], paw[1], table + 2 * half + PAW_RADIUS + 0.003], 0.5, phase)
            yield Do(self._detach)
        else:  # a release mimed over the object
            yield self._reach(side, centre + [0, 0, half + PAW_RADIUS + 0.03], 0.5, phase)
        yield Wait(0.2, phase)

    def _throw(self, obj: Body, phase: Phase) -> Iterator[Motion]:
        if self.held != obj.name:
            yield from self._grasp(obj, phase)
        side = self._holding_side
        names = ARM_JOINTS[side]
        wind = np.array([0.2, 0.1, 1.6])
        swing = np.array([2.0, 0.1, 0.2])
        yield JointMove(self.targets, names, wind, 0.5, phase)
        yield JointMove(self.targets, names, wind + 0.45 * (swing - wind), 0.12, phase)
        yield Do(self._detach)
        yield JointMove(self.targets, names, swing, 0.2, phase)
        yield Wait(0.3, phase)

    def _attach(self, side: str, obj: Body) -> None:
        paw_index = self.body.link_index(f"{side}_paw")
        rel = compose(invert(self.body.link_pose(f"{side}_paw")), obj.pose())
        self.body.set_collision_with(obj, False)
        self._constraint = p.createConstraint(self.body.uid, paw_index, obj.uid, -1, p.JOINT_FIXED, [0, 0, 0],
                                              rel.position, [0, 0, 0], rel.orientation, [0, 0, 0, 1],
                                              physicsClientId=self.body.client)
        p.changeConstraint(self._constraint, maxForce=60, physicsClientId=self.body.client)
        self.held, self._holding_side = obj.name, side

    def _detach(self) -> None:
        if self._constraint is not None:
            p.removeConstraint(self._constraint, physicsClientId=self.body.client)
            obj = self.world.props[self.held]
            self._constraint, self.held = None, None
            self.world.after(0.5, lambda: self.body.set_collision_with(obj, True))


def _unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    n = np.linalg.norm(v)
    return v / n if n > 0 else v


def _flat(v) -> np.ndarray:
    v = np.asarray(v, float).copy()
    v[2] = 0.0
    return v
