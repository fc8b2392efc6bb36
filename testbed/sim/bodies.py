"""Bodies addressed by name: a thin handle on one PyBullet body, its links and joints.

Commands are cheap to repeat: `drive` sends a motor command only when it differs from the
last one sent to those joints (a motor keeps its set-point, so skipping an identical command
changes nothing, bit for bit), and a new command wakes the body if it sleeps (bodies may
sleep once still, `enable_sleeping`: a sleeping body costs the solver nothing).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pybullet as p

from testbed.contract.snapshot import Pose


@dataclass
class Body:
    """One body of the world. Links and joints are looked up by their URDF names."""

    name: str
    uid: int
    client: int
    links: dict[str, int] = field(default_factory=dict)  # link name -> link index (-1 the base)
    joints: dict[str, int] = field(default_factory=dict)  # movable joint name -> joint index
    colour_overrides: dict[str, tuple] = field(default_factory=dict)  # link -> rgba set at run time
    _solid: list[int] | None = field(default=None, repr=False)
    _base_inertial: tuple | None = field(default=None, repr=False)
    _sent: dict[tuple[str, ...], tuple] = field(default_factory=dict, repr=False)  # last motor command
    _indices: dict[tuple[str, ...], list[int]] = field(default_factory=dict, repr=False)

    @classmethod
    def wrap(cls, name: str, uid: int, client: int) -> Body:
        body = cls(name, uid, client)
        base = p.getBodyInfo(uid, physicsClientId=client)[0].decode()
        body.links[base] = -1
        for j in range(p.getNumJoints(uid, physicsClientId=client)):
            info = p.getJointInfo(uid, j, physicsClientId=client)
            body.links[info[12].decode()] = j
            if info[2] != p.JOINT_FIXED:
                body.joints[info[1].decode()] = j
        return body

    # ------------------------------------------------------------------ poses

    def pose(self) -> Pose:
        pos, orn = p.getBasePositionAndOrientation(self.uid, physicsClientId=self.client)
        return Pose(tuple(pos), tuple(orn))

    def link_pose(self, link: str) -> Pose:
        index = self.link_index(link)
        if index == -1:
            return self.pose()
        state = p.getLinkState(self.uid, index, computeForwardKinematics=True, physicsClientId=self.client)
        return Pose(tuple(state[4]), tuple(state[5]))

    def link_velocity(self, link: str) -> np.ndarray:
        index = self.link_index(link)
        if index == -1:
            return np.array(p.getBaseVelocity(self.uid, physicsClientId=self.client)[0])
        state = p.getLinkState(self.uid, index, computeLinkVelocity=True, physicsClientId=self.client)
        return np.array(state[6])

    def frame(self) -> Pose:
        """The base link's URDF frame. PyBullet's base pose is the centre of mass; the link
        frame is that times the inverse of the base's inertial frame."""
        if self._base_inertial is None:
            info = p.getDynamicsInfo(self.uid, -1, physicsClientId=self.client)
            pos, orn = p.invertTransform(info[3], info[4])
            self._base_inertial = (pos, orn)
        com = self.pose()
        pos, orn = p.multiplyTransforms(com.position, com.orientation, *self._base_inertial)
        return Pose(tuple(pos), tuple(orn))

    def all_link_poses(self) -> dict[str, Pose]:
        """World pose of every link's URDF frame, the base's included, by link name."""
        indices = [i for i in self.links.values() if i >= 0]
        by_index = {}
        if indices:
            states = p.getLinkStates(self.uid, indices, computeForwardKinematics=True,
                                     physicsClientId=self.client)
            by_index = dict(zip(indices, states))
        out = {}
        for name, index in self.links.items():
            if index == -1:
                out[name] = self.frame()
            else:
                out[name] = Pose(tuple(by_index[index][4]), tuple(by_index[index][5]))
        return out

    def link_index(self, link: str) -> int:
        try:
            return self.links[link]
        except KeyError:
            raise KeyError(f"{self.name} has no link {link!r} (links: {', '.join(self.links)})") from None

    def joint_index(self, joint: str) -> int:
        try:
            return self.joints[joint]
        except KeyError:
            raise KeyError(f"{self.name} has no joint {joint!r} (joints: {', '.join(self.joints)})") from None

    def joint_positions(self, names: list[str]) -> np.ndarray:
        states = p.getJointStates(self.uid, [self.joint_index(n) for n in names], physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def velocity(self) -> np.ndarray:
        return np.array(p.getBaseVelocity(self.uid, physicsClientId=self.client)[0])

    # ------------------------------------------------------------------ control

    def drive(self, names, positions, velocities=None, forces=None,
              position_gain: float = 0.3, velocity_gain: float = 1.0) -> bool:
        """PD joint motors (PyBullet POSITION_CONTROL) towards positions / velocities.

        Sent only when it differs from the last command to the same joints; a new command
        wakes the body (a sleeping body would not follow it). True if it was new."""
        names = tuple(names)
        n = len(names)
        command = (tuple(float(q) for q in positions),
                   tuple(float(v) for v in velocities) if velocities is not None else (0.0,) * n,
                   tuple(float(f) for f in forces) if forces is not None else (50.0,) * n,
                   float(position_gain), float(velocity_gain))
        if self._sent.get(names) == command:
            return False
        self._sent[names] = command
        p.setJointMotorControlArray(
            self.uid, self.indices(names), p.POSITION_CONTROL,
            targetPositions=list(command[0]), targetVelocities=list(command[1]), forces=list(command[2]),
            positionGains=[command[3]] * n, velocityGains=[command[4]] * n,
            physicsClientId=self.client)
        self.wake()
        return True

    def pose_joints(self, names, positions, velocities) -> bool:
        """Set joints' positions and velocities outright (joints without motors, posed every
        step: the hand's fingers, hand.py); a new pose wakes the body. True if it was new."""
        names = tuple(names)
        command = ([[float(q)] for q in positions], [[float(v)] for v in velocities])
        p.resetJointStatesMultiDof(self.uid, self.indices(names), command[0], command[1],
                                   physicsClientId=self.client)
        if self._sent.get(names) == command:
            return False
        self._sent[names] = command
        self.wake()
        return True

    def indices(self, names: tuple[str, ...]) -> list[int]:
        """Joint indices of named joints (looked up once per set of names)."""
        indices = self._indices.get(names)
        if indices is None:
            indices = self._indices[names] = [self.joint_index(n) for n in names]
        return indices

    def free_joints(self, names=None) -> None:
        """Switch off the motors of `names` (default: every joint), so wheels roll and joints
        swing freely (or are posed by `pose_joints`)."""
        for name in (self.joints if names is None else names):
            p.setJointMotorControl2(self.uid, self.joint_index(name), p.VELOCITY_CONTROL, force=0.0,
                                    physicsClientId=self.client)
            self._sent = {k: v for k, v in self._sent.items() if name not in k}

    def enable_sleeping(self, threshold: float | None) -> None:
        """Let the body sleep once its motion (the sum of squared base and joint velocities)
        has stayed under `threshold` for 2 s (Bullet's timeout); a new command wakes it, and
        while something moving touches it, or a constraint joins it to something moving, it
        moves with its island. `threshold` None: it sleeps only when told (`sleep`), and
        never wakes by its own motion (a body with posed joints, whose motion the engine
        cannot read: the hand)."""
        if threshold is None:
            state = p.ACTIVATION_STATE_ENABLE_SLEEPING | p.ACTIVATION_STATE_DISABLE_WAKEUP
            p.changeDynamics(self.uid, -1, activationState=state, physicsClientId=self.client)
        else:
            p.changeDynamics(self.uid, -1, activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING,
                             sleepThreshold=threshold, physicsClientId=self.client)

    def wake(self) -> None:
        """Wake a sleeping body: its island is solved again from the next step on (the
        engine reads sleep at the start of a step, so a body woken now stays still in the
        step that follows: 1/240 s)."""
        p.changeDynamics(self.uid, -1, activationState=p.ACTIVATION_STATE_WAKE_UP, physicsClientId=self.client)

    def sleep(self) -> None:
        p.changeDynamics(self.uid, -1, activationState=p.ACTIVATION_STATE_SLEEP, physicsClientId=self.client)

    def set_link_colour(self, link: str, rgba) -> None:
        """Recolour a link (the cup's content); viewers see it through `colour_overrides`."""
        p.changeVisualShape(self.uid, self.link_index(link), rgbaColor=list(rgba), physicsClientId=self.client)
        self.colour_overrides[link] = tuple(float(v) for v in rgba)

    def set_collision_with(self, other: Body, enable: bool) -> None:
        """Enable or disable contacts between every link of this body and every link of `other`
        (the links with collision shapes: no other link has contacts)."""
        for a in self.solid_links():
            for b in other.solid_links():
                p.setCollisionFilterPair(self.uid, other.uid, a, b, int(enable), physicsClientId=self.client)

    def solid_links(self) -> list[int]:
        """Indices of the links that have collision shapes (named frames have none)."""
        if self._solid is None:
            self._solid = [i for i in self.links.values()
                           if p.getCollisionShapeData(self.uid, i, physicsClientId=self.client)]
        return self._solid

    def aabb(self) -> tuple[np.ndarray, np.ndarray]:
        """World bounds of the collision shapes over all links."""
        lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
        for index in self.solid_links():
            a, b = p.getAABB(self.uid, index, physicsClientId=self.client)
            lo, hi = np.minimum(lo, a), np.maximum(hi, b)
        return lo, hi
