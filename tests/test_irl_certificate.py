"""The dual certificate that R = 0 solves eq. 4 (irl_certificate.py), the critical lambda's
solvers, and the dense and sparse solves of eq. 1: each checked against the LP itself."""

from __future__ import annotations

import numpy as np
import pytest

from testbed.intent import irl
from testbed.intent import mdp as mdp_module
from testbed.intent.irl_certificate import dual_bound
from testbed.intent.mdp import PolicySystem, evaluate_policy, reward_from_states
from testbed.intent.random_mdp import planted_policy, random_sparse_mdp


def dense_mdp(n=120, successors=12, seed=0, p_available=1.0):
    """A random MDP dense enough that the paper's lambda is above its critical lambda."""
    mdp = random_sparse_mdp(n, 5, successors=successors, gamma=0.5, p_available=p_available, seed=seed)
    policy, _ = planted_policy(mdp, seed=seed + 1)
    return mdp, policy


@pytest.mark.parametrize("seed", (0, 1, 2))
@pytest.mark.parametrize("successors,p_available", [(3, 0.75), (12, 1.0)])
def test_the_bound_never_falls_below_the_critical_lambda(seed, successors, p_available):
    # weak duality: any dual point bounds the critical lambda's LP from above
    mdp, policy = dense_mdp(60, successors, seed, p_available)
    pairs = irl.competing_pairs(mdp, policy)
    lam_c = irl.critical_lambda(mdp, policy)
    bound = dual_bound(pairs, mdp.gamma)  # no target: it searches as long as it improves
    assert bound.bound >= lam_c * (1 - 1e-9) - 1e-12, (bound, lam_c)
    assert bound.bound < 10 * max(lam_c, 1e-3)  # and it is a useful bound, not a huge one
    assert dual_bound(pairs, mdp.gamma) == bound  # deterministic


def test_a_proven_degenerate_fit_solves_no_fit_lp_and_agrees_with_the_lp():
    mdp, policy = dense_mdp()
    lam_c = irl.critical_lambda(mdp, policy)
    lam = 3 * lam_c  # the search gets within 1.2 to 2x of lambda_c on such MDPs
    result = irl.fit(mdp, policy, l1_penalty=lam)
    assert result.solver.startswith("none: a dual certificate")
    assert result.degenerate and np.all(result.reward == 0.0)
    assert result.critical_lambda == pytest.approx(lam_c, rel=1e-9)
    # the LP itself, solved anyway, says the same: R = 0 is the optimum
    lp = irl.solve_scalable(mdp, policy, lam)
    assert np.max(np.abs(lp.reward)) < 1e-7 and abs(lp.objective) < 1e-7
    solved = irl.analyse(mdp, policy, lp, lam, 1.0)
    assert solved.degenerate and solved.message == result.message
    assert np.array_equal(solved.policy, result.policy) and solved.tied_states == result.tied_states


def test_below_the_critical_lambda_the_lp_decides():
    mdp, policy = dense_mdp()
    lam_c = irl.critical_lambda(mdp, policy)
    result = irl.fit(mdp, policy, l1_penalty=0.8 * lam_c)
    assert result.solver == irl.DEFAULT_METHOD and not result.degenerate
    assert result.demonstrated_is_optimal and result.critical_lambda is None


def test_a_known_critical_lambda_replaces_both_lps():
    mdp, policy = dense_mdp(seed=3)
    lam_c = irl.critical_lambda(mdp, policy)
    above = irl.fit(mdp, policy, l1_penalty=1.01 * lam_c, known_critical_lambda=lam_c)
    assert above.solver.startswith("none: lambda above the critical lambda")
    assert above.degenerate and above.critical_lambda == lam_c
    below = irl.fit(mdp, policy, l1_penalty=0.99 * lam_c, known_critical_lambda=lam_c)
    assert below.solver == irl.DEFAULT_METHOD and not below.degenerate
    sweep = irl.lambda_sweep(mdp, policy, [0.5 * lam_c, 2 * lam_c])
    assert [p.degenerate for p in sweep.points] == [False, True]


@pytest.mark.parametrize("seed", (0, 1))
def test_every_critical_lambda_solver_gives_the_same_value(seed):
    mdp, policy = dense_mdp(40, 6, seed)
    values = {m: irl.critical_lambda(mdp, policy, method=m) for m in ("piqp", "clarabel", "highs-ipm", "highs")}
    assert max(values.values()) - min(values.values()) < 1e-8 * max(1.0, max(values.values())), values


def test_piqp_fits_reach_the_clarabel_optimum():
    mdp = random_sparse_mdp(30, 4, successors=3, gamma=0.5, p_available=0.75, seed=4)
    policy, _ = planted_policy(mdp, seed=104)
    ours, theirs = irl.fit(mdp, policy, method="piqp"), irl.fit(mdp, policy)
    assert ours.solver == "piqp" and not ours.degenerate and ours.demonstrated_is_optimal
    assert ours.objective == pytest.approx(theirs.objective, abs=1e-7)


def test_dense_and_sparse_solves_of_eq_1_agree(monkeypatch):
    mdp, policy = dense_mdp(50, 5)
    r = reward_from_states(mdp, np.random.default_rng(0).uniform(-1, 1, mdp.n_states))
    b = np.random.default_rng(1).normal(size=mdp.n_states)
    dense_values = evaluate_policy(mdp, policy, r)
    dense = PolicySystem(mdp.policy_matrix(policy), mdp.gamma)
    monkeypatch.setattr(mdp_module, "DENSE_SOLVE_MAX", 0)
    sparse_values = evaluate_policy(mdp, policy, r)
    sparse = PolicySystem(mdp.policy_matrix(policy), mdp.gamma)
    assert dense._lu is None and sparse._lu is not None  # both paths were taken
    assert np.allclose(dense_values, sparse_values, atol=1e-12)
    assert np.allclose(dense.solve(b), sparse.solve(b), atol=1e-12)
    assert np.allclose(dense.solve_transposed(b), sparse.solve_transposed(b), atol=1e-12)
    system = np.eye(mdp.n_states) - mdp.gamma * mdp.policy_matrix(policy).toarray()
    assert np.allclose(system @ dense.solve(b), b, atol=1e-12)
    assert np.allclose(system.T @ dense.solve_transposed(b), b, atol=1e-12)
