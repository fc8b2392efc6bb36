"""A dual certificate that R = 0 solves eq. 4, found without solving the LP.

Write eq. 4 (the IRL paper; Ng & Russell 2000, section 3) with D = (P_a* - P_a)(I - gamma P_a*)^-1,
one row per competing pair (s, a), and E the pair-to-state selector:

    max_{t, R}  1't - lambda ||R||_1   s.t.  E t <= D R,  t >= 0,  |R| <= R_max.

Its Lagrange dual, with one multiplier y_i >= 0 per pair, is

    min_y  R_max sum_j (|D'y|_j - lambda)_+   s.t.  y >= 0,  E'y >= 1

(the supremum over t >= 0 is finite only where E'y >= 1; over the box it is R_max times
the positive parts). So any y >= 0 whose pairs sum to at least 1 per competing state and
with ||D'y||_inf <= lambda bounds the fit's optimum by 0, which R = 0 attains: R = 0 is
optimal, and the only optimum when ||D'y||_inf < lambda. The same y bounds the critical
lambda, max_{||R||_1 <= 1} 1't (irl.critical_lambda), whose dual is min ||D'y||_inf over
the same set: lambda_c <= ||D'y||_inf.

`dual_bound` looks for such a y by exponentiated gradient on the product of per-state
simplices, minimising a soft maximum of |D'y| (D is never formed: D'y is one solve with
(I - gamma P_a*)', D g one with (I - gamma P_a*), both through mdp.PolicySystem). It is a screen, not a solver: it proves
degeneracy when lambda is clearly above lambda_c (then the fit needs no LP, only the
critical lambda's), and when it cannot, the LP decides as before. Deterministic: no draws.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from testbed.intent.mdp import PolicySystem

MAX_ITERATIONS = 60
"""Exponentiated-gradient steps at most (a 400-state MDP with 40 successors per pair proves
lambda = 0.65 > lambda_c = 0.31 in 12; each step is two solves of eq. 1's system)."""

STALL_ITERATIONS = 12
"""Stop when the bound has not dropped by STALL_FRACTION within this many steps."""

STALL_FRACTION = 0.01

SMOOTHING = 0.02
"""Temperature of the soft maximum, as a fraction of the current ||D'y||_inf."""

SAFETY = 1e-9
"""A bound proves R = 0 the unique optimum only when below lambda by this relative margin."""


@dataclass(frozen=True)
class DualBound:
    """The best dual point found: `bound` = ||D'y||_inf >= the critical lambda."""

    bound: float
    iterations: int

    def proves_zero_reward(self, l1_penalty: float) -> bool:
        """R = 0 is eq. 4's unique optimum at this lambda (lambda_c <= bound < lambda)."""
        return self.bound < l1_penalty * (1.0 - SAFETY)


def dual_bound(pairs, gamma: float, target: float | None = None) -> DualBound:
    """Search for y (see the module docstring); stop early once the bound is below `target`.

    `pairs` is irl.CompetingPairs (advantage rows P_a*(s) - P_a(s), their states' positions).
    """
    m, k = len(pairs.states), len(pairs.competing)
    if m == 0:
        return DualBound(0.0, 0)
    system = PolicySystem(pairs.p_star, gamma)
    adv_t = sp.csr_array(pairs.advantage.T)
    pos = pairs.position
    counts = np.bincount(pos, minlength=k).astype(float)
    y = 1.0 / counts[pos]  # uniform over each state's competitors: E'y = 1

    def image(y_):  # D'y = (I - gamma P_a*)^-T A'y
        return system.solve_transposed(adv_t @ y_)

    x = image(y)
    value = float(np.max(np.abs(x)))
    best, best_at, iterations = value, 0, 0
    for iterations in range(1, MAX_ITERATIONS + 1):
        if target is not None and best < target * (1.0 - SAFETY):
            break
        if iterations - best_at > STALL_ITERATIONS:
            break
        tau = max(SMOOTHING * value, 1e-300)
        weights = np.exp((np.abs(x) - value) / tau)
        direction = np.sign(x) * (weights / weights.sum())   # gradient of the soft max in x
        grad = pairs.advantage @ system.solve(direction)      # ... in y: D g
        scale = float(np.max(np.abs(grad)))
        if not np.isfinite(scale) or scale == 0.0:
            break
        log_y = np.log(np.maximum(y, 1e-300)) - (2.0 / scale) * grad
        top = np.full(k, -np.inf)
        np.maximum.at(top, pos, log_y)
        e = np.exp(log_y - top[pos])
        y = e / np.bincount(pos, e, minlength=k)[pos]
        x = image(y)
        value = float(np.max(np.abs(x)))
        if value < best * (1.0 - STALL_FRACTION):
            best_at = iterations
        best = min(best, value)
    return DualBound(best, iterations)
