"""The physical mode: the full PyBullet scene, the arm's moves carried out by the Panda, the
state read by perception as in the browser.

The same calls as `symbolic_team.SymbolicTeam`, over `app.headless.Headless` with the
perception and intention agents of `testbed run`: the camera renders, the gesture and object
layers read each frame, the state tracker turns readings into steps and the predictor
suggests (the arm's own steps credited to it, `app.intent_agent`). What the arm observes
(`state`, the prop in the human's hand) is perception's; the simulated human decides from the
world as it is (it is a person at the table, not a camera), and the scores are kept from the
simulator's ground truth, read through the model's predicates, as a referee would. The human
performs actions through the scene's rule book (`app.rules`) and the physics; the arm through
`RobotAssist`: what either refuses is refused here.
"""

from __future__ import annotations

import itertools

import numpy as np

from testbed.app.headless import Headless
from testbed.app.intent_agent import IntentAgent
from testbed.app.loop import Agent
from testbed.app.perception_agent import PerceptionAgent
from testbed.app.readings import reading_from, reading_from_truth
from testbed.envs.symbolic_team import HUMAN, ROBOT
from testbed.envs.team_task import TeamTask
from testbed.sim.world import HumanCommand, RobotAssist

SETTLE_SECONDS = 0.6
"""The scene's rest before an episode starts: perception reads the start state."""


class _FrameKeeper(Agent):
    name = "frames"

    def __init__(self) -> None:
        self.latest = None

    def on_frame(self, frame) -> None:
        self.latest = frame


