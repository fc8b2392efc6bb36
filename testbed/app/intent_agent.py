"""The intention agent: perception's readings -> MDP states -> the suggested next action.

Each camera frame, the perception agent's latest `Observation` becomes a `SceneReading`; every
intention model the scene task declares (`task_model.models_of`: coffee making, cube
stacking, both on the tabletop) feeds it to its `StateTracker`. The model whose state changed
last is the active one: its policy's action in the current state is the suggestion, a
correction (Fig. 10's yellow command) when the human's last step left the plan. When the
suggested action is one the arm can do (`assist: true` in the task file: placing or removing
a cube) the agent proposes it as a robot assist, which a person approves in the browser.

`noise`: a seeded rate at which each frame's reading is replaced by a wrong one (a random
other stack, content, area or held prop), to test that the model tolerates perception errors.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from testbed.app.loop import Agent
from testbed.app.perception_agent import PerceptionAgent
from testbed.app.readings import reading_from
from testbed.intent.compiled import LearnedPolicy, learned_policy
from testbed.intent.scene_reading import SceneReading
from testbed.intent.state_tracker import StateTracker
from testbed.intent.suggest import Suggestion, suggest
from testbed.intent.task_model import TaskModel, models_of
from testbed.sim.world import RobotAssist, World
from testbed.viewer.state import SuggestionView


@dataclass
class _Watch:
    learned: LearnedPolicy
    tracker: StateTracker
    changed_at: float = -1.0


@dataclass
class ReadingNoise:
    """Replaces a frame's reading, at `rate`, by a wrong one (seeded). What it garbles are the
    things the models read: the stack of `stackables`, the content of `containers`, the area of
    `located` props, and what the hand holds."""

    rate: float
    seed: int = 0
    stackables: tuple[str, ...] = ()
    containers: tuple[str, ...] = ()
    located: tuple[str, ...] = ()
    contents: tuple[str, ...] = ("empty",)  # what a container can hold: empty and the task's substances
    corrupted: int = 0
    rng: np.random.Generator = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not 0.0 <= self.rate <= 1.0:
            raise ValueError(f"noise rate {self.rate} not in [0, 1]")
        self.rng = np.random.default_rng(self.seed)

    def watch(self, models: tuple[TaskModel, ...], contents: tuple[str, ...] = ("empty",)) -> None:
        """Garble what these models read; a garbled container holds one of `contents`."""
        self.contents = contents
        self.stackables = tuple(sorted({m for model in models for f in model.features for m in f.members}))
        self.containers = tuple(sorted({f.of for model in models for f in model.features if f.kind == "content"}))
        self.located = tuple(sorted({f.of for model in models for f in model.features if f.kind == "area"}))

    def __call__(self, reading: SceneReading) -> SceneReading:
        if self.rng.random() >= self.rate:
            return reading
        self.corrupted += 1
        props = sorted(reading.areas)
        cubes = [p for p in props if p in self.stackables]
        k = int(self.rng.integers(0, len(cubes) + 1)) if cubes else 0
        stack = tuple(self.rng.permutation(cubes)[:k]) if cubes else reading.stack
        held = [None, *props][int(self.rng.integers(0, len(props) + 1))]
        content = self.contents[int(self.rng.integers(0, len(self.contents)))]
        areas = dict(reading.areas)
        for prop in self.located:
            if prop in areas:
                areas[prop] = ("inside", "outside")[int(self.rng.integers(0, 2))]
        contents = {c: content for c in self.containers}
        return SceneReading(reading.time, reading.gesture, held, areas, stack, contents, reading.positions)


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
        declared = models_of(world.task)
        if self.models is not None:
            declared = tuple(m for m in declared if m.name in self.models)
        if self.noise is not None:
            self.noise.watch(declared, world.task.substances.contents)
        self.watches = []
        for model in declared:  # each model's compiled policy (compiled first where stale)
            learned = learned_policy(model, self.method)
            self.watches.append(_Watch(learned, StateTracker(model.encoder(learned.demonstration.name))))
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
        learned = watch.learned
        return suggest(learned.task, learned.policy, watch.tracker.state, watch.tracker.last_step)

    def suggestion(self) -> SuggestionView | None:
        watch, s = self.active, self.current()
        if s is None:
            return None
        learned = watch.learned
        source = f"{learned.method} policy · {learned.task.name} · state {learned.task.states[s.state].number}"
        if s.off_plan:
            source = f"your last step left the plan (the plan was: {s.expected}) · " + source
        return SuggestionView(s.text, s.off_plan, source)

    def proposed_assist(self) -> RobotAssist | None:
        """The suggested action, once per state, when the arm may do it and is free to."""
        world, s, watch = self.world, self.current(), self.active
        if s is None or world is None or world.robot is None or world.robot.busy:
            return None
        action = world.task.actions.get(s.action_name)
        key = (watch.learned.name, s.state, len(watch.tracker.steps))
        if action is None or not action.assist or key == self._proposed_for:
            return None
        self._proposed_for = key
        return RobotAssist.for_action(world.task, s.action_name)

    def extras(self) -> dict:
        watch = self.active
        if watch is None:
            return {}
        learned, tracker = watch.learned, watch.tracker
        task = learned.task
        reward = learned.reward
        return {"intent": {
            "model": learned.task_model.name, "demonstration": learned.demonstration.name,
            "task": task.name, "method": learned.method,
            "source": learned.source, "trials": learned.trials,
            "state": tracker.state, "states": [f"{st.number}: {st.name}" for st in task.states],
            "numbers": [st.number for st in task.states],
            "policy": task.action_names(learned.policy),
            "next": task.successor[np.arange(task.n_states), learned.policy].tolist(),
            "layers": task.depths().tolist(),
            "reward": None if reward is None else [float(r) for r in np.asarray(reward).ravel()],
            "steps": [[st.state, task.actions[st.action].name, st.next_state] for st in tracker.steps[-6:]],
        }}
