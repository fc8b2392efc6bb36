"""The tabletop world: one PyBullet scene built from a validated task, stepped at 240 Hz.

`World.build(task)` loads the table, the props, the hands, the robot arm and the bear in a
`p.DIRECT` client (no display), addresses every body by name, and hands out snapshots (poses
and the ground-truth task state for scoring), overhead camera frames and a command queue.
A model that fails to load tears the whole scene down and raises BadInput: there is never a
half-built scene. The same seed gives the same motions, bit for bit.

The world composes its actors (the human, the robot arm, the bear) and hands each the scene's
`Stage` (stage.py: task, bodies, clock, surfaces), never itself: no actor imports this module.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pybullet as p

from testbed.contract.camera import CameraFrame
from testbed.contract.scene import SceneDescription
from testbed.contract.snapshot import BodyState, Pose, Snapshot, TaskState
from testbed.errors import BadInput, Problem
from testbed.sim.bear import BearRobot
from testbed.sim.bodies import Body
from testbed.sim.camera import OverheadCamera
from testbed.sim.containers import Container, ContainerPhysics
from testbed.sim.description import describe
from testbed.sim.hand import Hand, palm_down
from testbed.sim.human import SimulatedHuman
from testbed.sim.robot import RobotArm
from testbed.sim.stage import Clock, Stage
from testbed.sim.task_state import read_task_state
from testbed.tasks.loader import load_task, resolve_model
from testbed.tasks.motions import HOME, motion
from testbed.tasks.spec import Task
from testbed.tasks.spec import rgba as colour_rgba
from testbed.tasks.urdf_extent import UrdfError, urdf_extent

PHYSICS_HZ = 240
DT = 1.0 / PHYSICS_HZ
GRAVITY = -9.81
#: The solver's iterations per step, at most: an island whose residual falls below PyBullet's
#: threshold (1e-7) stops earlier.
SOLVER_ITERATIONS = 40
#: Sleeping (Bullet's deactivation): a body whose motion (the sum of its squared base and joint
#: velocities) stays under its threshold for 2 s sleeps, and costs nothing, until something
#: moving touches it, a constraint joins it to something moving, or it is given a new command.
#: Props sleep under 1 mm/s, the arm and the bear (woken by their own commands) under 1 cm/s;
#: a hand sleeps when its set-points have rested for 2 s (hand.py: its fingers are posed).
PROP_SLEEP_THRESHOLD = 1e-6
ACTOR_SLEEP_THRESHOLD = 1e-4
INSIDE_AREA_COLOUR = (0.70, 0.76, 0.70, 1.0)
FLOOR = "floor"  # the ground body's name
#: Bodies that never move or change colour: the camera draws them from a scene of their own
#: (camera.py), once per view and light.
STATIC = (FLOOR, "table", "inside_area")
#: How far any visual shape reaches beyond its link's frame (m): the forearm 0.13 behind its
#: frame, a Panda link's shell 0.12; a close-up leaves out the bodies this far outside its view.
VISUAL_REACH = 0.2
#: A click's ray reaches this far (m); the palm sent over a clicked point of the table keeps at
#: least POINT_CLEARANCE over what stands there.
RAY_LENGTH = 10.0
POINT_CLEARANCE = 0.12


@dataclass(frozen=True)
class HumanCommand:
    """Command: the simulated human performs a task action (`place blue`, `Pu toy_car`)."""

    name: str


@dataclass(frozen=True)
class RobotAssist:
    """Command: the robot arm picks `prop` and puts it at `to` (a place name, or 'home').

    `action` names the task action the move carries out, where it is one (`for_action`): the
    intention agent credits the step it sees the arm take to the arm (a step of the team)."""

    prop: str
    to: str
    action: str | None = field(default=None, compare=False)

    @classmethod
    def for_action(cls, task: Task, name: str) -> RobotAssist:
        """The arm's move that does the task action `name`, as its motion's registry entry says
        (`arm`: its target to the action's `to`, or back home; BadInput for a motion the arm
        cannot do)."""
        action = task.actions.get(" ".join(name.split()))
        entry = motion(action.motion) if action is not None else None
        if action is None or action.target is None or entry.arm is None:
            doable = sorted(n for n, a in task.actions.items() if a.target and motion(a.motion).arm)
            raise BadInput(f"robot action {name!r}", Problem(
                "action", f"an action of the task the arm can do ({', '.join(doable) or 'none'})", repr(name)))
        return cls(action.target, action.to if entry.arm == "to" and action.to else HOME, action.name)


@dataclass(frozen=True)
class BearBehaviour:
    """Command: the bear performs an HBKN behaviour on a target (or looks at it)."""

    behaviour: str
    target: str | None = None


@dataclass(frozen=True)
class WorldEvent:
    """Something the world reports to whoever drives it: refused commands, finished actions."""

    time: float
    kind: str  # 'refused', 'started', 'finished', 'content'
    message: str


class World:
    """Build with `World.build(task_or_name, seed)`; close with `close()` (or use `with`)."""

    def __init__(self, task: Task, seed: int, client: int, bodies: dict[str, Body],
                 camera: OverheadCamera, static_bodies: dict[str, Body] | None = None):
        self.task, self.seed, self.client = task, seed, client
        self.bodies = bodies
        self.static_bodies = static_bodies or {}  # the camera's copies of the STATIC bodies
        self.props = {p_.name: bodies[p_.name] for p_ in task.props}
        self.camera = camera
        self.events: list[WorldEvent] = []
        self.queue: deque = deque()
        #: The task's rule book, set by whoever drives the world (the app: the intention models'
        #: `when:`): called with each human action before it starts, it raises BadInput for one
        #: the rules do not allow now. The world itself refuses only what is physically impossible.
        self.rules: Callable[[str], None] | None = None
        self.clock = Clock(DT)
        # the world composes its actors: each gets the stage, not the world
        self.stage = Stage(task, seed, bodies, self.props, {name: body.pose() for name, body in self.props.items()},
                           self.clock, hands_holding=self._hands_holding, task_state=self.task_state)
        streams = np.random.SeedSequence(seed).spawn(3)
        hands = {side: Hand(bodies[f"hand_{side}"], side, client) for side in task.human.hands}
        for side, hand in hands.items():
            hand.place(task.human.rest[side], palm_down())
        self.human = SimulatedHuman(self.stage, hands, task.human.working_hand
                                    if task.human.working_hand in hands else next(iter(hands)),
                                    np.random.default_rng(streams[0]))
        self.containers = _container_physics(task, self.props)
        self.robot = RobotArm(self.stage, bodies["robot"], np.random.default_rng(streams[1])) \
            if "robot" in bodies else None
        self.bear = BearRobot(self.stage, bodies["bear"], np.random.default_rng(streams[2])) \
            if "bear" in bodies else None

    # ------------------------------------------------------------------ building

    @classmethod
    def build(cls, task: Task | str | Path, seed: int = 0) -> World:
        """Validate (if given a name or path), load every body, let the props settle."""
        if not isinstance(task, Task):
            task = load_task(task)
        client = p.connect(p.DIRECT)
        scenery = None
        try:
            # deterministicOverlappingPairs stays off: Bullet's pair cache is ordered by its
            # proxies' ids, so a seed gives the same motions bit for bit without it (the test
            # of determinism runs two worlds), and sorting every pair each step was a fifth of
            # a step with one hand moving (README, Speed)
            p.setPhysicsEngineParameter(fixedTimeStep=DT, numSolverIterations=SOLVER_ITERATIONS,
                                        deterministicOverlappingPairs=0, physicsClientId=client)
            p.setGravity(0, 0, GRAVITY, physicsClientId=client)
            bodies = _load_bodies(task, client)
            props = {p_.name for p_ in task.props}
            for name, body in bodies.items():
                body.enable_sleeping(PROP_SLEEP_THRESHOLD if name in props else None
                                     if name.startswith("hand_") else ACTOR_SLEEP_THRESHOLD)
            scenery = p.connect(p.DIRECT)
            static = _load_static(task, scenery)
            for name, body in static.items():
                assert body.uid == bodies[name].uid, "the camera's static scene numbers its bodies as the world does"
                for link in {shape[1] for shape in p.getVisualShapeData(body.uid, physicsClientId=client)}:
                    p.changeVisualShape(body.uid, link, rgbaColor=[1, 1, 1, 0], physicsClientId=client)
            cam = OverheadCamera(client, task.camera, task.table.height, {n: b.uid for n, b in bodies.items()},
                                 scenery, lambda: _visual_bounds(bodies, client))
            world = cls(task, seed, client, bodies, cam, static)
            world._settle()
        except BaseException:
            p.disconnect(client)
            if scenery is not None:
                p.disconnect(scenery)
            raise
        return world

    def _settle(self, seconds: float = 0.4) -> None:
        """Let the props come to rest on the table before anything happens."""
        for _ in range(int(seconds * PHYSICS_HZ)):
            self.step()
        self.step_count = 0
        self.homes.update({name: body.pose() for name, body in self.props.items()})

    def close(self) -> None:
        self.clock.clear()
        if self.client is not None and p.isConnected(self.client):
            p.disconnect(self.client)
        scenery = self.camera.static_client
        if scenery is not None and p.isConnected(scenery):
            p.disconnect(scenery)
        self.client = None

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ------------------------------------------------------------------ time

    @property
    def time(self) -> float:
        return self.clock.time

    @property
    def step_count(self) -> int:
        return self.clock.step_count

    @step_count.setter
    def step_count(self, value: int) -> None:
        self.clock.step_count = value

    @property
    def homes(self) -> dict[str, Pose]:
        """Where each prop came to rest when the scene was built."""
        return self.stage.homes

    def step(self, n: int = 1) -> None:
        """Advance physics by `n` ticks of 1/240 s; commands start when their actor is free."""
        for _ in range(n):
            self._drain()
            now = self.time
            self.human.tick(now)
            if self.robot is not None:
                self.robot.tick(now)
            if self.bear is not None:
                self.bear.tick(now)
            p.stepSimulation(physicsClientId=self.client)
            self.human.after_step()
            self.clock.tick()
            held = {h for h in self.human.holding().values() if h}
            self.containers.step(DT, held)
            while self.containers.events:
                container, what, source = self.containers.events.pop(0)
                self.events.append(WorldEvent(self.time, "content", f"{what} into {container} from {source}"))

    def advance(self, seconds: float, on_frame=None) -> None:
        """Step for `seconds`; render a frame whenever the camera is due and pass it on."""
        for _ in range(int(round(seconds * PHYSICS_HZ))):
            self.step()
            if on_frame is not None and self.camera.due(self.time):
                on_frame(self.render())

    def after(self, seconds: float, effect) -> None:
        """Run `effect()` once, `seconds` of simulated time from now (after that step)."""
        self.clock.after(seconds, effect)

    @property
    def idle(self) -> bool:
        busy = self.human.busy or (self.robot is not None and self.robot.busy) or (
            self.bear is not None and self.bear.busy)
        return not busy and not self.queue

    def run_until_idle(self, timeout: float = 60.0, on_frame=None) -> None:
        end = self.time + timeout
        while not self.idle:
            if self.time >= end:
                raise TimeoutError(f"world still busy after {timeout} s")
            self.step()
            if on_frame is not None and self.camera.due(self.time):
                on_frame(self.render())

    # ------------------------------------------------------------------ commands

    def submit(self, command) -> None:
        """Queue a command; it starts when its actor is free. A command that can never run
        (an unknown action) raises BadInput at once; one that is impossible when its turn
        comes (a cube not on top) becomes a 'refused' event."""
        if isinstance(command, HumanCommand) and " ".join(command.name.split()) not in self.task.actions:
            raise BadInput(f"action {command.name!r}", Problem(
                "action", f"an action of task {self.task.name} ({', '.join(self.task.actions)})",
                repr(command.name)))
        if not isinstance(command, (HumanCommand, RobotAssist, BearBehaviour)):
            raise BadInput("command", Problem("command", "a HumanCommand, RobotAssist or BearBehaviour",
                                              type(command).__name__))
        self.queue.append(command)

    def perform(self, action: str, timeout: float = 60.0, on_frame=None) -> None:
        """Do one human action now and step until the world is idle (BadInput if refused)."""
        self._start_human(action)
        self.events.append(WorldEvent(self.time, "started", action))
        self.run_until_idle(timeout, on_frame)
        self.events.append(WorldEvent(self.time, "finished", action))

    def _drain(self) -> None:
        pending = deque()
        while self.queue:
            command = self.queue.popleft()
            actor = self._actor(command)
            if actor is not None and actor.busy:
                pending.append(command)
                continue
            try:
                self._start(command)
                self.events.append(WorldEvent(self.time, "started", _describe(command)))
            except BadInput as err:
                self.events.append(WorldEvent(self.time, "refused", err.message))
        self.queue = pending

    def _actor(self, command):
        if isinstance(command, HumanCommand):
            return self.human
        if isinstance(command, RobotAssist):
            return self.robot
        if isinstance(command, BearBehaviour):
            return self.bear
        return None

    def _start_human(self, name: str) -> None:
        """The human starts an action the rules allow (and the physics permits)."""
        if self.rules is not None:
            self.rules(name)
        self.human.start(name)

    def _start(self, command) -> None:
        if isinstance(command, HumanCommand):
            self._start_human(command.name)
        elif isinstance(command, RobotAssist):
            if self.robot is None:
                raise BadInput("robot assist", Problem("robot", f"a robot in task {self.task.name}", "none"))
            self.robot.start(command.prop, command.to, command.action or _assist_action(self.task, command))
        elif isinstance(command, BearBehaviour):
            if self.bear is None:
                raise BadInput("bear behaviour", Problem("bear", f"a bear in task {self.task.name}", "none"))
            self.bear.start(command.behaviour, command.target)
        else:
            raise BadInput("command", Problem("command", "a HumanCommand, RobotAssist or BearBehaviour",
                                              type(command).__name__))

    # ------------------------------------------------------------------ the browser seat

    def take_seat(self) -> None:
        """A person takes the human's working hand (once the scripted action under way ends)."""
        self.human.take_seat()

    def hand_back(self) -> None:
        """The person leaves the seat; the scripts go on from where the hand was left."""
        self.human.hand_back()

    def _person(self):
        if self.human.person is None:
            waiting = f" (it is the person's once {self.human.action.name!r} ends)" if self.human.seat_wanted \
                and self.human.action is not None else ""
            raise BadInput("hand", Problem("seat", "a person in the seat", "nobody drives the hand" + waiting))
        return self.human.person

    def drive_hand(self, goal=None, delta=None) -> np.ndarray:
        """Send the person's palm to a drive `goal` (x, y, z, yaw, pitch, roll) or by `delta`
        from where it is going, at a human pace (person.py); returns the goal taken."""
        person = self._person()
        return person.move_to(goal, self.time) if goal is not None else person.nudge(delta, self.time)

    def rest_hand(self) -> np.ndarray:
        """Send the person's palm back to where the hand rests between actions (the task's rest
        for the working hand, palm down, as the scripts go there), at a human pace; returns the
        goal (what the hand holds, it still holds: open it there with `shape_hand`)."""
        return self._person().move_to(self.human.rest_drive(), self.time)

    def point_hand(self, origin, direction) -> tuple[str, np.ndarray]:
        """A click's ray: the person's palm goes over what it hits first (hands aside). Over a
        free prop, to where the hand comes straight down on it (`SimulatedHuman.approach`);
        over the table (or a prop while the hand holds one), to that point at the palm's height
        now, no lower than POINT_CLEARANCE over the surface there. Returns what was hit and the goal."""
        person = self._person()
        hit = self._ray_hit(np.asarray(origin, float), np.asarray(direction, float))
        if hit is None:
            raise BadInput("click", Problem("ray", "a click on the table or a prop", "it hit nothing the hand can go to"))
        name, point = hit
        prop = self.props.get(name)
        if prop is not None and self.human.hand.held is None:
            goal = self.human.approach(prop)
        else:
            goal = person.goal()
            goal[:2] = point[:2]
            goal[2] = max(goal[2], self.support_height(point[:2]) + POINT_CLEARANCE)
        return name, person.move_to(goal, self.time)

    def _ray_hit(self, origin: np.ndarray, direction: np.ndarray) -> tuple[str, np.ndarray] | None:
        """The first body (by name) and point a ray hits, the hands and what they hold left out."""
        norm = float(np.linalg.norm(direction))
        if not np.isfinite(origin).all() or not np.isfinite(direction).all() or norm == 0:
            raise BadInput("click", Problem("ray", "a finite origin and direction", f"{origin}, {direction}"))
        direction = direction / norm
        names = {body.uid: name for name, body in self.bodies.items()}
        skip = {b.uid for n, b in self.bodies.items() if n.startswith("hand_")} | {
            h.held.uid for h in self.human.hands.values() if h.held is not None}
        start = origin
        for _ in range(8):  # past each skipped body in turn
            uid, _link, fraction, point, _normal = p.rayTest(start.tolist(), (start + RAY_LENGTH * direction).tolist(),
                                                             physicsClientId=self.client)[0]
            if uid < 0:
                return None
            point = np.array(point)
            if uid not in skip:
                return names.get(uid, str(uid)), point
            start = point + 1e-3 * direction
        return None

    def shape_hand(self, gesture: str) -> None:
        """Close the person's hand into a gesture (a grasp only where the fingers close on a
        prop) or open it (`Empty`: let go)."""
        self._person().shape(gesture, self.time)

    # ------------------------------------------------------------------ sensing

    def render(self) -> CameraFrame:
        return self.camera.render(self.time)

    def task_state(self) -> TaskState:
        held_by_machines = {a.held for a in (self.robot, self.bear) if a is not None and a.held is not None}
        return read_task_state(self.stage, self.human, held_by_machines, self.containers)

    def snapshot(self) -> Snapshot:
        states = {name: BodyState(name, body.pose(), body.all_link_poses()) for name, body in self.bodies.items()}
        return Snapshot(self.step_count, self.time, states, self.task_state())

    def describe(self) -> SceneDescription:
        """The scene for a viewer (the contract's description; the floor is its ground)."""
        return describe(self.task.name, {**self.bodies, **self.static_bodies}, ground=FLOOR)

    def support_height(self, xy, exclude: str | None = None) -> float:
        """Height of the surface at (x, y): the table, or the top of a prop standing there."""
        return self.stage.support_height(xy, exclude)

    def _hands_holding(self) -> dict[str, str | None]:
        return self.human.holding()


