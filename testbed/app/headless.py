"""The loop without a browser: one world, its agents, the human's actions one at a time.

`testbed scenario run` and the demonstration recorder drive the scene this way: perform an
action (the world steps until every actor is idle, the camera renders when due and each
frame goes to the agents, which tick at the app's loop rate), then let the scene settle so
perception sees the result.
"""

from __future__ import annotations

from testbed.app.loop import LOOP_HZ, Agent, step_world
from testbed.app.rules import with_rules
from testbed.errors import BadInput
from testbed.sim.world import PHYSICS_HZ, HumanCommand, RobotAssist, World
from testbed.tasks.spec import Task

SETTLE_SECONDS = 0.6
"""Rest after an action before its result is read: the tracker's hold plus a few frames."""

TICK_STEPS = int(round(PHYSICS_HZ / LOOP_HZ))


class Headless:
    def __init__(self, task: Task, seed: int, agents: list[Agent]):
        self.world = with_rules(World.build(task, seed=seed))
        self.agents = list(agents)
        self._steps = 0
        for agent in self.agents:
            agent.reset(self.world)
        first = self.world.render()
        for agent in self.agents:
            agent.on_frame(first)

    def close(self) -> None:
        self.world.close()

    def __enter__(self) -> Headless:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def step(self) -> None:
        """One physics step; the camera renders when due and the agents tick at the loop rate."""
        step_world(self.world, self.agents)
        self._steps += 1
        if self._steps % TICK_STEPS == 0:
            for agent in self.agents:
                agent.tick(self.world)

    def advance(self, seconds: float) -> None:
        for _ in range(int(round(seconds * PHYSICS_HZ))):
            self.step()

    def perform(self, command: str | HumanCommand | RobotAssist, timeout: float = 90.0,
                settle: float = SETTLE_SECONDS) -> None:
        """Do one command (a human action's name, or a robot assist) and wait for the scene.

        BadInput if it is refused: an action the task's models do not allow now (`rules.py`),
        or one that is physically impossible."""
        world = self.world
        if isinstance(command, str):
            command = HumanCommand(command)
        seen = len(world.events)
        world.submit(command)
        end = world.time + timeout
        self.step()
        while not world.idle:
            if world.time >= end:
                raise TimeoutError(f"{command} still running after {timeout} s")
            self.step()
        refused = [e for e in world.events[seen:] if e.kind == "refused"]
        if refused:
            raise BadInput(f"action {getattr(command, 'name', command)!r}", refused[0].message)
        self.advance(settle)
