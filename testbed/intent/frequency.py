"""The paper's baseline: the frequency-based reward (section 4.1, after ref. [18]).

"The frequency-based method is a local approach which weights R^a_ss' of the Bellman equation
by the times of the demonstration": R(s, a, s') = n(s, a, s') / N, the number of times the
trials showed the transition, per trial (dividing by N changes no policy). Its policy is the
optimal one of eq. 2 under that reward, by value iteration on the estimated MDP.

Being local, it rewards whatever was done often, wherever: an action repeated in place (a
second spoonful at state 8, a self-loop) is worth its count at every step it is repeated,
and a state from which the frequently counted steps are near (state 5, two steps from the
stop) is worth more than one from which the steps that fewer trials took begin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from testbed.intent.episodes import TransitionCounts
from testbed.intent.mdp import MDP, Solution, reward_from_transitions, value_iteration


@dataclass(frozen=True, eq=False)
class FrequencyResult:
    """The count reward R(s, a, s') (A matrices S x S), its r[s, a], and eq. 2's solution."""

    reward: tuple[sp.csr_array, ...]
    expected_reward: np.ndarray
    solution: Solution

    @property
    def policy(self) -> np.ndarray:
        return self.solution.policy


def frequency_reward(counts: TransitionCounts) -> tuple[sp.csr_array, ...]:
    """R(s, a, s') = n(s, a, s') / N, N the number of trials."""
    n = max(counts.n_episodes, 1)
    return tuple(sp.csr_array(c.astype(float) / n) for c in counts.counts)


def frequency_policy(mdp: MDP, counts: TransitionCounts, prefer=None) -> FrequencyResult:
    """The frequency baseline's policy on `mdp` (the MDP estimated from the same counts).

    Ties (only where rewards are equal, e.g. states no trial reached) take `prefer[s]` if it is
    among the best, else the lowest action index (`mdp.greedy_policy`).
    """
    reward = frequency_reward(counts)
    r = reward_from_transitions(mdp, reward)
    return FrequencyResult(reward, r, value_iteration(mdp, r, prefer=prefer))
