"""The symbolic mode: a discrete-event simulation of the human and the arm over the compiled model.

Time is continuous; an actor starts an action, which lasts as long as it takes in the scene
(`durations.py`: the human's drawn from the recorded demonstrations, the arm's from its timed
pick-and-place), and its effect lands on the model state then: at the end of the human's
action, when the arm lets the prop go (before it is home again). An effect whose precondition
no longer holds when it lands (the other actor changed the state in between) is lost and
counted as a conflict. Once an actor has a prop in hand (the human after the recorded reach,
`grasp_fraction`; the arm when its fingers close) the other cannot start an action on it
(`blocked`); the human sees where the arm is going from the start of its move and leaves
that prop alone. An arm that goes for the prop the human is reaching for races it: the first
to close its hand has it, and the other's action carries nothing (its effect is lost): an arm
that finds the prop in the hand goes home empty, as the Panda does in the scene.

It is one of the environments' two backends (the other is `physical_team.PhysicalTeam`, the
PyBullet scene); both answer the same calls, and `assist_env` / `team_parallel` drive either.
The arm's view of the state is the true one here (there is no camera); the suggestion and its
corrections come from a predictor following the steps (`testbed.predict`), told which were the
arm's, as in the scene.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from testbed.envs.team_task import TeamTask
from testbed.predict.fitting import fitted
from testbed.predict.loading import load_predictor
from testbed.predict.session import Session

HUMAN, ROBOT = "human", "robot"
DRAWS = 32
"""Duration draws kept per action and episode (the k-th occurrence takes the k-th, cyclically)."""


_GOLDEN, _M1, _M2 = np.uint64(0x9E3779B97F4A7C15), np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)
_S30, _S27, _S31 = np.uint64(30), np.uint64(27), np.uint64(31)


def uniform_draws(seed: int, n: int) -> np.ndarray:
    """`n` uniform draws in [0, 1) from `seed`: SplitMix64 over the counter (Steele, Lea and
    Flood 2014), vectorised; as good as a generator for drawing durations, and a few
    microseconds where a seeded numpy generator costs tens (one per episode counts, at
    20,000 steps a second)."""
    z = _GOLDEN * np.arange(1, n + 1, dtype=np.uint64)  # arrays wrap around silently, as SplitMix64 wants
    z += np.uint64(seed & 0xFFFFFFFFFFFFFFFF)
    z = (z ^ (z >> _S30)) * _M1
    z = (z ^ (z >> _S27)) * _M2
    z ^= z >> _S31
    return (z >> np.uint64(11)).astype(np.float64) * (1.0 / (1 << 53))


@dataclass
class Activity:
    """An action under way: who does it, when it started, when its effect lands and when it ends."""

    by: str
    action: int
    started: float
    effect_at: float
    ends: float
    grasp_at: float  # when the prop is in hand (seen so by whoever watches the hand)
    landed: bool = False
    failed: bool = False  # the other actor took the prop first: nothing to carry


class SymbolicTeam:
    mode = "symbolic"

    def __init__(self, team: TeamTask, predictor: str = "irl", suggestions: bool = True):
        """`suggestions`: follow the steps with the predictor (the corrections shown are counted);
        off, for the human-alone runs that only time the task."""
        self.team = team
        self.suggestions = suggestions
        task = team.symbolic
        self.successor = task.successor
        self.stop = task.stop
        self._fit = fitted(load_predictor(predictor), team.model, team.demonstration.name)
        self._words = team.demonstration.task
        # a predictor whose answer is its state's alone (the IRL's, the frequency baseline's) is
        # its policy table: the same suggestion and correction as a Session gives, at a lookup's cost
        self._policy = self._fit.state_policy()
        self.reset(0)

    # ------------------------------------------------------------------ episode

    def reset(self, seed: int, draws: np.ndarray | None = None) -> None:
        """A new episode; `draws`: the episode's uniform draws for the human's durations
        (n_actions x DRAWS; drawn from `seed` where not given)."""
        self.seed = seed
        n = self.team.symbolic.n_actions
        self._draws = (draws if draws is not None else uniform_draws(seed, n * DRAWS)).reshape(n, DRAWS)
        self._occurrences = [0] * n
        self.time = 0.0
        self.state = self.true_state = int(self.team.symbolic.start)
        self.doing: dict[str, Activity | None] = {HUMAN: None, ROBOT: None}
        self.steps: list[tuple[str, int]] = []  # (by, action) of every step that landed
        self.counted = {HUMAN: 0, ROBOT: 0}  # ... of which each did, stop aside
        self.lost = 0  # effects lost to the other actor's change
        self.corrections = 0
        self.ended = False
        self._planned: int | None = None  # the suggestion before the last step (policy tables)
        self._last: tuple[str, int] | None = None
        if self._policy is None:
            self.session = Session(self._fit.predictor, self.team.symbolic.n_actions, self._fit.spec.name)
            self.session.observe(self.state, None, 0.0)
        self._suggestion = None

    def close(self) -> None:
        pass

    # ------------------------------------------------------------------ what is seen

    def busy(self, by: str) -> bool:
        return self.doing[by] is not None

    def action_of(self, by: str) -> int | None:
        act = self.doing[by]
        return None if act is None else act.action

    def prop_of(self, by: str) -> str | None:
        act = self.doing[by]
        return None if act is None else self.team.props[act.action]

    def human_held(self) -> str | None:
        """The prop in the human's hand, as a camera would see it (once the reach is over)."""
        act = self.doing[HUMAN]
        if act is None or act.failed or self.time < act.grasp_at:
            return None
        return self.team.props[act.action]

    def blocked(self, by: str, action: int) -> bool:
        """Whether `action`'s prop is out of `by`'s reach now: for the arm, in the human's hand;
        for the human, where the arm is going."""
        prop = self.team.props[action]
        if prop is None:
            return False
        return prop == (self.human_held() if by == ROBOT else self.prop_of(ROBOT))

    def suggestion(self) -> tuple[int, bool] | None:
        """The predictor's suggested action now, and whether it is a correction."""
        if self._suggestion is None:
            if self._policy is not None:
                last = self._last
                off = last is not None and last[0] == HUMAN and last[1] != self._planned
                self._suggestion = (int(self._policy[self.state]), off)
            else:
                s = self.session.suggestion(self._words)
                self._suggestion = (s.action, s.off_plan)
        return self._suggestion

    def reading(self) -> tuple[int | None, str | None]:
        """What perception would read: the state and the prop in the human's hand."""
        return self.state, self.human_held()

    def frame(self):
        return None

    def frame_shape(self):
        return None

    def arm_started(self) -> float | None:
        act = self.doing[ROBOT]
        return None if act is None else act.started

    def render(self) -> np.ndarray:
        """The model's state diagram with the current state ringed (RGB, uint8)."""
        from testbed.viewer.intent_diagram import draw

        task = self.team.symbolic
        policy = self.team.plan
        nxt = [int(task.successor[s, policy[s]]) if s in policy else None for s in range(task.n_states)]
        return draw([st.number for st in task.states], task.depths().tolist(), nxt, self.state)

    # ------------------------------------------------------------------ acting

    def duration(self, action: int) -> float:
        """How long this occurrence of the human's `action` takes: the k-th draw for the action
        (the same draws, the human alone or beside an arm)."""
        k = self._occurrences[action]
        self._occurrences[action] += 1
        options = self.team.durations.human[action]
        return options[int(self._draws[action, k % DRAWS] * len(options))]

    def start(self, by: str, action: int) -> bool:
        """`by` starts `action`; False if it is not possible now (the actor busy, the
        precondition, the prop in the other's hand)."""
        if self.doing[by] is not None or self.successor[self.state, action] < 0 or self.blocked(by, action):
            return False
        d, t = self.team.durations, self.time
        if by == ROBOT:
            act = Activity(by, action, t, t + d.arm_effect, t + d.arm_total, t + d.arm_grasp)
            human = self.doing[HUMAN]
            if human is not None and not human.landed and self.team.props[human.action] == self.team.props[action]:
                if human.grasp_at <= act.grasp_at:  # the hand has it first: the arm goes home empty
                    act.failed, act.effect_at = True, t + d.arm_aborted
                    act.ends = act.effect_at
                else:
                    human.failed = True  # the arm has it first: the hand closes on nothing
        else:
            seconds = self.duration(action)
            act = Activity(by, action, t, t + seconds, t + seconds, t + d.grasp_fraction[action] * seconds)
        self.doing[by] = act
        return True

    def next_event(self) -> float:
        """When the next effect lands or the next actor is free (inf: nothing under way)."""
        t = np.inf
        for act in self.doing.values():
            if act is not None:
                t = min(t, act.ends if act.landed else act.effect_at)
        return t

    def advance(self, seconds: float) -> bool:
        """Run until an effect lands or an actor is free, at most `seconds`; True if one did."""
        until = self.time + seconds
        t = self.next_event()
        if t > until:
            self.time = until
            return False
        self.time = t
        for by in (HUMAN, ROBOT):  # the human's first where both fall together
            act = self.doing[by]
            if act is None:
                continue
            if not act.landed and act.effect_at <= t:
                act.landed = True
                self._land(act)
            if act.ends <= t:
                self.doing[by] = None
        return True

    def _land(self, act: Activity) -> None:
        nxt = int(self.successor[self.state, act.action])
        if nxt < 0 or act.failed:
            self.lost += 1
            return
        self.steps.append((act.by, act.action))
        if act.action != self.stop:
            self.counted[act.by] += 1
        if self._policy is not None:
            self._planned, self._last = int(self._policy[self.state]), (act.by, act.action)
        else:
            self.session.observe(nxt, act.action, self.time, act.by)
        self.state = self.true_state = nxt
        self._suggestion = None
        if self.suggestions and act.by == HUMAN and act.action != self.stop and self.suggestion()[1]:
            self.corrections += 1
        if act.action == self.stop:
            self.ended = True
