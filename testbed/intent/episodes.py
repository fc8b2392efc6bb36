"""Demonstration episodes and what the model counts from them (the IRL paper, section 3.2).

An episode is a plain list of (state, action, next_state) index triples: what perception saw
during one demonstrated trial. The symbolic demonstrator (`demonstrator.py`) makes them now;
the simulator + perception pipeline will make them later, and everything here takes them as
plain data.

From episodes:
- `count_transitions`: n(s, a, s'), the counts of observed transitions ("we implement each task
  100 times, represent each task by states S, and analyze the transitions among them");
- `estimate_mdp`: P(s, a, s') = n(s, a, s') / n(s, a), with the task model's nominal effect
  where (s, a) was never observed;
- `demonstrated_policy`: each state's demonstrated action a* (the rows of P_a* in eq. 3-4);
- `should_update`: the gate, the IRL update runs only past a number of trials.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from testbed.errors import BadInput, Problem
from testbed.intent.constants import DEMONSTRATION_THRESHOLD, MIN_SUPPORT_FRACTION
from testbed.intent.mdp import MDP


class Step(NamedTuple):
    """One observed transition: the state perception read, the action, the state after it."""

    state: int
    action: int
    next_state: int


Episode = Sequence[Step]
"""One demonstrated trial; any sequence of (state, action, next_state) triples will do."""

RULES = ("last", "mode")


def check_episodes(episodes: Iterable[Sequence], n_states: int, n_actions: int,
                   source: str = "episodes") -> list[list[Step]]:
    """The episodes as lists of `Step`, or BadInput naming the first bad steps."""
    out: list[list[Step]] = []
    problems: list[Problem] = []
    for e, episode in enumerate(episodes):
        steps: list[Step] = []
        for t, step in enumerate(episode):
            try:
                s, a, s2 = (int(x) for x in step)
                if any(float(x) != int(x) for x in step):
                    raise ValueError
            except (TypeError, ValueError):
                problems.append(Problem(f"[{e}][{t}]", "a (state, action, next_state) triple of integers", repr(step)))
                continue
            if not (0 <= s < n_states and 0 <= s2 < n_states):
                problems.append(Problem(f"[{e}][{t}]", f"state indices in 0..{n_states - 1}", repr(step)))
            elif not 0 <= a < n_actions:
                problems.append(Problem(f"[{e}][{t}]", f"an action index in 0..{n_actions - 1}", repr(step)))
            else:
                steps.append(Step(s, a, s2))
        out.append(steps)
    if problems:
        raise BadInput(source, problems[:12])
    return out


@dataclass(frozen=True, eq=False)
class TransitionCounts:
    """n(s, a, s'): per action an S x S count matrix, from `n_episodes` trials.

    `rejected` counts the steps left out of every count: an action not available in the
    recorded state, or (when counted against a task model) a next state the model says the
    action cannot produce. Both are what a state misread by perception looks like.
    """

    counts: tuple[sp.csr_array, ...]
    n_episodes: int
    rejected: int

    @property
    def n_states(self) -> int:
        return self.counts[0].shape[0]

    @property
    def n_actions(self) -> int:
        return len(self.counts)

    def of_pairs(self) -> np.ndarray:
        """n(s, a) = sum_s' n(s, a, s'), as an S x A array."""
        return np.stack([np.asarray(c.sum(axis=1)).ravel() for c in self.counts], axis=1)

    def count(self, s: int, a: int, s2: int) -> float:
        return float(self.counts[a][s, s2])


def _keeper(available: np.ndarray | None, model: MDP | None):
    """A test of one step: is it possible (under `available` and `model`)?"""
    if model is not None:
        avail = model.available
        mats = [m.tocsr() for m in model.transitions]
        return lambda s, a, s2: bool(avail[s, a]) and mats[a][s, s2] > 0
    if available is not None:
        return lambda s, a, s2: bool(available[s, a])
    return lambda s, a, s2: True


def count_transitions(episodes: Iterable[Sequence], n_states: int, n_actions: int,
                      available: np.ndarray | None = None, model: MDP | None = None,
                      source: str = "episodes") -> TransitionCounts:
    """Count every observed (s, a, s') over the episodes.

    Steps whose action is not `available` (S x A) in the recorded state are dropped; with a
    task `model` (its nominal MDP), so are steps to a next state the model gives probability
    0 (the model's availability is used then). Without either, every step counts.
    """
    checked = check_episodes(episodes, n_states, n_actions, source)
    keep = _keeper(available, model)
    rows: list[list[int]] = [[] for _ in range(n_actions)]
    cols: list[list[int]] = [[] for _ in range(n_actions)]
    rejected = 0
    for episode in checked:
        for s, a, s2 in episode:
            if not keep(s, a, s2):
                rejected += 1
                continue
            rows[a].append(s)
            cols[a].append(s2)
    counts = tuple(
        sp.csr_array((np.ones(len(rows[a])), (np.array(rows[a], dtype=int), np.array(cols[a], dtype=int))),
                     shape=(n_states, n_states))
        for a in range(n_actions)
    )
    for c in counts:
        c.sum_duplicates()
    return TransitionCounts(counts, len(checked), rejected)


def estimate_mdp(prior: MDP, counts: TransitionCounts, prior_weight: float = 0.0) -> MDP:
    """P(s, a, s') = (n(s, a, s') + w P0(s, a, s')) / (n(s, a) + w) for available (s, a).

    P0 is the task model's nominal transition (`prior`), w = `prior_weight` pseudo-counts
    (default 0: pure counts). An available pair that was never observed takes P0's row. The
    availability mask and gamma are the prior's.
    """
    if counts.n_states != prior.n_states or counts.n_actions != prior.n_actions:
        raise ValueError("counts and prior MDP differ in shape")
    mats = []
    n_sa = counts.of_pairs()
    for a in range(prior.n_actions):
        observed = counts.counts[a].tocsr().astype(float)
        p0 = prior.transitions[a]
        n = n_sa[:, a]
        denom = n + prior_weight
        has = denom > 0
        inv = np.where(has, 1.0 / np.where(has, denom, 1.0), 0.0)
        est = sp.diags_array(inv) @ (observed + prior_weight * p0)
        # never observed (and no pseudo-counts): the nominal effect
        fallback = sp.diags_array((~has).astype(float)) @ p0
        mats.append(sp.csr_array(est + fallback))
    return MDP.build(mats, prior.gamma, prior.available, prior.states, prior.actions, source=prior.source)


@dataclass(frozen=True, eq=False)
class DemonstratedPolicy:
    """Each state's demonstrated action a*, as read from the episodes.

    `actions[s]` is -1 where the state was not demonstrated (seen in fewer than
    `min_support` trials). `votes[s, a]` counts the trials whose vote at s went to a
    (see `demonstrated_policy` for the rule), `support[s]` the trials that visited s.
    """

    actions: np.ndarray
    votes: np.ndarray
    support: np.ndarray
    rule: str
    min_support: int

    @property
    def demonstrated(self) -> np.ndarray:
        return self.actions >= 0

    def complete(self, fallback) -> np.ndarray:
        """a* where demonstrated, `fallback` (the task's default policy) elsewhere."""
        fallback = np.asarray(fallback, dtype=int)
        return np.where(self.actions >= 0, self.actions, fallback)


def demonstrated_policy(episodes: Iterable[Sequence], n_states: int, n_actions: int,
                        available: np.ndarray | None = None, rule: str = "last",
                        min_support: int | None = None, model: MDP | None = None,
                        source: str = "episodes") -> DemonstratedPolicy:
    """a*(s), the majority over trials of the action the human took at s.

    rule "last" (default): each trial votes, at each state it visited, for the action of its
    LAST step from that state, i.e. the action with which the human finally left the state
    (or ended the trial there). A repeated action that left the state unchanged (a second
    spoonful at state 8) and a detour that came back (grasping the pot at state 3 and
    putting it back) are superseded by the action that followed them.
    rule "mode": every step votes (the raw most frequent action per state).
    Ties: more votes, then more steps of that action at s, then the lowest action index.
    Steps that are impossible under `available` / `model` (as in `count_transitions`) do
    not vote.
    States seen in fewer than `min_support` trials (default: MIN_SUPPORT_FRACTION of the
    trials, at least 1) are not demonstrated (-1).
    """
    if rule not in RULES:
        raise BadInput(source, Problem("rule", f"one of {', '.join(RULES)}", rule))
    checked = check_episodes(episodes, n_states, n_actions, source)
    keep = _keeper(available, model)
    votes = np.zeros((n_states, n_actions), dtype=int)
    steps = np.zeros((n_states, n_actions), dtype=int)
    support = np.zeros(n_states, dtype=int)
    for episode in checked:
        last: dict[int, int] = {}
        for s, a, s2 in episode:
            if not keep(s, a, s2):
                continue
            steps[s, a] += 1
            if rule == "mode":
                votes[s, a] += 1
            last[s] = a
        for s, a in last.items():
            support[s] += 1
            if rule == "last":
                votes[s, a] += 1
    if min_support is None:
        min_support = max(1, math.ceil(MIN_SUPPORT_FRACTION * len(checked)))
    actions = np.full(n_states, -1, dtype=int)
    for s in range(n_states):
        if support[s] < min_support or votes[s].sum() == 0:
            continue
        # lexicographic: votes, then steps, then lowest index
        key = votes[s] * (steps.max() + 1) + steps[s]
        actions[s] = int(np.argmax(key))
    return DemonstratedPolicy(actions, votes, support, rule, int(min_support))


def should_update(n_trials: int, threshold: int = DEMONSTRATION_THRESHOLD) -> bool:
    """The update gate: the IRL runs only when the demonstrated trials are more than `threshold`."""
    return int(n_trials) > int(threshold)
