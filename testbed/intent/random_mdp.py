"""Seeded random sparse MDPs with a planted demonstrated policy, for tests and benchmarks.

`random_sparse_mdp`: each available (s, a) moves to `successors` distinct states drawn
uniformly, with Dirichlet(1) probabilities; each action is available with probability
`p_available` (every state keeps at least one). `planted_policy`: the optimal policy
(value iteration, ties to the lowest index) under a reward drawn uniformly in [-1, 1]^S,
so some reward makes it optimal and the IRL has something to recover. Same seed, same MDP.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from testbed.intent.constants import GAMMA
from testbed.intent.mdp import MDP, reward_from_states, value_iteration


def random_sparse_mdp(n_states: int, n_actions: int, successors: int = 4, gamma: float = GAMMA,
                      p_available: float = 1.0, seed: int = 0) -> MDP:
    rng = np.random.default_rng(seed)
    k = min(successors, n_states)
    available = rng.random((n_states, n_actions)) < p_available
    none = ~available.any(axis=1)
    available[none, rng.integers(n_actions, size=int(none.sum()))] = True
    mats = []
    for _ in range(n_actions):
        cols = np.argsort(rng.random((n_states, n_states)), axis=1)[:, :k] if n_states <= 2000 else \
            np.stack([rng.choice(n_states, k, replace=False) for _ in range(n_states)])
        weights = rng.dirichlet(np.ones(k), size=n_states)
        rows = np.repeat(np.arange(n_states), k)
        mats.append(sp.csr_array((weights.ravel(), (rows, cols.ravel())), shape=(n_states, n_states)))
    return MDP.build(mats, gamma, available, source=f"random MDP (seed {seed})")


def planted_policy(mdp: MDP, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(policy, reward): the optimal policy under a uniform random state reward."""
    rng = np.random.default_rng(seed)
    reward = rng.uniform(-1.0, 1.0, mdp.n_states)
    solution = value_iteration(mdp, reward_from_states(mdp, reward), tolerance=0.0)
    return solution.policy, reward
