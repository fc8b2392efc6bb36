"""The app's loop: one tick = act, step, sense, infer, publish (DESIGN.md).

It owns the world, plays a scenario's human steps (or waits for a person to pick them),
drains the viewer's command queue, advances physics in real time at the chosen speed, renders
the overhead camera at its own rate and hands the viewer a fresh `ViewState`. Models that
read the camera (gestures, intention, the bear) plug in as `Agent`s; they see frames and
sensor readings, never the simulator's ground truth.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from testbed.app.latency import LatencyMeter
from testbed.app.rules import with_rules
from testbed.contract.camera import CameraFrame
from testbed.errors import BadInput
from testbed.intent.scenario_steps import check_scenario
from testbed.sim.world import PHYSICS_HZ, HumanCommand, RobotAssist, World
from testbed.tasks.loader import available_tasks, load_task
from testbed.tasks.scenario import Scenario
from testbed.viewer.state import (
    AgentCommand,
    ApproveAssist,
    ChooseTask,
    Command,
    DoHumanAction,
    HandBack,
    MoveHand,
    Pause,
    Play,
    PointHand,
    RejectAssist,
    RestHand,
    Reset,
    SeatView,
    SetSpeed,
    ShapeHand,
    StatusView,
    StepOnce,
    SuggestionView,
    TakeSeat,
    ViewState,
)

LOOP_HZ = 30.0
STEP_SECONDS = 0.1  # what one press of "Step" advances while paused
REPLAY_PAUSE = 4.0  # seconds of rest before a finished script plays again


class Agent:
    """A model in the loop (the gesture/intention pipeline, the bear): it perceives camera
    frames, may read other sensors and act through the world's command queue in `tick`, and
    tells the viewer what to show. Override what you need; the defaults do nothing.

    Agents see frames and sensor readings, never the simulator's ground truth (DESIGN.md).
    """

    name = "agent"

    def reset(self, world: World) -> None:
        """A new world (start, reset, task change)."""

    def on_frame(self, frame: CameraFrame) -> None:
        """A new overhead camera frame."""

    def tick(self, world: World) -> None:
        """Once per loop tick, after physics advanced: read sensors, submit commands."""

    def handle(self, payload: dict) -> None:
        """A command from a browser addressed to this agent (`AgentCommand`); BadInput if bad."""
        raise BadInput(f"agent {self.name}", "commands this agent understands, got " + repr(payload))

    def suggestion(self) -> SuggestionView | None:
        return None

    def proposed_assist(self) -> RobotAssist | None:
        return None

    def extras(self) -> dict:
        """Data for this agent's own viewer panel (see `Viewer.add_panel`)."""
        return {}

    def on_input(self, command: Command, world: World, refused: str | None) -> None:
        """A browser's command, once the app carried it out (`refused`: why it could not)."""

    def close(self) -> None:
        """The app is closing: finish what is open."""


def step_world(world: World, agents: list[Agent], before_frame=None) -> CameraFrame | None:
    """One physics step; when the camera is due, render and hand the frame to every agent
    (`before_frame()` first, if given: the live app shows the scene before perception's turn)."""
    world.step()
    if not world.camera.due(world.time):
        return None
    if before_frame is not None:
        before_frame()
    frame = world.render()
    for agent in agents:
        agent.on_frame(frame)
    return frame


@dataclass
class LoopStats:
    """Ticks counted, and the frame rate from a moving average of the tick period."""

    ticks: int = 0
    period: float = 0.0
    _last: float = field(default_factory=time.perf_counter)

    def tick(self) -> None:
        now = time.perf_counter()
        dt, self._last = now - self._last, now
        self.ticks += 1
        self.period = dt if self.period == 0 else 0.9 * self.period + 0.1 * dt

    @property
    def fps(self) -> float:
        return 1.0 / self.period if self.period > 0 else 0.0


