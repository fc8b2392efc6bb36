"""The teddy-bear robot in the loop: a thin adapter from its sensors to its mind to commands.

`BearAgent` (an `Agent` named "bear") carries, each tick, the marker tracker's samples
(testbed/sim/tracker.py: the human's palms and the props, 30 Hz of simulated time, with noise
and dropouts) and what the bear's body reports of itself (busy, what a paw holds, what its
last behaviour did, its arms' reach) into the bear's mind (testbed/hbkn/bear_mind.py), and
carries the mind's commands out: the head turned to a point, a behaviour queued on the world.
Nothing else is read from the simulator about the human or the objects (ground truth is for
scoring only, DESIGN.md); the reading and the deciding are all in the mind, testable without
a scene. The bear's toys are the props within BEAR_ZONE of its base.

`extras()` hands the viewer panel (testbed/viewer/hbkn_panel.py) `bear_view.panel(mind)`; bear
scenarios run in testbed/app/bear_scenario_runner.py.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from testbed.app.loop import Agent
from testbed.errors import BadInput, Problem
from testbed.hbkn.actions import HumanAction
from testbed.hbkn.bear_commands import BearBody, BehaviourOutcome, Look, button_action
from testbed.hbkn.bear_mind import STEP_SECONDS, WAIT_FOR_OBJECT, BearMind
from testbed.hbkn.bear_view import panel
from testbed.hbkn.store import HBKNStore, check_name
from testbed.hbkn.templates import BehaviourRecognizer
from testbed.sim.tracker import MarkerTracker
from testbed.sim.world import BearBehaviour, World

BEAR_ZONE = 0.3  # m: props this close to the bear's base are its toys (the perceived objects)


class BearAgent(Agent):
    name = "bear"

    def __init__(self, participant: str = "default", store: HBKNStore | str | Path | None = None,
                 objects: list[str] | None = None, recognizer: BehaviourRecognizer | None = None,
                 step_seconds: float = STEP_SECONDS, tracker_options: dict | None = None,
                 wait_for_object: float = WAIT_FOR_OBJECT):
        self.participant = check_name("participant", participant)
        if store is None:
            self._tmp = tempfile.TemporaryDirectory(prefix="bear-hbkn-")
            store = self._tmp.name
        self.store = store if isinstance(store, HBKNStore) else HBKNStore(store)
        self.wanted_objects = objects
        self.recognizer = recognizer or BehaviourRecognizer()
        self.step_seconds = float(step_seconds)
        self.tracker_options = dict(tracker_options or {})
        self.wait_for_object = float(wait_for_object)
        self.world: World | None = None
        self.mind: BearMind | None = None

    # ------------------------------------------------------------------ lifecycle

    def reset(self, world: World) -> None:
        self.world = world
        self.objects = self._bear_objects(world)
        self.tracker = MarkerTracker.attach(world.stage, **self.tracker_options)
        self.mind = BearMind(self.participant, self.store, self.objects, list(self.tracker.markers),
                             self.tracker.rate_hz, world.time, self.recognizer, self.step_seconds,
                             self.wait_for_object)

    def _bear_objects(self, world: World) -> list[str]:
        if self.wanted_objects is not None:
            missing = [o for o in self.wanted_objects if o not in world.props]
            if missing:
                raise BadInput("bear agent", Problem("objects", f"props of the scene ({', '.join(world.props)})",
                                                     repr(missing)))
            return list(self.wanted_objects)
        if world.bear is None:
            return []
        base = np.array(world.bear.body.pose().position)
        return [name for name, body in world.props.items()
                if np.linalg.norm(np.array(body.pose().position)[:2] - base[:2]) <= BEAR_ZONE]

    # ------------------------------------------------------------------ sensors in, commands out

    def tick(self, world: World) -> None:
        if world is not self.world or world.bear is None:
            return
        for sample in self.tracker.drain():
            self.mind.sense(sample)
        for command in self.mind.advance(world.time, self._body()):
            if isinstance(command, Look):
                world.bear.look_at(command.point)
            else:
                world.submit(BearBehaviour(command.behaviour, command.target))

    def _body(self) -> BearBody:
        bear = self.world.bear
        done = bear.outcome
        outcome = None if done is None else BehaviourOutcome(done.behaviour, done.target, done.touched, done.grasped,
                                                      done.released, done.reached, done.refused)
        return BearBody(self._bear_busy(), bear.held, outcome, bear.can_reach)

    def _bear_busy(self) -> bool:
        world = self.world
        return world.bear.busy or any(isinstance(c, BearBehaviour) for c in world.queue)

    def feedback(self, action: str | HumanAction) -> None:
        """Human feedback (Pos(B), Neg(B), HI(B)) or a behaviour, from a script."""
        self.mind.feedback(action)

    def handle(self, payload: dict) -> None:
        """A viewer button: {"feedback": "Pos"|"Neg"|"HI", "behaviour": "Tch"} (or {"action": "Pos(Tch)"})."""
        action = button_action(payload)
        if self.mind is None:
            raise BadInput("bear command", Problem("", "a scene with the bear", "none yet"))
        self.mind.feedback(action)

    # ------------------------------------------------------------------ for scripts and the viewer

    @property
    def busy(self) -> bool:
        """The bear has something to do or is doing it (a script waits for it)."""
        return self._bear_busy() or self.mind.has_work

    def extras(self) -> dict:
        return {} if self.mind is None else {"bear": panel(self.mind)}
