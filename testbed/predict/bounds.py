"""The bounds a leaderboard is read between: `uniform` (knows only which actions are possible)
and `oracle` (knows the demonstrated plan).

- `uniform`: every action possible in the current state equally likely (the model's
  preconditions, nothing learned): the floor a predictor must clear.
- `oracle`: the demonstrated plan's action wherever the human is on the plan, and off it the
  shortest way back to the goal the model allows (the model's default policy): what a
  predictor that knew the plan, but not the human's imperfections, would say.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from testbed.predict.interface import Episode, PredictorTask, StatePredictor
from testbed.predict.policies import PolicyPredictor
from testbed.predict.task_view import symbolic_task


class UniformPredictor(StatePredictor):
    name = "uniform"

    def fit(self, task: PredictorTask, episodes: Sequence[Episode]) -> None:
        self.task = task
        self.reset()

    def predict(self) -> np.ndarray:
        possible = self.task.available(self.state).astype(float)
        return possible / possible.sum()


class OraclePredictor(PolicyPredictor):
    name = "oracle"

    def fit(self, task: PredictorTask, episodes: Sequence[Episode]) -> None:
        self.n_actions = task.n_actions
        self.policy = symbolic_task(task).default_policy()
        s = task.start
        for a in task.plan:  # the plan's own action wherever it passes
            self.policy[s] = a
            s = int(task.successor[s, a])
        self.learned_by = "oracle"
        self.reset()
