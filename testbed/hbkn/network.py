"""The hierarchical behaviour knowledge network (HBKN), Definition 1, and its eq. 2 utilities.

An HBKN holds, for one perceived object, the eight behaviour nodes of Fig. 2 in their three
classes, a reward R(B) and a utility U(B) per node, and a transition frequency TF(B, B') per
directional edge. Transition probabilities are derived, never stored:

    TP(B, B') = TF(B, B') / sum over B'' of TF(B, B'')      (Section IV.2; 0 for a node with no edge out)

The learning algorithms (Algorithms 1-5) live in `reading.py`; persistence (one JSON file per
participant and object) in `store.py`. This module knows nothing of either.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from testbed.errors import BadInput, Problem
from testbed.hbkn.constants import (
    BEHAVIOURS,
    CLASS_OF,
    ETA,
    INITIAL_EDGES,
    INITIAL_TRANSITION_FREQUENCY,
)

N = len(BEHAVIOURS)
INDEX = {b: i for i, b in enumerate(BEHAVIOURS)}

FILE_FORMAT = "testbed.hbkn"
FILE_VERSION = 1
UTILITY_CONSISTENCY = 1e-6
"""A stored utility must match the eq. 2 fixed point of the stored rewards and frequencies
to this much; more is a corrupt or hand-edited file."""


def index_of(behaviour: str) -> int:
    """Row/column of a behaviour node; `KeyError` for a name outside the behaviour set."""
    return INDEX[behaviour]


def transition_probability(tf: np.ndarray) -> np.ndarray:
    """TP from TF: each row divided by its sum; a row with no edge out stays all zero."""
    totals = tf.sum(axis=1, keepdims=True).astype(float)
    return np.divide(tf, totals, out=np.zeros(tf.shape, dtype=float), where=totals > 0)


def bellman_utilities(reward: np.ndarray, tp: np.ndarray, eta: float = ETA) -> np.ndarray:
    """eq. 2 for every node at once: the U with U(B) = R(B) + eta * sum_B' TP(B, B') U(B').

    Algorithm 2's last line writes eq. 2 as one assignment over all nodes. Read literally as a
    single synchronous sweep it cannot give Table 1: for 1(a) P1 (Pu, HI(Pu)) one sweep leaves
    U(WB) = 0.9 * 2/3 * 1 = 0.60 (the utility Pu had before HI), where the table has 3.00 =
    0.9 * 2/3 * 5. Passive reinforcement learning by adaptive dynamic programming (the paper's
    own description) evaluates the Bellman equations exactly, so we solve the linear system
    (I - eta * TP) U = R. It has a unique solution: every row of eta * TP sums to at most
    eta < 1. On the acyclic networks of Table 1 this equals sweeping from Class 3 down; every row
    of 1(a) and 1(b) confirms it to two decimals.
    """
    system = np.eye(len(reward)) - eta * tp
    return np.linalg.solve(system, reward)


@dataclass
class HBKN:
    """One object's HBKN (Definition 1): utilities U, rewards R, transition frequencies TF.

    Arrays are indexed in `BEHAVIOURS` order (Table 1's): `transition_frequency[i, j]` is
    TF(BEHAVIOURS[i], BEHAVIOURS[j]). Use `HBKN.initial()` for Fig. 2(b)'s initial network
    (U = R = 0, TF = 1 on its nine edges and 0 elsewhere).
    """

    transition_frequency: np.ndarray = field(default_factory=lambda: np.zeros((N, N), dtype=np.int64))
    reward: np.ndarray = field(default_factory=lambda: np.zeros(N))
    utility: np.ndarray = field(default_factory=lambda: np.zeros(N))

    @classmethod
    def initial(cls) -> HBKN:
        net = cls()
        for a, b in INITIAL_EDGES:
            net.transition_frequency[INDEX[a], INDEX[b]] = INITIAL_TRANSITION_FREQUENCY
        return net

    def copy(self) -> HBKN:
        return HBKN(self.transition_frequency.copy(), self.reward.copy(), self.utility.copy())

    # --- reading ---------------------------------------------------------------------------
    @property
    def transition_probability(self) -> np.ndarray:
        """TP matrix derived from TF (Section IV.2)."""
        return transition_probability(self.transition_frequency)

    def tf(self, a: str, b: str) -> int:
        return int(self.transition_frequency[INDEX[a], INDEX[b]])

    def tp(self, a: str, b: str) -> float:
        total = self.transition_frequency[INDEX[a]].sum()
        return float(self.transition_frequency[INDEX[a], INDEX[b]] / total) if total else 0.0

    def u(self, behaviour: str) -> float:
        return float(self.utility[INDEX[behaviour]])

    def r(self, behaviour: str) -> float:
        return float(self.reward[INDEX[behaviour]])

    def successors(self, behaviour: str) -> tuple[str, ...]:
        """Nodes B' with TP(behaviour, B') != 0, in Table 1's order."""
        row = self.transition_frequency[INDEX[behaviour]]
        return tuple(BEHAVIOURS[j] for j in np.flatnonzero(row))

    def utilities(self) -> dict[str, float]:
        return {b: float(self.utility[i]) for i, b in enumerate(BEHAVIOURS)}

    def edges(self) -> dict[str, dict[str, float]]:
        """`{from: {to: TP}}` for every edge with a non-zero transition probability."""
        tp = self.transition_probability
        out: dict[str, dict[str, float]] = {}
        for i, a in enumerate(BEHAVIOURS):
            row = {BEHAVIOURS[j]: float(tp[i, j]) for j in np.flatnonzero(tp[i])}
            if row:
                out[a] = row
        return out

    # --- learning primitives (used by Algorithms 1 and 2) ---------------------------------
    def increment(self, a: str, b: str) -> None:
        """TF(a, b)++ (creates the edge if it was absent)."""
        self.transition_frequency[INDEX[a], INDEX[b]] += 1

    def set_reward(self, behaviour: str, value: float) -> None:
        self.reward[INDEX[behaviour]] = value

    def update_utilities(self, eta: float = ETA) -> None:
        """eq. 2 over all nodes (see `bellman_utilities` for the reading)."""
        self.utility = bellman_utilities(self.reward, self.transition_probability, eta)

    # --- serialisation ---------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON form: names, not indices, so a file reads like Fig. 5 / Fig. 8."""
        tf = {
            a: {BEHAVIOURS[j]: int(self.transition_frequency[i, j]) for j in np.flatnonzero(self.transition_frequency[i])}
            for i, a in enumerate(BEHAVIOURS)
        }
        return {
            "behaviours": list(BEHAVIOURS),
            "reward": {b: float(self.reward[i]) for i, b in enumerate(BEHAVIOURS)},
            "utility": self.utilities(),
            "transition_frequency": {a: row for a, row in tf.items() if row},
        }

    @classmethod
    def from_dict(cls, data: Any, source: str) -> HBKN:
        """Validate and build; every fault is a `Problem` naming its field, all raised at once."""
        problems: list[Problem] = []
        if not isinstance(data, Mapping):
            raise BadInput(source, Problem("", "a JSON object holding an HBKN", type(data).__name__))
        behaviours = data.get("behaviours")
        if behaviours != list(BEHAVIOURS):
            problems.append(Problem("behaviours", f"the list {list(BEHAVIOURS)}", repr(behaviours)))
        reward = _node_values(data, "reward", problems)
        utility = _node_values(data, "utility", problems)
        tf = _frequencies(data, problems)
        if problems:
            raise BadInput(source, problems)
        net = cls(tf, reward, utility)
        expected = bellman_utilities(reward, net.transition_probability)
        for i, b in enumerate(BEHAVIOURS):
            if abs(expected[i] - utility[i]) > UTILITY_CONSISTENCY:
                problems.append(
                    Problem(f"utility.{b}", f"{expected[i]:.6g} (eq. 2 from the stored reward and transition_frequency)", f"{utility[i]:.6g}")
                )
        if problems:
            raise BadInput(source, problems)
        return net


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _node_values(data: Mapping, key: str, problems: list[Problem]) -> np.ndarray:
    out = np.zeros(N)
    values = data.get(key)
    if not isinstance(values, Mapping):
        problems.append(Problem(key, "an object {behaviour: number} over the eight behaviours", type(values).__name__))
        return out
    for name in values:
        if name not in INDEX:
            problems.append(Problem(f"{key}.{name}", f"a behaviour, one of {', '.join(BEHAVIOURS)}", repr(name)))
    for i, b in enumerate(BEHAVIOURS):
        if b not in values:
            problems.append(Problem(f"{key}.{b}", "a number (missing)"))
        elif not _is_number(values[b]) or not np.isfinite(values[b]):
            problems.append(Problem(f"{key}.{b}", "a finite number", repr(values[b])))
        else:
            out[i] = float(values[b])
    return out


def _frequencies(data: Mapping, problems: list[Problem]) -> np.ndarray:
    tf = np.zeros((N, N), dtype=np.int64)
    rows = data.get("transition_frequency")
    if not isinstance(rows, Mapping):
        problems.append(
            Problem("transition_frequency", "an object {from: {to: count}}", type(rows).__name__)
        )
        return tf
    for a, row in rows.items():
        where = f"transition_frequency.{a}"
        if a not in INDEX:
            problems.append(Problem(where, f"a behaviour, one of {', '.join(BEHAVIOURS)}", repr(a)))
            continue
        if not isinstance(row, Mapping):
            problems.append(Problem(where, "an object {to: count}", type(row).__name__))
            continue
        for b, count in row.items():
            if b not in INDEX:
                problems.append(Problem(f"{where}.{b}", f"a behaviour, one of {', '.join(BEHAVIOURS)}", repr(b)))
            elif not isinstance(count, int) or isinstance(count, bool) or count < 0:
                problems.append(Problem(f"{where}.{b}", "a non-negative integer count", repr(count)))
            else:
                tf[INDEX[a], INDEX[b]] = count
    return tf


def class_of(behaviour: str) -> int:
    return CLASS_OF[behaviour]
