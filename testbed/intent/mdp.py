"""The human-intention MDP {S, A, P, R, gamma} (the IRL paper, section 3.2) and its Bellman
equations: policy evaluation (eq. 1) and value iteration (eq. 2).

Transitions are one S x S matrix per action (`scipy.sparse`, rows P(s, a, .)). Actions have
preconditions: `available[s, a]` says whether action a is possible in state s, and every
policy, greedy choice and Q value respects it (an unavailable action has Q = -inf; its
transition row is stored as zeros). Rewards are given to the Bellman functions as expected
immediate rewards r[s, a] = sum_s' P(s, a, s') R(s, a, s'); `reward_from_states` (Ng &
Russell's R(s), used by the IRL) and `reward_from_transitions` (R(s, a, s'), used by the
frequency baseline) make them.

Ties between Q values are broken one documented way (`greedy_policy`): among the actions
within the tie tolerance of the best, prefer the given action (the demonstrated one), then
the lowest action index.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from testbed.errors import BadInput, Problem
from testbed.intent.constants import STOCHASTIC_TOLERANCE, TIE_TOLERANCE

_MAX_PROBLEMS = 12


@dataclass(frozen=True)
class State:
    """One MDP state: `number` as the paper numbers it (Table 3's "State 4"), and a name."""

    number: int
    name: str


@dataclass(frozen=True)
class Action:
    """One MDP action, by its name in the paper ("grasp cup", "place blue")."""

    name: str


def action_index(actions, name: str, where: str = "") -> int:
    """The index of the action called `name` (KeyError naming `where` if none)."""
    for i, a in enumerate(actions):
        if a.name == name:
            return i
    raise KeyError(f"{where + ': ' if where else ''}no action {name!r}")


def state_index(states, key: int | str, where: str = "") -> int:
    """The index of a state from its paper number (int) or its name (str)."""
    for i, s in enumerate(states):
        if (isinstance(key, str) and s.name == key) or (not isinstance(key, str) and s.number == key):
            return i
    raise KeyError(f"{where + ': ' if where else ''}no state {key!r}")


@dataclass(frozen=True, eq=False)
class MDP:
    """A finite MDP with action preconditions.

    `transitions[a]` is P_a (S x S, CSR); `available` is an S x A boolean mask; `gamma` in
    [0, 1). Construct with `MDP.build`, which accepts dense or sparse arrays, zeroes the rows
    of unavailable actions and validates: every state has an available action, every row of
    an available action is a probability distribution. Bad input raises `BadInput(source, ...)`.
    """

    states: tuple[State, ...]
    actions: tuple[Action, ...]
    transitions: tuple[sp.csr_array, ...]
    available: np.ndarray
    gamma: float
    source: str = field(default="MDP", compare=False)

    def __post_init__(self) -> None:
        problems = _validate(self.transitions, self.available, self.gamma, self.states, self.actions)
        if problems:
            raise BadInput(self.source, problems)
        self.available.setflags(write=False)

    # --- construction -------------------------------------------------------------------
    @classmethod
    def build(
        cls,
        transitions,
        gamma: float,
        available=None,
        states: Sequence[State] | Sequence[str] | None = None,
        actions: Sequence[Action] | Sequence[str] | None = None,
        source: str = "MDP",
    ) -> MDP:
        """An MDP from an A x S x S array (or a list of A sparse/dense S x S matrices).

        `available` is S x A (default: every action everywhere). States default to numbers
        1..S, actions to "a0", "a1", ...; plain strings are accepted as names.
        """
        try:
            mats = [sp.csr_array(np.asarray(m, dtype=float) if not sp.issparse(m) else m, dtype=float)
                    for m in transitions]
        except (TypeError, ValueError) as err:
            raise BadInput(source, Problem("transitions", "A matrices of S x S numbers", str(err))) from None
        if not mats:
            raise BadInput(source, Problem("transitions", "at least one action's S x S matrix", "none"))
        n_states = mats[0].shape[0]
        if any(m.ndim != 2 or m.shape != (n_states, n_states) for m in mats):
            shapes = sorted({tuple(m.shape) for m in mats})
            raise BadInput(source, Problem("transitions", "A square matrices of one size S x S", f"shapes {shapes}"))
        n_actions = len(mats)
        if available is None:
            mask = np.ones((n_states, n_actions), dtype=bool)
        else:
            mask = np.asarray(available)
            if mask.shape != (n_states, n_actions):
                raise BadInput(source, Problem("available", f"an S x A = {n_states} x {n_actions} boolean mask",
                                               f"shape {mask.shape}"))
            if mask.dtype != bool:
                if not np.isin(mask, (0, 1)).all():
                    raise BadInput(source, Problem("available", "booleans (or 0/1)", "other values"))
                mask = mask.astype(bool)
            mask = mask.copy()
        # rows of unavailable actions are stored as zeros
        mats = [_zero_rows(m, ~mask[:, a]) for a, m in enumerate(mats)]
        st = _states(states, n_states, source)
        ac = _actions(actions, n_actions, source)
        return cls(st, ac, tuple(mats), mask, float(gamma), source)

    # --- shape and names ------------------------------------------------------------------
    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def n_actions(self) -> int:
        return len(self.actions)

    def action_index(self, name: str) -> int:
        return action_index(self.actions, name)

    def state_index(self, key: int | str) -> int:
        """The index of a state given its paper number (int) or its name (str)."""
        return state_index(self.states, key)

    # --- derived matrices -----------------------------------------------------------------
    def check_policy(self, policy, field_name: str = "policy", source: str | None = None) -> np.ndarray:
        """`policy` as an int array of S available actions, or BadInput naming the field."""
        source = source or self.source
        try:
            arr = np.asarray(policy)
        except (TypeError, ValueError):
            raise BadInput(source, Problem(field_name, f"{self.n_states} action indices", "not an array")) from None
        if arr.shape != (self.n_states,):
            raise BadInput(source, Problem(field_name, f"one action index per state ({self.n_states})",
                                           f"shape {arr.shape}"))
        if arr.dtype.kind not in "iu" and not (arr.dtype.kind == "f" and np.all(arr == np.round(arr))):
            raise BadInput(source, Problem(field_name, "integer action indices", str(arr.dtype)))
        arr = arr.astype(int)
        problems = []
        for s, a in enumerate(arr):
            if not 0 <= a < self.n_actions:
                problems.append(Problem(f"{field_name}[{s}]", f"an action index in 0..{self.n_actions - 1}", str(a)))
            elif not self.available[s, a]:
                problems.append(Problem(f"{field_name}[{s}]", f"an action available in state {s}", f"{a} (unavailable)"))
        if problems:
            raise BadInput(source, _cap(problems))
        return arr

    def policy_matrix(self, policy: np.ndarray) -> sp.csr_array:
        """P_pi: row s is P(s, pi(s), .), each state's row from its own action."""
        policy = np.asarray(policy)
        out = None
        for a in range(self.n_actions):
            select = sp.diags_array((policy == a).astype(float))
            part = select @ self.transitions[a]
            out = part if out is None else out + part
        return sp.csr_array(out)


def _zero_rows(m: sp.csr_array, rows: np.ndarray) -> sp.csr_array:
    if not rows.any():
        return m
    keep = sp.diags_array((~rows).astype(float))
    out = sp.csr_array(keep @ m)
    out.eliminate_zeros()
    return out


def _states(states, n: int, source: str) -> tuple[State, ...]:
    if states is None:
        return tuple(State(i + 1, f"state {i + 1}") for i in range(n))
    out = tuple(s if isinstance(s, State) else State(i + 1, str(s)) for i, s in enumerate(states))
    if len(out) != n:
        raise BadInput(source, Problem("states", f"{n} states (one per row of P)", str(len(out))))
    return out


def _actions(actions, n: int, source: str) -> tuple[Action, ...]:
    if actions is None:
        return tuple(Action(f"a{i}") for i in range(n))
    out = tuple(a if isinstance(a, Action) else Action(str(a)) for a in actions)
    if len(out) != n:
        raise BadInput(source, Problem("actions", f"{n} actions (one per transition matrix)", str(len(out))))
    return out


def _cap(problems: list[Problem]) -> list[Problem]:
    if len(problems) <= _MAX_PROBLEMS:
        return problems
    rest = len(problems) - _MAX_PROBLEMS
    return problems[:_MAX_PROBLEMS] + [Problem("...", f"{rest} more problem(s) of the same kind")]


def _validate(transitions, available, gamma, states, actions) -> list[Problem]:
    problems: list[Problem] = []
    if not isinstance(gamma, float) or not np.isfinite(gamma) or not 0.0 <= gamma < 1.0:
        problems.append(Problem("gamma", "a discount in [0, 1)", repr(gamma)))
    n_actions = len(transitions)
    if n_actions == 0:
        return problems + [Problem("transitions", "at least one action", "none")]
    n_states = transitions[0].shape[0]
    if len(states) != n_states:
        problems.append(Problem("states", f"{n_states} states", str(len(states))))
    if len(actions) != n_actions:
        problems.append(Problem("actions", f"{n_actions} actions", str(len(actions))))
    if not isinstance(available, np.ndarray) or available.shape != (n_states, n_actions) or available.dtype != bool:
        return problems + [Problem("available", f"an S x A = {n_states} x {n_actions} boolean mask", "other")]
    for s in np.nonzero(~available.any(axis=1))[0]:
        problems.append(Problem(f"available[{s}]", "at least one available action in every state", "none"))
    for a, m in enumerate(transitions):
        if not sp.issparse(m) or m.shape != (n_states, n_states):
            problems.append(Problem(f"transitions[{a}]", f"an S x S = {n_states} x {n_states} matrix", "other"))
            continue
        data = m.data
        if not np.all(np.isfinite(data)):
            problems.append(Problem(f"transitions[{a}]", "finite probabilities", "NaN or infinity"))
            continue
        sums = np.asarray(m.sum(axis=1)).ravel()
        mins = np.minimum(np.asarray(m.min(axis=1).toarray()).ravel(), 0.0)
        for s in range(n_states):
            if available[s, a]:
                if mins[s] < -STOCHASTIC_TOLERANCE or abs(sums[s] - 1.0) > STOCHASTIC_TOLERANCE:
                    problems.append(Problem(
                        f"transitions[{a}][{s}]",
                        "a stochastic row (entries >= 0, summing to 1) for an available action",
                        f"sum {sums[s]:.6g}, min {mins[s]:.6g}",
                    ))
            elif m.indptr[s + 1] > m.indptr[s] and np.any(m.data[m.indptr[s]:m.indptr[s + 1]] != 0):
                problems.append(Problem(f"transitions[{a}][{s}]", "zeros for an unavailable action", "non-zero"))
    return _cap(problems)


# --------------------------------------------------------------------------------------------
# Rewards as expected immediate reward r[s, a]
# --------------------------------------------------------------------------------------------
def reward_from_states(mdp: MDP, reward) -> np.ndarray:
    """r[s, a] = R(s) for Ng & Russell's state reward (received in s, whatever the action)."""
    r = np.asarray(reward, dtype=float)
    if r.shape != (mdp.n_states,):
        raise ValueError(f"a state reward needs {mdp.n_states} values, got shape {r.shape}")
    return np.repeat(r[:, None], mdp.n_actions, axis=1)


def reward_from_transitions(mdp: MDP, reward: Sequence) -> np.ndarray:
    """r[s, a] = sum_s' P(s, a, s') R(s, a, s') for a reward per transition (A matrices S x S)."""
    if len(reward) != mdp.n_actions:
        raise ValueError(f"a transition reward needs {mdp.n_actions} matrices, got {len(reward)}")
    out = np.zeros((mdp.n_states, mdp.n_actions))
    for a, (p, r) in enumerate(zip(mdp.transitions, reward)):
        out[:, a] = np.asarray(sp.csr_array(p).multiply(sp.csr_array(r)).sum(axis=1)).ravel()
    return out


# --------------------------------------------------------------------------------------------
# Bellman equations
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Solution:
    """What value iteration returns: V*, Q* (S x A, -inf where unavailable), the greedy policy."""

    values: np.ndarray
    q: np.ndarray
    policy: np.ndarray
    iterations: int
    tolerance: float


def q_values(mdp: MDP, r: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Q(s, a) = r[s, a] + gamma sum_s' P(s, a, s') V(s'); -inf for unavailable actions."""
    q = np.empty((mdp.n_states, mdp.n_actions))
    for a, p in enumerate(mdp.transitions):
        q[:, a] = r[:, a] + mdp.gamma * (p @ values)
    q[~mdp.available] = -np.inf
    return q


DENSE_SOLVE_MAX = 1000
"""Up to this many states eq. 1's system I - gamma P_pi is solved dense (LAPACK: about 5 ms
at 400 states, 60 ms at 1000), which also spares scipy.sparse.linalg's 70 ms import in a
one-shot command (`testbed irl fit`); above it, by a sparse LU (SuperLU)."""


class PolicySystem:
    """Eq. 1's matrix I - gamma P_pi, factored once: `solve(b)` is (I - gamma P_pi)^-1 b and
    `solve_transposed(b)` is (I - gamma P_pi)^-T b (dense inverse up to DENSE_SOLVE_MAX
    states, sparse LU above)."""

    def __init__(self, p_pi, gamma: float) -> None:
        n = p_pi.shape[0]
        if n <= DENSE_SOLVE_MAX:
            self._inverse = np.linalg.inv(np.eye(n) - gamma * sp.csr_array(p_pi).toarray())
            self._lu = None
        else:
            from scipy.sparse.linalg import splu

            self._inverse = None
            self._lu = splu(sp.csc_array(sp.eye_array(n) - gamma * p_pi))

    def solve(self, b: np.ndarray) -> np.ndarray:
        return self._inverse @ b if self._lu is None else self._lu.solve(b)

    def solve_transposed(self, b: np.ndarray) -> np.ndarray:
        return self._inverse.T @ b if self._lu is None else self._lu.solve(b, trans="T")


def evaluate_policy(mdp: MDP, policy, r: np.ndarray) -> np.ndarray:
    """Eq. 1 for a deterministic policy: V = (I - gamma P_pi)^-1 r_pi, by a direct solve
    (dense LAPACK up to DENSE_SOLVE_MAX states, sparse SuperLU above)."""
    policy = np.asarray(policy, dtype=int)
    r_pi = np.asarray(r, dtype=float)[np.arange(mdp.n_states), policy]
    if mdp.gamma == 0.0:
        return r_pi.copy()
    p_pi = mdp.policy_matrix(policy)
    if mdp.n_states <= DENSE_SOLVE_MAX:
        system = np.eye(mdp.n_states) - mdp.gamma * p_pi.toarray()
        return np.linalg.solve(system, r_pi)
    from scipy.sparse.linalg import spsolve

    system = sp.csc_array(sp.eye_array(mdp.n_states) - mdp.gamma * p_pi)
    return np.asarray(spsolve(system, r_pi), dtype=float).reshape(mdp.n_states)


def tie_tolerance(mdp: MDP, r: np.ndarray) -> float:
    """Q values closer than this are a tie: TIE_TOLERANCE x (largest |r|) / (1 - gamma)."""
    finite = np.asarray(r)[mdp.available]
    scale = float(np.max(np.abs(finite))) if finite.size else 0.0
    return TIE_TOLERANCE * scale / (1.0 - mdp.gamma)


def greedy_policy(mdp: MDP, q: np.ndarray, prefer=None, tolerance: float = 0.0) -> np.ndarray:
    """argmax_a Q(s, a) over available actions, ties broken one documented way.

    The tied set is every available action within `tolerance` of the best. From it, take
    `prefer[s]` (e.g. the demonstrated action) if it is there, else the lowest action index.
    """
    best = np.max(q, axis=1, keepdims=True)
    tied = (q >= best - tolerance) & mdp.available
    policy = np.argmax(tied, axis=1)  # lowest index among the tied
    if prefer is not None:
        prefer = np.asarray(prefer, dtype=int)
        ok = (prefer >= 0) & (prefer < mdp.n_actions)
        rows = np.nonzero(ok)[0]
        keep = tied[rows, prefer[rows]]
        policy[rows[keep]] = prefer[rows[keep]]
    return policy


def value_iteration(mdp: MDP, r: np.ndarray, prefer=None, tolerance: float | None = None,
                    max_iterations: int = 100_000) -> Solution:
    """Eq. 2: V*(s) = max_a sum_s' P(s, a, s') [R + gamma V*(s')], over available actions.

    Value iteration to a sup-norm step of 1e-12 x scale, then exact policy-iteration steps
    (sparse solves of eq. 1) so that V* and Q* are exact to round-off and ties are real ties.
    The returned policy is `greedy_policy(Q*, prefer, tolerance)`.
    """
    r = np.asarray(r, dtype=float)
    tol = tie_tolerance(mdp, r) if tolerance is None else float(tolerance)
    scale = max(float(np.max(np.abs(r[mdp.available]))) if mdp.available.any() else 0.0, 1e-300)
    values = np.zeros(mdp.n_states)
    iterations = 0
    stop = 1e-12 * scale
    for iterations in range(1, max_iterations + 1):
        q = q_values(mdp, r, values)
        new = np.max(q, axis=1)
        step = float(np.max(np.abs(new - values)))
        values = new
        if step <= stop:
            break
    # policy-iteration polish: exact evaluation, switch only on a real improvement
    policy = greedy_policy(mdp, q_values(mdp, r, values), prefer, tol)
    for _ in range(100):
        values = evaluate_policy(mdp, policy, r)
        q = q_values(mdp, r, values)
        current = q[np.arange(mdp.n_states), policy]
        improve = np.max(q, axis=1) > current + tol
        if not improve.any():
            break
        better = greedy_policy(mdp, q, prefer, tol)
        policy = np.where(improve, better, policy)
    q = q_values(mdp, r, values)
    return Solution(values, q, greedy_policy(mdp, q, prefer, tol), iterations, tol)


def optimality_gaps(mdp: MDP, policy, r: np.ndarray) -> np.ndarray:
    """max_a Q*(s, a) - Q*(s, policy(s)) per state (>= 0; 0 where the policy is optimal)."""
    policy = np.asarray(policy, dtype=int)
    solution = value_iteration(mdp, r)
    q = solution.q
    return np.max(q, axis=1) - q[np.arange(mdp.n_states), policy]


def is_optimal(mdp: MDP, policy, r: np.ndarray, tolerance: float | None = None) -> bool:
    """Whether `policy` attains max_a Q*(s, a) in every state (within the tie tolerance)."""
    tol = tie_tolerance(mdp, np.asarray(r, dtype=float)) if tolerance is None else tolerance
    return bool(np.all(optimality_gaps(mdp, policy, r) <= tol))