class PhysicalTeam:
    mode = "physical"

    def __init__(self, team: TeamTask, predictor: str = "irl"):
        self.team = team
        self.predictor = predictor
        self.names = team.action_names
        self.stop = team.symbolic.stop
        self.successor = team.symbolic.successor
        self.encoder = team.model.encoder(team.demonstration.name)
        self.perception = PerceptionAgent()
        self.run: Headless | None = None
        cam = team.task.camera
        self._shape = (cam.height, cam.width, 3)

    # ------------------------------------------------------------------ episode

    def reset(self, seed: int, draws: np.ndarray | None = None) -> None:
        """A new episode in a new scene built with `seed` (`draws` are the symbolic mode's: here
        the physics times every action)."""
        self.close()
        self.seed = seed
        self.intent = IntentAgent(self.perception, self.predictor, models=(self.team.model.name,))
        self.frames = _FrameKeeper()
        self.run = Headless(self.team.task, seed, [self.perception, self.intent, self.frames])
        self.run.advance(SETTLE_SECONDS)
        self.world = self.run.world
        self.t0 = self.world.time
        self.doing: dict[str, int | None] = {HUMAN: None, ROBOT: None}
        self._landed = {HUMAN: False, ROBOT: False}  # its step already credited while it acts
        self.arm_since: float | None = None
        self.steps: list[tuple[str, int]] = []
        self.counted = {HUMAN: 0, ROBOT: 0}
        self.lost = 0
        self.corrections = 0
        self.ended = False
        start = self._read_truth()
        self._known = self.team.symbolic.start if start is None else start  # the referee's state
        self._counted_key = None
        self._own: tuple[int, int] | None = None  # (the state perception read, the arm's action's result)

    def close(self) -> None:
        if self.run is not None:
            self.run.close()
            self.run = None

    # ------------------------------------------------------------------ what is seen

    @property
    def time(self) -> float:
        return self.world.time - self.t0

    @property
    def state(self) -> int | None:
        """The state the arm believes: perception's (the intention agent's tracker), and where
        the arm has just done an action that perception has not seen yet (the frames read no
        state while a prop is in the human's hand), the state that action led to: the arm
        knows what it did."""
        watch = self.intent.active
        seen = None if watch is None else watch.tracker.state
        if self._own is not None:
            if seen == self._own[0]:
                return self._own[1]
            self._own = None  # perception has caught up, or the world moved on
        return seen

    @property
    def true_state(self) -> int:
        """The state as a referee keeps it: the simulator's ground truth read through the model's
        predicates whenever an actor is done, the steps taken since where it cannot be read (a
        prop in the arm's gripper is in no state of the model)."""
        return self._known

    def _read_truth(self) -> int | None:
        s = self.encoder.encode(reading_from_truth(self.world))
        return None if s is None else int(s)

    def busy(self, by: str) -> bool:
        return self.doing[by] is not None

    def action_of(self, by: str) -> int | None:
        return self.doing[by]

    def prop_of(self, by: str) -> str | None:
        a = self.doing[by]
        return None if a is None else self.team.props[a]

    def arm_started(self) -> float | None:
        return self.arm_since

    def human_held(self) -> str | None:
        """The prop perception sees in the human's hand."""
        observation = self.perception.latest
        return None if observation is None else reading_from(observation).held

    def suggestion(self) -> tuple[int, bool] | None:
        s = self.intent.current()
        return None if s is None else (s.action, s.off_plan)

    def frame(self) -> np.ndarray:
        latest = self.frames.latest
        return np.zeros(self._shape, np.uint8) if latest is None else latest.rgb[..., :3]

    def frame_shape(self) -> tuple[int, int, int]:
        return self._shape

    def render(self) -> np.ndarray:
        return self.frame()

    # ------------------------------------------------------------------ acting

    def start(self, by: str, action: int) -> bool:
        """`by` starts `action` in the scene; False where the scene refuses it (the rules, the
        physics, the arm's reach) or the actor is busy."""
        if self.doing[by] is not None:
            return False
        world, name = self.world, self.names[action]
        command = HumanCommand(name) if by == HUMAN else RobotAssist.for_action(world.task, name)
        seen = len(world.events)
        world.submit(command)
        self.run.step()
        if any(e.kind == "refused" for e in world.events[seen:]):
            return False
        self.doing[by] = action
        if by == ROBOT:
            self.arm_since = self.time
        return True

    def _actor_busy(self, by: str) -> bool:
        world = self.world
        if by == HUMAN:
            return world.human.busy or any(isinstance(c, HumanCommand) for c in world.queue)
        return world.robot is not None and (world.robot.busy or any(isinstance(c, RobotAssist) for c in world.queue))

    def advance(self, seconds: float) -> bool:
        """Step the scene until an actor is done, at most `seconds`; True if one was."""
        end = self.time + seconds
        while self.time < end - 1e-9:
            self.run.step()
            freed = [by for by in (HUMAN, ROBOT) if self.doing[by] is not None and not self._actor_busy(by)]
            if freed:
                self._account(freed)
                return True
        return False

    def _account(self, freed: list[str]) -> None:
        """The actors done: which steps the true state shows, and who took them. A change may
        show an action still under way (a cube let go before the hand is back at rest): it is
        credited then, once. Where the state cannot be read now, each done action whose
        precondition holds is taken to have landed, and the next reading settles it."""
        after = self._read_truth()
        known = self._known
        acting = {by: a for by, a in self.doing.items() if a is not None and not self._landed[by]}
        if ROBOT in freed:
            seen = self.state
            a = self.doing[ROBOT]
            if seen is not None and self.successor[seen, a] >= 0:
                self._own = (seen, int(self.successor[seen, a]))
        if after is None:
            for by in freed:
                if by in acting and self.successor[self._known, acting[by]] >= 0:
                    self._took(by, acting[by])
                    self._known = int(self.successor[self._known, acting[by]])
        elif after != known:
            path = self._explain(known, after, acting)
            if path is None:
                self.lost += 1  # the scene is not where any of the actions leads: something was undone
            for by, a in path or ():
                self._took(by, a)
                self._landed[by] = by not in freed
            self._known = after
        else:
            for by in freed:
                if by not in acting:
                    continue
                if self.successor[known, acting[by]] == known:  # a self-loop (stop, a second spoonful)
                    self._took(by, acting[by])
                elif self.successor[known, acting[by]] >= 0:
                    self.lost += 1  # its effect did not happen: the other was in its way
        for by in freed:
            self.doing[by], self._landed[by] = None, False
        self._watch_suggestion()

    def _explain(self, before: int, after: int, acting: dict[str, int]) -> list[tuple[str, int]] | None:
        """The actions under way, one or two in some order, that take `before` to `after`."""
        succ = self.successor
        for by, a in acting.items():
            if succ[before, a] == after:
                return [(by, a)]
        for (b1, a1), (b2, a2) in itertools.permutations(acting.items(), 2):
            mid = succ[before, a1]
            if mid >= 0 and succ[mid, a2] == after:
                return [(b1, a1), (b2, a2)]
        return None

    def _took(self, by: str, action: int) -> None:
        self.steps.append((by, action))
        if action != self.stop:
            self.counted[by] += 1
        else:
            self.ended = True

    def _watch_suggestion(self) -> None:
        watch = self.intent.active
        if watch is None:
            return
        key = len(watch.tracker.steps)
        s = self.intent.current()
        if s is not None and s.off_plan and key != self._counted_key:
            self._counted_key = key
            self.corrections += 1