# ---------------------------------------------------------------------------- helpers


def _describe(command) -> str:
    if isinstance(command, HumanCommand):
        return command.name
    if isinstance(command, RobotAssist):
        return f"robot: {command.prop} to {command.to}"
    return f"bear: {command.behaviour} {command.target or ''}".strip()


def _assist_action(task: Task, command: RobotAssist) -> str | None:
    """The task action an arm's move carries out (None where no action does it)."""
    for name, action in task.actions.items():
        entry = motion(action.motion)
        if action.target == command.prop and entry.arm is not None:
            to = action.to if entry.arm == "to" and action.to else HOME
            if to == command.to:
                return name
    return None


def _load(client: int, field: str, model: str, task: Task, **kwargs) -> int:
    path = resolve_model(model)
    try:
        return p.loadURDF(str(path), physicsClientId=client, **kwargs)
    except p.error as err:
        raise BadInput(task.path, Problem(field, f"a URDF PyBullet can load ({model})", str(err))) from None


def _load_static(task: Task, client: int) -> dict[str, Body]:
    """The STATIC bodies, loaded first (in the world and in the camera's own scene alike)."""
    flags = p.URDF_USE_INERTIA_FROM_FILE
    bodies = {FLOOR: Body.wrap(FLOOR, _load(client, FLOOR, "floor.urdf", task, useFixedBase=True, flags=flags), client)}
    uid = _load(client, "table.model", task.table.model, task, useFixedBase=True, flags=flags)
    bodies["table"] = Body.wrap("table", uid, client)
    bodies["inside_area"] = _area_marker(task, client)
    return bodies