class App:
    def __init__(self, task: str, seed: int = 0, viewer=None, scenario: Scenario | None = None,
                 replay: bool = False, agents: list[Agent] | None = None, latency: LatencyMeter | None = None):
        self.task_name, self.seed = task, seed
        self.viewer = viewer
        self.scenario = scenario
        self.replay = replay
        self.agents = list(agents or [])
        self.playing = True
        self.speed = 1.0
        self.stats = LoopStats()
        self.latency = latency or LatencyMeter()  # input to motion, frame to suggestion (app/latency.py)
        self._shown: list[float] = []  # hand inputs moved since the last publish (their arrival times)
        self.frame: CameraFrame | None = None
        self.frame_seq = 0
        self.assist: RobotAssist | None = None
        self.world: World | None = None
        self._remainder = 0.0
        self._step_once = False
        self._script_done_at: float | None = None
        self.seated = False  # a person in the browser seat drives the human's working hand
        if scenario is not None:
            check_scenario(scenario)  # a step the task's models forbid: refused before anything runs
        self._load(task)

    # ------------------------------------------------------------------ world lifecycle

    def _load(self, task: str) -> None:
        if self.world is not None:
            self.world.close()
        scripted = self.scenario is not None and task in (self.scenario.task.name, self.scenario.task.path)
        spec = self.scenario.task if scripted else load_task(task)
        self.world = with_rules(World.build(spec, seed=self.seed))
        self.task_name = spec.name
        self._task_file = spec.path  # a reset reloads the file, wherever it is
        self._cursor = 0
        self._script_done_at = None
        self._seen_events = 0
        self.assist = None
        if self.seated:
            self.world.take_seat()  # a reset or a new task keeps the person in the seat
        self.frame = self.world.render()
        self.frame_seq += 1
        for agent in self.agents:
            agent.reset(self.world)
        if self.viewer is not None:
            self.viewer.show_scene(self.world.describe(), list(self.world.task.actions), available_tasks())

    def close(self) -> None:
        for agent in self.agents:
            agent.close()
        if self.world is not None:
            self.world.close()
            self.world = None

    # ------------------------------------------------------------------ the loop

    def run(self, max_steps: int | None = None, realtime: bool = True) -> None:
        """Tick until interrupted, or until the world has stepped `max_steps` times.

        In real time a tick comes every 1/LOOP_HZ seconds and advances the scene by the wall
        time since the last one (at most a period: a loop that falls behind slows the scene
        rather than jumping). A browser's command wakes the loop at once, and that tick
        advances a whole period, so a person's key press shows in the hand without waiting out
        the tick; the scene, a period ahead at most, gives it back over the next ticks."""
        period = 1.0 / LOOP_HZ
        wait = getattr(self.viewer, "wait_for_command", None)
        owed, last, woken = 0.0, time.perf_counter() - period, False
        while max_steps is None or self.world.step_count < max_steps:
            started = time.perf_counter()
            if not realtime:
                self.tick(period)
                continue
            owed, last = min(period, owed + started - last), started
            advance = period if woken else max(0.0, owed)
            owed -= advance
            self.tick(advance)
            remaining = period - (time.perf_counter() - started)
            woken = False
            if remaining > 0:
                if wait is not None:
                    woken = wait(remaining)
                else:
                    time.sleep(remaining)

    def tick(self, wall_seconds: float = 1.0 / LOOP_HZ) -> None:
        self._apply_commands()
        if self.playing or self._step_once:
            self._advance(STEP_SECONDS if self._step_once else wall_seconds * self.speed)
            self._step_once = False
        self._publish()
        self.latency.published()
        self.stats.tick()

    def _advance(self, sim_seconds: float) -> None:
        world = self.world
        exact = sim_seconds * PHYSICS_HZ + self._remainder
        steps = int(exact)
        self._remainder = exact - steps
        for _ in range(steps):
            self._feed_script()
            if self.world is not world:  # the finished script was replayed: a new world, from the next tick
                self._remainder = 0.0
                return
            started = time.perf_counter()
            frame = step_world(world, self.agents, self._publish)
            moved = self.latency.stepped(world.step_count)
            if self.viewer is not None:
                self._shown.extend(moved)
            if frame is not None:
                self.latency.frame(started)
                self.frame = frame
                self.frame_seq += 1
        for agent in self.agents:
            agent.tick(world)
            proposal = agent.proposed_assist()
            if proposal is not None:
                self.assist = proposal
        self._report_refusals()

    def _feed_script(self) -> None:
        """Submit the scenario's next human step once the human is free."""
        world = self.world
        if self.scenario is None or not world.idle or world.human.seated:
            return  # the scripted human waits while a person drives
        steps = [s for s in self.scenario.steps if s.human or s.robot]
        if self._cursor < len(steps):
            step = steps[self._cursor]
            world.submit(HumanCommand(step.human) if step.human else RobotAssist.for_action(world.task, step.robot))
            self._cursor += 1
        elif self.replay:
            if self._script_done_at is None:
                self._script_done_at = world.time
            elif world.time - self._script_done_at > REPLAY_PAUSE:
                self._load(self._task_file)

    def _report_refusals(self) -> None:
        events = self.world.events
        for event in events[self._seen_events:]:
            if event.kind == "refused" and self.viewer is not None:
                self.viewer.notify(None, "Refused", event.message)
        self._seen_events = len(events)

    # ------------------------------------------------------------------ commands

    def _apply_commands(self) -> None:
        if self.viewer is None:
            return
        for command in self.viewer.drain():
            try:
                self.apply(command)
            except BadInput as err:
                self.viewer.notify(command.client_id, "Refused", err.message)

    def apply(self, command: Command) -> None:
        """Carry out one command from a browser (BadInput if it cannot be done); the latency
        meter and every agent hear of it, done or refused."""
        refused = None
        try:
            self._carry_out(command)
        except BadInput as err:
            refused = err.message
            raise
        finally:
            self.latency.command(command, self.world.step_count, refused)
            for agent in self.agents:
                agent.on_input(command, self.world, refused)

    def _carry_out(self, command: Command) -> None:
        if isinstance(command, Play):
            self.playing = True
        elif isinstance(command, Pause):
            self.playing = False
        elif isinstance(command, StepOnce):
            self._step_once = True
        elif isinstance(command, Reset):
            self._load(self._task_file)
        elif isinstance(command, ChooseTask):
            if command.task not in available_tasks():
                raise BadInput("task", f"one of {', '.join(available_tasks())}, got {command.task!r}")
            if self.scenario is not None and self.scenario.task.name != command.task:
                self.scenario = None  # a person drives the new task
            self._load(command.task)
        elif isinstance(command, SetSpeed):
            self.speed = float(command.speed)
        elif isinstance(command, DoHumanAction):
            self.world.submit(HumanCommand(command.action))
        elif isinstance(command, ApproveAssist):
            if self.assist is None:
                raise BadInput("assist", "a robot assist to approve, but none is proposed")
            self.world.submit(self.assist)
            self.assist = None
        elif isinstance(command, RejectAssist):
            self.assist = None
        elif isinstance(command, TakeSeat):
            self.seated = True
            self.world.take_seat()
        elif isinstance(command, HandBack):
            self.seated = False
            self.world.hand_back()
        elif isinstance(command, MoveHand):
            if (command.goal is None) == (command.delta is None):
                raise BadInput("hand", "a goal or a delta for the palm (one of them)")
            self.world.drive_hand(goal=command.goal, delta=command.delta)
        elif isinstance(command, PointHand):
            self.world.point_hand(command.ray_origin, command.ray_direction)
        elif isinstance(command, RestHand):
            self.world.rest_hand()
        elif isinstance(command, ShapeHand):
            self.world.shape_hand(command.gesture)
        elif isinstance(command, AgentCommand):
            agent = next((a for a in self.agents if a.name == command.agent), None)
            if agent is None:
                raise BadInput("agent", f"one of {', '.join(a.name for a in self.agents) or 'no agents'}, "
                                        f"got {command.agent!r}")
            agent.handle(dict(command.payload))

    # ------------------------------------------------------------------ publishing

    def _seat_view(self) -> SeatView:
        human = self.world.human
        person = human.person
        if person is None:
            return SeatView(seated=human.seated, waiting=human.seated)
        held = human.hand.held
        return SeatView(True, goal=tuple(round(float(v), 4) for v in person.goal()),
                        holding=held.name if held is not None else None,
                        last=person.events[-1] if person.events else "", moving=person.busy)

    def _publish(self) -> None:
        if self.viewer is None or not self.viewer.wants_state():
            return
        world = self.world
        human = world.human.action.name if world.human.action else "idle"
        activity = "human: driven by a person in the seat" if world.human.person is not None else f"human: {human}"
        if world.robot is not None and world.robot.busy:
            activity += " · robot: moving"
        suggestion, extras = None, {}
        for agent in self.agents:
            suggestion = agent.suggestion() or suggestion
            extras.update(agent.extras())
        appearance = {(name, link): rgba for name, body in world.bodies.items()
                      for link, rgba in body.colour_overrides.items()}
        extras["seat"] = self._seat_view()
        round_trips = getattr(self.viewer, "round_trips", None)
        while round_trips:
            self.latency.echoed([round_trips.popleft()])
        echo, self._shown = tuple(self._shown), []
        self.viewer.publish(ViewState(
            snapshot=world.snapshot(),
            status=StatusView(world.task.name, world.step_count, world.time, self.stats.fps,
                              self.playing, self.speed, activity, self.latency.line()),
            camera=self.frame.rgb if self.frame is not None else None, camera_seq=self.frame_seq,
            suggestion=suggestion,
            assist=f"{self.assist.prop} to {self.assist.to}" if self.assist else None,
            appearance=appearance, extras=extras, echo=echo))
