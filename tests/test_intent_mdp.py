"""The MDP of section 3.2: validation, eq. 1-2, availability, ties, estimation by counting."""

from __future__ import annotations

import numpy as np
import pytest
from irl_paper import coffee_task

from testbed.errors import BadInput
from testbed.intent.constants import DEMONSTRATION_THRESHOLD
from testbed.intent.episodes import (
    Step,
    count_transitions,
    demonstrated_policy,
    estimate_mdp,
    should_update,
)
from testbed.intent.mdp import (
    MDP,
    evaluate_policy,
    greedy_policy,
    is_optimal,
    q_values,
    reward_from_states,
    value_iteration,
)
from testbed.intent.random_mdp import planted_policy, random_sparse_mdp


def chain(gamma=0.5):
    """3 states; action 0 'right' (0->1->2->2), action 1 'stay'; 'stay' impossible in state 1."""
    right = [[0, 1, 0], [0, 0, 1], [0, 0, 1]]
    stay = np.eye(3)
    available = [[True, True], [True, False], [True, True]]
    return MDP.build([right, stay], gamma, available, actions=["right", "stay"])


# --- validation ---------------------------------------------------------------------------
def test_non_stochastic_row_is_bad_input_naming_the_row():
    with pytest.raises(BadInput) as err:
        MDP.build([[[0.5, 0.4], [0, 1]]], 0.5, source="m.json")
    assert "m.json" in err.value.message and "transitions[0][0]" in err.value.message
    assert "stochastic" in err.value.message


def test_negative_probability_is_bad_input():
    with pytest.raises(BadInput, match=r"transitions\[0\]\[1\]"):
        MDP.build([[[1, 0], [1.5, -0.5]]], 0.5)


def test_wrong_shapes_are_bad_input():
    with pytest.raises(BadInput, match="square"):
        MDP.build([np.eye(2), np.eye(3)], 0.5)
    with pytest.raises(BadInput, match="available"):
        MDP.build([np.eye(2)], 0.5, available=[[True, True]])
    with pytest.raises(BadInput, match="gamma"):
        MDP.build([np.eye(2)], 1.0)


def test_a_state_without_an_available_action_is_bad_input():
    with pytest.raises(BadInput, match=r"available\[1\]"):
        MDP.build([np.eye(2)], 0.5, available=[[True], [False]])


def test_rows_of_unavailable_actions_are_ignored_and_stored_as_zeros():
    m = chain()
    assert m.transitions[1][[1]].toarray().sum() == 0.0
    assert not m.available[1, 1]


def test_policy_must_use_available_actions():
    m = chain()
    with pytest.raises(BadInput, match=r"policy\[1\]"):
        m.check_policy([0, 1, 0])
    with pytest.raises(BadInput, match="one action index per state"):
        m.check_policy([0, 0])


# --- eq. 1 and eq. 2 ------------------------------------------------------------------------
def test_policy_evaluation_solves_eq_1():
    m = chain(0.5)
    r = reward_from_states(m, [0.0, 0.0, 1.0])
    v = evaluate_policy(m, [0, 0, 0], r)
    # V(2) = 1 / (1 - 0.5) = 2, V(1) = 0 + 0.5 * 2, V(0) = 0.5 * 1
    assert np.allclose(v, [0.5, 1.0, 2.0])


def test_value_iteration_matches_policy_evaluation_of_its_policy_on_random_mdps():
    for seed in range(3):
        m = random_sparse_mdp(30, 4, p_available=0.7, seed=seed)
        r = np.random.default_rng(seed).uniform(-1, 1, (30, 4))
        sol = value_iteration(m, r)
        assert np.allclose(sol.values, evaluate_policy(m, sol.policy, r), atol=1e-10)
        # eq. 2: V* = max_a Q*, and no available action is better than the policy's
        assert np.allclose(sol.values, np.max(q_values(m, r, sol.values), axis=1))
        assert all(m.available[s, a] for s, a in enumerate(sol.policy))
        assert is_optimal(m, sol.policy, r)


def test_policies_respect_availability_even_when_an_impossible_action_would_pay():
    m = chain()
    r = np.array([[0.0, 0.0], [0.0, 100.0], [0.0, 0.0]])  # 'stay' pays in state 1, but is impossible there
    sol = value_iteration(m, r)
    assert sol.policy[1] == 0
    assert np.isneginf(sol.q[1, 1])