def _load_bodies(task: Task, client: int) -> dict[str, Body]:
    """Every body of the scene, by name. Raises BadInput (the caller disconnects)."""
    bodies = _load_static(task, client)
    flags = p.URDF_USE_INERTIA_FROM_FILE
    for k, prop in enumerate(task.props):
        try:
            ext = urdf_extent(str(resolve_model(prop.model)))
        except UrdfError as err:
            raise BadInput(task.path, Problem(f"props[{k}].model", "a readable URDF", str(err))) from None
        z = task.table.height - ext.lo[2] + 0.0005
        orn = p.getQuaternionFromEuler([0, 0, np.radians(prop.yaw)])
        uid = _load(client, f"props[{k}].model", prop.model, task, basePosition=[*prop.position, z],
                    baseOrientation=orn, flags=flags)
        body = Body.wrap(prop.name, uid, client)
        body.free_joints()
        rgba = colour_rgba(prop.colour)
        if rgba is not None:
            p.changeVisualShape(uid, -1, rgbaColor=list(rgba), physicsClientId=client)
        bodies[prop.name] = body
    for side in task.human.hands:
        uid = _load(client, "human.hands", f"hand_{side}.urdf", task, useFixedBase=True, flags=flags)
        bodies[f"hand_{side}"] = Body.wrap(f"hand_{side}", uid, client)
    for key in ("robot", "bear"):
        agent = getattr(task, key)
        if agent is None:
            continue
        orn = p.getQuaternionFromEuler([0, 0, np.radians(agent.yaw)])
        uid = _load(client, f"{key}.model", agent.model, task, basePosition=[*agent.base, task.table.height],
                    baseOrientation=orn, useFixedBase=True, flags=flags)
        bodies[key] = Body.wrap(key, uid, client)
    return bodies


