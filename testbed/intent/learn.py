"""From demonstration episodes to the human-intention model's policy (section 3.2, Fig. 3).

    episodes (plain (state, action, next_state) lists, from the demonstrator or perception)
      -> n(s, a, s') counted, P(s, a, s') estimated          (episodes.py)
      -> a*(s) per demonstrated state, the default elsewhere  (episodes.py, symbolic.py)
      -> gate: more than DEMONSTRATION_THRESHOLD trials?      (episodes.should_update)
      -> the IRL reward of eq. 4 and its policy               (irl.py)
         or the frequency baseline's reward and policy        (frequency.py)

The gate: with too few trials the model keeps the task's default (pre-programmed) policy.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from testbed.errors import BadInput, Problem
from testbed.intent.constants import DEMONSTRATION_THRESHOLD, GAMMA, LAMBDA, R_MAX
from testbed.intent.episodes import (
    DemonstratedPolicy,
    TransitionCounts,
    count_transitions,
    demonstrated_policy,
    estimate_mdp,
    should_update,
)
from testbed.intent.frequency import FrequencyResult, frequency_policy
from testbed.intent.irl import IrlResult, fit

TASK_MODEL_METHOD = "highs-ipm"
from testbed.intent.mdp import MDP
from testbed.intent.symbolic import SymbolicTask

METHODS = ("irl", "frequency")


@dataclass(frozen=True, eq=False)
class IntentModel:
    """The learned model of one task: its policy, and how it was obtained.

    method: "irl" or "frequency" when the update ran, "default" when the gate kept the
    default policy. `irl` / `frequency` hold the method's full result.
    """

    task: SymbolicTask
    method: str
    policy: np.ndarray
    mdp: MDP
    counts: TransitionCounts
    demonstrated: DemonstratedPolicy
    input_policy: np.ndarray
    irl: IrlResult | None
    frequency: FrequencyResult | None
    updated: bool
    message: str

    def policy_names(self) -> list[str]:
        return self.task.action_names(self.policy)


def learn(task: SymbolicTask, episodes: Iterable[Sequence], method: str = "irl", *,
          gamma: float = GAMMA, l1_penalty: float = LAMBDA, r_max: float = R_MAX,
          threshold: int = DEMONSTRATION_THRESHOLD, rule: str = "last", formulation: str = "scalable",
          min_support: int | None = None, filter_misreads: bool = True) -> IntentModel:
    """Learn `task`'s policy from `episodes` by `method` ("irl" or "frequency").

    filter_misreads: count and vote only the steps the task model says are possible (an
    available action and a next state it can produce); the others are perception misreads
    (`counts.rejected`). With False, only unavailable actions are dropped and P keeps every
    misread transition (which can leave eq. 4 with no strict margin at all: see
    tests/test_intent_stacking.py).
    """
    if method not in METHODS:
        raise BadInput("learn", Problem("method", f"one of {', '.join(METHODS)}", method))
    episodes = list(episodes)
    prior = task.nominal_mdp(gamma)
    source = f"episodes of {task.name}"
    model = prior if filter_misreads else None
    counts = count_transitions(episodes, task.n_states, task.n_actions, task.available, model=model,
                               source=source)
    mdp = estimate_mdp(prior, counts)
    demo = demonstrated_policy(episodes, task.n_states, task.n_actions, task.available, rule=rule,
                               min_support=min_support, model=model, source=source)
    default = task.default_policy()
    input_policy = demo.complete(default)
    if not should_update(len(episodes), threshold):
        return IntentModel(task, "default", default, mdp, counts, demo, input_policy, None, None, False,
                           f"{len(episodes)} trial(s), not more than the threshold {threshold}: "
                           "the default policy is kept")
    if method == "irl":
        # HiGHS's interior point with crossover: a vertex of the optimal face, the reward the
        # task models were learned and compiled with (irl.py: other methods, same objective)
        result = fit(mdp, input_policy, l1_penalty=l1_penalty, r_max=r_max, formulation=formulation,
                     method=TASK_MODEL_METHOD, source=source)
        return IntentModel(task, "irl", result.policy, mdp, counts, demo, input_policy, result, None, True,
                           result.message)
    freq = frequency_policy(mdp, counts, prefer=input_policy)
    return IntentModel(task, "frequency", freq.policy, mdp, counts, demo, input_policy, None, freq, True,
                       "frequency-based reward, policy by value iteration")