def test_ties_prefer_the_given_action_then_the_lowest_index():
    m = MDP.build([np.eye(2)] * 3, 0.5)  # three actions that all do nothing
    q = np.zeros((2, 3))
    assert list(greedy_policy(m, q)) == [0, 0]
    assert list(greedy_policy(m, q, prefer=[2, 1])) == [2, 1]
    q[0, 1] = 1.0
    assert list(greedy_policy(m, q, prefer=[2, 1])) == [1, 1]


# --- counting, estimation, demonstrated policy, gate ----------------------------------------
def test_transition_probabilities_are_estimated_by_counting():
    task = coffee_task(3)
    prior = task.nominal_mdp()
    gp, pp, pw = (task.action_index(a) for a in ("grasp pot", "place pot", "pour water"))
    # state 4 (index 3): 3 times place pot -> 3, once pour water -> 5; once misread pour -> 6
    episodes = [[Step(3, pp, 2)]] * 3 + [[Step(3, pw, 4)], [Step(3, pw, 5)], [Step(2, gp, 3)]]
    counts = count_transitions(episodes, task.n_states, task.n_actions, task.available)
    assert counts.count(3, pp, 2) == 3 and counts.n_episodes == 6
    est = estimate_mdp(prior, counts)
    assert est.transitions[pw][3, 4] == pytest.approx(0.5) and est.transitions[pw][3, 5] == pytest.approx(0.5)
    # never observed but possible: the task model's nominal effect
    gs = task.action_index("grasp spoon")
    assert est.transitions[gs][8, 7] == 1.0
    # counted against the model, the impossible 4 -pour-> 6 is a misread and is left out
    filtered = count_transitions(episodes, task.n_states, task.n_actions, model=prior)
    assert filtered.rejected == 1 and filtered.count(3, pw, 5) == 0


def test_unavailable_steps_are_rejected_from_the_counts():
    task = coffee_task(3)
    stop = task.action_index("stop")
    counts = count_transitions([[Step(1, stop, 1)]], task.n_states, task.n_actions, task.available)
    assert counts.rejected == 1 and counts.of_pairs().sum() == 0


def test_bad_episodes_are_bad_input():
    with pytest.raises(BadInput, match=r"\[0\]\[1\]"):
        count_transitions([[(0, 0, 1), (0, 99, 1)]], 3, 2)
    with pytest.raises(BadInput, match="triple"):
        count_transitions([[(0, 1)]], 3, 2)


def test_demonstrated_action_is_the_one_that_left_the_state():
    task = coffee_task(3)
    su, ps = task.action_index("spoon up coffee"), task.action_index("place spoon")
    # at state 8 (index 7): two trials spoon twice more, then place the spoon; one just places it
    repeat = [Step(7, su, 7), Step(7, su, 7), Step(7, ps, 8)]
    episodes = [repeat, repeat, [Step(7, ps, 8)]]
    last = demonstrated_policy(episodes, task.n_states, task.n_actions, task.available)
    mode = demonstrated_policy(episodes, task.n_states, task.n_actions, task.available, rule="mode")
    assert last.actions[7] == ps and list(last.votes[7, [su, ps]]) == [0, 3]
    assert mode.actions[7] == su  # 4 spoonfuls to 3 placings
    assert last.actions[0] == -1 and last.complete(task.default_policy())[0] == task.action_index("grasp cup")


def test_the_update_gate_opens_past_the_threshold():
    assert not should_update(DEMONSTRATION_THRESHOLD)
    assert should_update(DEMONSTRATION_THRESHOLD + 1)


def test_planted_policies_are_seeded():
    a = random_sparse_mdp(20, 3, seed=4)
    b = random_sparse_mdp(20, 3, seed=4)
    assert all((x != y).nnz == 0 for x, y in zip(a.transitions, b.transitions))
    assert np.array_equal(planted_policy(a, 1)[0], planted_policy(b, 1)[0])


def test_the_intent_package_imports_neither_pybullet_nor_viser():
    import json
    import subprocess
    import sys

    code = ("import json, sys, pkgutil, importlib, testbed.intent as p\n"
            "names = [m.name for m in pkgutil.iter_modules(p.__path__)]\n"
            "[importlib.import_module('testbed.intent.' + name) for name in names]\n"
            "print(json.dumps([names, sorted(m for m in ('pybullet', 'viser') if m in sys.modules)]))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    imported, loaded = json.loads(out.stdout.strip().splitlines()[-1])
    assert {"mdp", "irl", "episodes", "state_tracker", "suggest", "task_model"} <= set(imported), imported
    assert loaded == []