def _area_marker(task: Task, client: int) -> Body:
    """The inside area, drawn on the table top (visual only)."""
    inside = task.areas.inside
    half = [(inside.max[0] - inside.min[0]) / 2, (inside.max[1] - inside.min[1]) / 2, 0.0005]
    visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=list(INSIDE_AREA_COLOUR),
                                 physicsClientId=client)
    uid = p.createMultiBody(0, -1, visual, basePosition=[*inside.centre, task.table.height + 0.0006],
                            physicsClientId=client)
    return Body.wrap("inside_area", uid, client)


def _visual_bounds(bodies: dict[str, Body], client: int) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Each moving body's bounds for the camera: its link frames, VISUAL_REACH around."""
    out = {}
    for name, body in bodies.items():
        if name in STATIC:
            continue
        points = [p.getBasePositionAndOrientation(body.uid, physicsClientId=client)[0]]
        indices = [i for i in body.links.values() if i >= 0]
        if indices:
            points += [s[4] for s in p.getLinkStates(body.uid, indices, physicsClientId=client)]
        points = np.asarray(points)
        out[body.uid] = (points.min(axis=0) - VISUAL_REACH, points.max(axis=0) + VISUAL_REACH)
    return out


def _container_physics(task: Task, props: dict[str, Body]) -> ContainerPhysics:
    """The task's containers, the sources of its liquids (with a spout) and of its solids
    (with an opening), and its spoons (with a bowl), from the props' declarations."""
    containers, pourers, sources, spoons = {}, {}, {}, {}
    substances = task.substances
    for spec in task.props:
        body = props[spec.name]
        radius = (urdf_extent(str(resolve_model(spec.model))).hi[0])
        if spec.content is not None:
            colour = tuple(p.getVisualShapeData(body.uid, physicsClientId=body.client)[0][7])
            containers[spec.name] = Container(body, spec.content, radius, colour)
        form = substances.form(spec.supplies) if spec.supplies is not None else None
        if form == "liquid":  # the loader checked it has SOURCE_LINKS' spout
            pourers[spec.name] = (body, spec.supplies)
        elif form == "solid":
            sources[spec.name] = (body, radius, spec.supplies)
        if "bowl" in body.links:
            spoons[spec.name] = body
    return ContainerPhysics(substances, containers, pourers, sources, spoons)
