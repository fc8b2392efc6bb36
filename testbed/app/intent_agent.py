"""The intention agent: perception's readings -> MDP states -> the predicted next action, suggested.

Each camera frame, the perception agent's latest `Observation` becomes a `SceneReading`; every
intention model the scene task declares (`task_model.models_of`: coffee making, cube
stacking, both on the tabletop) feeds it to its `StateTracker`, and each step the tracker
explains goes on to the model's predictor (`testbed.predict`: the IRL paper's LP-IRL policy by
default, or any predictor by name, `module:Class` or `file.py:Class`). The model whose state
changed last is the active one: its predictor's most likely action is the suggestion, a
correction (Fig. 10's yellow command) when the human's last step was not the one suggested
before it. When the suggested action is one the arm can do (`assist: true` in the task file:
placing or removing a cube) the agent proposes it as a robot assist, which a person approves
in the browser. A step the arm takes is a step of the team: the arm knows which action its move
carries out (`RobotArm.action`, its own state, not the simulator's ground truth of the human),
and the step the tracker then explains with that action is told to the predictor as the arm's
(`Session.observe(by="robot")`), so what follows it is never a correction; and while the arm
works, and after its step until the human works again, the human's resting hand waits
rather than stops. Scenario steps by the arm,
an approved assist and an environment's arm (`testbed.envs`) all pass through here. A
predictor that fails (raises, or answers no distribution) is shown as
failed, with its message, and the scene goes on.

`noise`: a seeded rate at which each frame's reading is replaced by a wrong one (a random
other stack, content, area or held prop: `intent/reading_noise.py`), to test that the model
tolerates perception errors.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from testbed.app.loop import Agent
from testbed.app.perception_agent import PerceptionAgent
from testbed.app.readings import reading_from
from testbed.intent.reading_noise import ReadingNoise
from testbed.intent.state_tracker import StateTracker
from testbed.intent.suggest import Suggestion
from testbed.intent.task_model import models_of
from testbed.predict.fitting import Fitted, fitted
from testbed.predict.loading import load_predictor
from testbed.predict.session import PredictorFault, Session
from testbed.sim.world import RobotAssist, World
from testbed.viewer.state import SuggestionView


ARM_CREDIT_SECONDS = 1.0
"""How long after the arm's move ends a step with its action is still the arm's: the tracker's
hold and a few frames."""


@dataclass
class _Watch:
    fitted: Fitted
    session: Session
    tracker: StateTracker
    changed_at: float = -1.0
    arm_owes: str | None = None  # the action of the arm's move, until a step shows it


class IntentAgent(Agent):
    name = "intent"

    _read = None  # the last observation read (see on_frame)

    def __init__(self, perception: PerceptionAgent, predictor: str = "irl", noise: ReadingNoise | None = None,
                 models: tuple[str, ...] | None = None):
        self.perception = perception
        self.spec = load_predictor(predictor)  # a predictor that does not load: BadInput before any scene
        self.noise = noise
        self.models = models
        self.watches: list[_Watch] = []
        self.world: World | None = None
        self.fault: PredictorFault | None = None
        self._proposed_for: tuple | None = None

    @property
    def method(self) -> str:
        """The predictor, as it was asked for (irl, frequency, markov, FILE.py:Class ...)."""
        return self.spec.spec

    # ------------------------------------------------------------------ the loop

    def reset(self, world: World) -> None:
        self.world = world
        declared = models_of(world.task)
        if self.models is not None:
            declared = tuple(m for m in declared if m.name in self.models)
        if self.noise is not None:
            self.noise.watch(declared, world.task.substances.contents)
        self.watches, self.fault = [], None
        for model in declared:  # each model's predictor, fitted for the scene (the IRL: its compiled file)
            try:
                fit = fitted(self.spec, model)
            except PredictorFault as fault:
                self.fault = fault
                continue
            session = Session(fit.predictor, fit.demonstration.task.n_actions, self.spec.name)
            self.watches.append(_Watch(fit, session, StateTracker(model.encoder(fit.demonstration.name))))
        self._proposed_for = None
        self._arm_was_busy = False
        self._read = None  # the last observation read (a dropped frame leaves it in place)

    def _arm(self, now: float) -> bool:
        """Whether the arm is at work now; a move that starts puts its action on every model's
        account, and a move ended ARM_CREDIT_SECONDS ago with no step to show for it is cleared."""
        arm = None if self.world is None else self.world.robot
        busy = arm is not None and arm.busy
        if busy and not self._arm_was_busy:
            for watch in self.watches:
                watch.arm_owes = arm.action
        elif not busy and arm is not None and arm.finished_at is not None \
                and now - arm.finished_at > ARM_CREDIT_SECONDS:
            for watch in self.watches:
                watch.arm_owes = None
        self._arm_was_busy = busy
        return busy

    def on_frame(self, frame) -> None:
        observation = self.perception.latest
        if observation is None or observation is self._read:
            return  # none yet, or the camera's frame was dropped: nothing new to read
        self._read = observation
        reading = reading_from(observation)
        if self.noise is not None:
            reading = self.noise(reading)
        arm_busy = self._arm(reading.time)
        person = self.world is not None and self.world.human.person is not None  # a person drives the hand
        for watch in self.watches:
            before = watch.tracker.state
            steps = watch.tracker.feed(reading, arm_busy, stop_at_home=person)
            if watch.tracker.state != before and before is not None:
                watch.changed_at = reading.time
            self._tell(watch, before, steps, reading.time)

    def _tell(self, watch: _Watch, before: int | None, steps, time: float) -> None:
        """Hand the predictor what the tracker saw: each step it explained (the arm's, where it
        is the action the arm's move owes), or a state it holds with no step (the start, a
        change no action explains)."""
        if self.fault is not None:
            return
        try:
            state = watch.tracker.state
            if state != before and not steps:
                watch.session.observe(state, None, time)
            for step in steps:
                if watch.session.state != step.state:  # an unexplained change came first
                    watch.session.observe(step.state, None, time)
                by = "human"
                if watch.arm_owes is not None and watch.tracker.task.actions[step.action].name == watch.arm_owes:
                    by, watch.arm_owes = "robot", None
                watch.session.observe(step.next_state, step.action, time, by)
                if by == "robot":
                    watch.tracker.arm_stepped()
        except PredictorFault as fault:
            self.fault = fault

    # ------------------------------------------------------------------ what it says

    @property
    def active(self) -> _Watch | None:
        live = [w for w in self.watches if w.tracker.state is not None]
        return max(live, key=lambda w: w.changed_at) if live else None

    def current(self) -> Suggestion | None:
        watch = self.active
        if watch is None or self.fault is not None or watch.session.state is None:
            return None
        try:
            return watch.session.suggestion(watch.fitted.demonstration.task)
        except PredictorFault as fault:
            self.fault = fault
            return None

    def suggestion(self) -> SuggestionView | None:
        if self.fault is not None:
            return SuggestionView(f"predictor {self.fault.predictor} failed", True, self.fault.detail)
        watch, s = self.active, self.current()
        if s is None:
            return None
        task = watch.fitted.demonstration.task
        source = f"{watch.fitted.label} · {task.name} · state {task.states[s.state].number}"
        if s.off_plan:
            source = f"your last step left the plan (the plan was: {s.expected}) · " + source
        return SuggestionView(s.text, s.off_plan, source)

    def proposed_assist(self) -> RobotAssist | None:
        """The suggested action, once per state, when the arm may do it and is free to."""
        world, s, watch = self.world, self.current(), self.active
        if s is None or world is None or world.robot is None or world.robot.busy:
            return None
        action = world.task.actions.get(s.action_name)
        key = (watch.fitted.name, s.state, len(watch.tracker.steps))
        if action is None or not action.assist or key == self._proposed_for:
            return None
        self._proposed_for = key
        return RobotAssist.for_action(world.task, s.action_name)

    def extras(self) -> dict:
        watch = self.active
        if watch is None:
            return {}
        fit, tracker = watch.fitted, watch.tracker
        task = fit.demonstration.task
        policy = fit.state_policy()
        s = self.current()
        return {"intent": {
            "model": fit.model.name, "demonstration": fit.demonstration.name,
            "task": task.name, "method": fit.label.removesuffix(" policy"), "predictor": self.spec.name,
            "source": fit.source, "trials": fit.trials,
            "state": tracker.state, "states": [f"{st.number}: {st.name}" for st in task.states],
            "numbers": [st.number for st in task.states],
            "suggested": None if s is None else s.action_name,
            # the action suggested in every state, where the predictor's answer is its state's alone
            "policy": None if policy is None else task.action_names(policy),
            "next": None if policy is None else task.successor[np.arange(task.n_states), policy].tolist(),
            "layers": task.depths().tolist(),
            "reward": None if fit.reward is None else [float(r) for r in np.asarray(fit.reward).ravel()],
            "steps": [[st.state, task.actions[st.action].name, st.next_state] for st in tracker.steps[-6:]],
        }}
