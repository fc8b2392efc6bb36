"""The intention agent: perception's readings -> MDP states -> the suggested next action.

Each camera frame, the perception agent's latest `Observation` becomes a `SceneReading`; every
intention model that watches the scene task (`catalog.FOR_SCENE`: coffee making, cube
stacking, both on the tabletop) feeds it to its `StateTracker`. The model whose state changed
last is the active one: its policy's action in the current state is the suggestion, a
correction (Fig. 10's yellow command) when the human's last step left the plan. When the
suggested action is one the arm can do (placing or removing a cube) the agent proposes it as
a robot assist, which a person approves in the browser.

`noise`: a seeded rate at which each frame's reading is replaced by a wrong one (a random
other stack, content or held prop), to test that the model tolerates perception errors.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from testbed.app.loop import Agent
from testbed.app.perception_agent import PerceptionAgent
from testbed.app.readings import reading_from
from testbed.intent.catalog import FOR_SCENE, MODELS
from testbed.intent.encoders import StackingEncoder
from testbed.intent.scene_reading import SceneReading
from testbed.intent.state_tracker import StateTracker
from testbed.intent.suggest import Suggestion, suggest
from testbed.intent.trained import TrainedModel, trained
from testbed.sim.world import RobotAssist, World
from testbed.viewer.state import SuggestionView


@dataclass
class _Watch:
    trained: TrainedModel
    tracker: StateTracker
    changed_at: float = -1.0


class ReadingNoise:
    """Replaces a frame's reading, at `rate`, by a wrong one (seeded)."""

    def __init__(self, rate: float, seed: int = 0):
        if not 0.0 <= rate <= 1.0:
            raise ValueError(f"noise rate {rate} not in [0, 1]")
        self.rate, self.rng = rate, np.random.default_rng(seed)
        self.corrupted = 0

    def __call__(self, reading: SceneReading) -> SceneReading:
        if self.rng.random() >= self.rate:
            return reading
        self.corrupted += 1
        props = sorted(reading.areas) or ["cup"]
        cubes = [p for p in props if p.startswith("cube_")]
        k = int(self.rng.integers(0, len(cubes) + 1)) if cubes else 0
        stack = tuple(self.rng.permutation(cubes)[:k]) if cubes else reading.stack
        held = [None, *props][int(self.rng.integers(0, len(props) + 1))]
        content = ["empty", "water", "coffee_powder", "water_coffee"][int(self.rng.integers(0, 4))]
        areas = dict(reading.areas)
        if "cup" in areas:
            areas["cup"] = ("inside", "outside")[int(self.rng.integers(0, 2))]
        return SceneReading(reading.time, reading.gesture, held, areas, stack, content, reading.positions)


class IntentAgent(Agent):
    name = "intent"

    def __init__(self, perception: PerceptionAgent, method: str = "irl", noise: ReadingNoise | None = None,
                 models: tuple[str, ...] | None = None):
        self.perception = perception
        self.method = method
        self.noise = noise
        self.models = models
        self.watches: list[_Watch] = []
        self.world: World | None = None
        self._proposed_for: tuple | None = None

    # ------------------------------------------------------------------ the loop

    def reset(self, world: World) -> None:
        self.world = world
        names = self.models if self.models is not None else FOR_SCENE.get(world.task.name, ())
        self.watches = []
        for name in names:
            spec = MODELS[name]
            encoder = spec.encoder()
            if isinstance(encoder, StackingEncoder):
                encoder = StackingEncoder(encoder.task, _cube_colours(world))
            self.watches.append(_Watch(trained(name, self.method), StateTracker(encoder)))
        self._proposed_for = None

    def on_frame(self, frame) -> None:
        observation = self.perception.latest
        if observation is None:
            return
        reading = reading_from(observation)
        if self.noise is not None:
            reading = self.noise(reading)
        for watch in self.watches:
            before = watch.tracker.state
            watch.tracker.feed(reading)
            if watch.tracker.state != before and before is not None:
                watch.changed_at = reading.time

    # ------------------------------------------------------------------ what it says

    @property
    def active(self) -> _Watch | None:
        live = [w for w in self.watches if w.tracker.state is not None]
        return max(live, key=lambda w: w.changed_at) if live else None

    def current(self) -> Suggestion | None:
        watch = self.active
        if watch is None:
            return None
        model = watch.trained.model
        return suggest(model.task, model.policy, watch.tracker.state, watch.tracker.last_step)

    def suggestion(self) -> SuggestionView | None:
        watch, s = self.active, self.current()
        if s is None:
            return None
        model = watch.trained.model
        source = f"{model.method} policy · {model.task.name} · state {model.task.states[s.state].number}"
        if s.off_plan:
            source = f"your last step left the plan (the plan was: {s.expected}) · " + source
        return SuggestionView(s.text, s.off_plan, source)

    def proposed_assist(self) -> RobotAssist | None:
        """The suggested cube move, once per state, when the arm is free to do it."""
        world, s, watch = self.world, self.current(), self.active
        if s is None or world is None or world.robot is None or world.robot.busy:
            return None
        verb, _, colour = s.action_name.partition(" ")
        if verb not in ("place", "remove") or not colour:
            return None
        prop = _cube_colours(world, invert=True).get(colour)
        key = (watch.trained.name, s.state, len(watch.tracker.steps))
        if prop is None or key == self._proposed_for:
            return None
        self._proposed_for = key
        return RobotAssist(prop, "stack" if verb == "place" else "home")

    def extras(self) -> dict:
        watch = self.active
        if watch is None:
            return {}
        model, tracker = watch.trained.model, watch.tracker
        task = model.task
        reward = model.irl.reward if model.irl is not None else None
        return {"intent": {
            "model": watch.trained.name, "task": task.name, "method": model.method,
            "source": watch.trained.source, "trials": watch.trained.trials,
            "state": tracker.state, "states": [f"{st.number}: {st.name}" for st in task.states],
            "numbers": [st.number for st in task.states],
            "policy": task.action_names(model.policy),
            "next": [task.effects[(i, int(a))] for i, a in enumerate(model.policy)],
            "layers": _layers(task),
            "reward": None if reward is None else [float(r) for r in np.asarray(reward).ravel()],
            "steps": [[st.state, task.actions[st.action].name, st.next_state] for st in tracker.steps[-6:]],
        }}


def _layers(task) -> list[int]:
    """Each state's fewest steps from the start (the diagram's columns); unreachable: last."""
    depth = {task.start: 0}
    frontier = [task.start]
    while frontier:
        nxt = []
        for s in frontier:
            for (s1, _a), s2 in task.effects.items():
                if s1 == s and s2 not in depth:
                    depth[s2] = depth[s] + 1
                    nxt.append(s2)
        frontier = nxt
    last = max(depth.values()) + 1
    return [depth.get(i, last) for i in range(task.n_states)]


def _cube_colours(world: World, invert: bool = False) -> dict[str, str]:
    """Cube prop -> colour from the task file's `place {target}` targets (colour -> prop if invert)."""
    pairs = {}
    for name, action in world.task.actions.items():
        verb, _, colour = name.partition(" ")
        prop = getattr(action, "target", None)
        if verb == "place" and prop and prop.startswith("cube"):
            pairs[prop] = colour
    return {c: p for p, c in pairs.items()} if invert else pairs
