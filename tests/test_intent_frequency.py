"""The frequency-based baseline (section 4.1): count-weighted reward, policy by value iteration."""

from __future__ import annotations

import numpy as np
import pytest

from testbed.intent.episodes import (
    Step,
    count_transitions,
    demonstrated_policy,
    estimate_mdp,
)
from testbed.intent.frequency import frequency_policy, frequency_reward
from testbed.intent.irl import fit
from testbed.intent.mdp import MDP


def fork(gamma=0.5):
    """State 0 forks: 'left' -> 1, 'right' -> 2; states 1 and 2 'stop' (stay) or 'again' (stay)."""
    left = [[0, 1, 0], [0, 1, 0], [0, 0, 1]]
    right = [[0, 0, 1], [0, 1, 0], [0, 0, 1]]
    stay = np.eye(3)
    available = [[True, True, False, False], [False, False, True, True], [False, False, True, True]]
    return MDP.build([left, right, stay, stay], gamma, available, actions=["left", "right", "stop", "again"])


L, R, STOP, AGAIN = range(4)


def test_the_reward_is_the_count_per_trial():
    mdp = fork()
    episodes = [[Step(0, L, 1), Step(1, STOP, 1)]] * 6 + [[Step(0, R, 2), Step(2, STOP, 2)]] * 4
    counts = count_transitions(episodes, 3, 4, mdp.available)
    reward = frequency_reward(counts)
    assert reward[L][0, 1] == pytest.approx(0.6) and reward[R][0, 2] == pytest.approx(0.4)
    assert reward[STOP][1, 1] == pytest.approx(0.6)


def test_the_policy_follows_the_counts_by_value_iteration():
    mdp0 = fork()
    episodes = [[Step(0, L, 1), Step(1, STOP, 1)]] * 6 + [[Step(0, R, 2), Step(2, STOP, 2)]] * 4
    counts = count_transitions(episodes, 3, 4, mdp0.available)
    mdp = estimate_mdp(mdp0, counts)
    result = frequency_policy(mdp, counts)
    # by hand, gamma 0.5: V(1) = 0.6 / 0.5 = 1.2, V(2) = 0.8; Q(0, left) = 0.6 + 0.6, Q(0, right) = 0.4 + 0.4
    assert np.allclose(result.solution.values, [1.2, 1.2, 0.8])
    assert result.solution.q[0, L] == pytest.approx(1.2) and result.solution.q[0, R] == pytest.approx(0.8)
    assert list(result.policy[:1]) == [L] and result.policy[1] == STOP and result.policy[2] == STOP


def test_a_repeated_action_in_place_traps_the_count_reward_but_not_the_irl():
    """Section 4.1's state 8 in miniature: at state 1 the human repeats 'again' (a self-loop) a
    few times before stopping. Counted, the repeats outweigh the stop; the IRL takes the action
    that ended the stay (stop) as demonstrated and keeps it (both actions stay put, so no state
    reward separates them: a tie, given to the demonstrated action by the documented rule)."""
    mdp0 = fork()
    repeat = [Step(0, L, 1), Step(1, AGAIN, 1), Step(1, AGAIN, 1), Step(1, STOP, 1)]
    episodes = [repeat] * 6 + [[Step(0, L, 1), Step(1, STOP, 1)]] * 4
    counts = count_transitions(episodes, 3, 4, mdp0.available)
    mdp = estimate_mdp(mdp0, counts)
    assert frequency_policy(mdp, counts).policy[1] == AGAIN  # 12 repeats against 10 stops
    demo = demonstrated_policy(episodes, 3, 4, mdp.available)
    assert demo.actions[1] == STOP
    irl = fit(mdp, demo.complete([L, STOP, STOP]))
    assert irl.policy[1] == STOP and irl.demonstrated_is_optimal and 1 in irl.tied_states
