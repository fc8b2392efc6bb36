"""The IRL paper's two models behind the predictor interface: the LP-IRL policy and the frequency baseline.

Each is a policy over the model's states (section 3.2: the action of the learned policy in the
current state is the suggestion), so its prediction is that action with certainty. `fit`
learns it the way `testbed task compile` does (`intent.learn` with the model's settings:
gamma, lambda, the demonstrated-action rule, the update gate), from whatever episodes it is
given (the held-out folds of `testbed evaluate`); `from_compiled` takes the policy the task's
compiled file holds (the scene's one learning path, `intent.compiled`), so that Table 3,
Fig. 10 and every shipped scenario give what they gave.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from testbed.intent.compiled import LearnedPolicy
from testbed.intent.learn import learn
from testbed.predict.interface import (
    Episode,
    PredictorTask,
    StatePredictor,
    one_hot,
    transitions,
)
from testbed.predict.task_view import symbolic_task


class PolicyPredictor(StatePredictor):
    """A fixed policy's action in the current state, with probability 1."""

    name = "policy"
    method = "irl"

    def __init__(self) -> None:
        self.policy: np.ndarray | None = None
        self.n_actions = 0
        self.state: int | None = None
        self.learned_by = ""  # what gave the policy: irl, frequency, or default (too few trials)
        self.reward: np.ndarray | None = None

    def fit(self, task: PredictorTask, episodes: Sequence[Episode]) -> None:
        s = dict(task.settings)
        model = learn(symbolic_task(task), [transitions(e) for e in episodes], self.method,
                      **{k: s[k] for k in ("gamma", "l1_penalty", "threshold", "rule") if k in s})
        self.policy, self.n_actions, self.learned_by = np.asarray(model.policy, int), task.n_actions, model.method
        self.reward = model.irl.reward if model.irl is not None else None
        self.reset()

    @classmethod
    def from_compiled(cls, learned: LearnedPolicy) -> PolicyPredictor:
        """The predictor of a compiled model's policy, as the compiled file holds it."""
        out = cls()
        out.policy, out.n_actions = np.asarray(learned.policy, int), learned.task.n_actions
        out.learned_by, out.reward = learned.method, learned.reward
        return out

    def predict(self) -> np.ndarray:
        return one_hot(self.n_actions, int(self.policy[self.state]))

    def state_policy(self) -> np.ndarray:
        """The action this predictor suggests in every state (what the viewer's diagram draws)."""
        return self.policy


class IrlPredictor(PolicyPredictor):
    """Eq. 4's reward, learned by linear programming (Ng and Russell), and its greedy policy."""

    name = "irl"
    method = "irl"


class FrequencyPredictor(PolicyPredictor):
    """The paper's baseline: each state's most frequent demonstrated action (section 4.1)."""

    name = "frequency"
    method = "frequency"
