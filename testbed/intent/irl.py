"""Linear-programming inverse RL: Ng & Russell (2000), section 3; the IRL paper, eq. 3-4.

Given an MDP and the demonstrated policy pi (a*(s) per state), find a state reward R under
which pi is optimal, as the LP of eq. 4:

    max  sum_s  min_{a in A(s) - a*(s)}  (P_a*(s) - P_a(s)) (I - gamma P_a*)^-1 R   -  lambda ||R||_1
    s.t. (P_a*(s) - P_a(s)) (I - gamma P_a*)^-1 R >= 0   for every s and a in A(s) - a*(s)
         |R_s| <= R_max

P_a* is the matrix whose row s is P(s, a*(s), .), each state's row from its OWN demonstrated
action (the widely copied public code puts one action's whole matrix there instead, and then
the demonstrated policy is in general not optimal under the reward it returns;
tests/test_irl_lp.py shows it). A(s) is the set of actions AVAILABLE in s: only they compete,
in the constraints, in the margins and in the greedy policy. (Were impossible actions kept,
modelled as "nothing happens", each would tie with any demonstrated self-loop such as stop,
and those margins would be 0 whatever R is.) States with a single available action have no
competitor: no term, no constraint, margin reported as NaN.

Two formulations of the same LP, the same optimum (the optimal R need not be unique):
- "dense", the textbook one: the explicit inverse (I - gamma P_a*)^-1, the m x S matrix
  G = (P_a* - P_a)(I - gamma P_a*)^-1 over the m competing (s, a) pairs, variables R and one
  t_s per state (t_s <= G_sa R, t_s >= 0, which is G R >= 0), built and solved in cvxpy;
- "scalable": V = (I - gamma P_a*)^-1 R as a variable through the sparse equality
  (I - gamma P_a*) V = R+ - R-, with R = R+ - R-, 0 <= R+, R- <= R_max (so ||R||_1 =
  sum R+ + R- at the optimum for lambda > 0), t_s <= (P_a*(s) - P_a(s)) V sparse rows,
  t_s >= 0, and the implied bound |V| <= R_max / (1 - gamma); no dense inverse,
  O(nnz(P)) constraint entries. Solved by Clarabel called directly ("clarabel", the
  default: an interior point method, no modelling layer; 4x HiGHS's interior point on a
  400-state MDP with 40 successors per pair, README), by HiGHS through scipy.optimize.linprog
  ("highs-ipm": interior point + crossover, so a vertex of the optimal face; "highs-ds", dual
  simplex; "highs", HiGHS's choice) or through cvxpy + HiGHS ("cvxpy"). Where the optimal R
  is not unique the methods may return different optimal R, with the same objective; the
  task models (learn.py) use "highs-ipm", whose vertex is what their compiled files hold.

After the solve, everything reported is recomputed from R exactly: V by a sparse solve of
eq. 1, each state's margin min_a (P_a*(s) - P_a(s)) V, the objective, and the greedy policy
under R by value iteration (eq. 2). Ties: at the LP optimum the demonstrated action often
only ties (margin 0) in some states; they are listed (`tied_states`) and the greedy policy
breaks every tie toward the demonstrated action, then the lowest action index
(`mdp.greedy_policy`). The degenerate optimum R = 0 (lambda at or above the MDP's critical
lambda, where every action ties and the policy carries no information) is flagged with a
message, never returned silently; `critical_lambda` computes the threshold and
`lambda_sweep` runs the LP over a range of lambda, as Ng & Russell choose theirs. `fit`
computes the critical lambda only for a degenerate answer, and proves that answer without the
fit's LP where it can: from a known critical lambda, or from a dual certificate
(irl_certificate.py), so a degenerate fit costs one LP, not two.
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Sequence
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from testbed.errors import BadInput, Problem
from testbed.intent.constants import LAMBDA, R_MAX, TIE_TOLERANCE, ZERO_REWARD_TOLERANCE
from testbed.intent.irl_certificate import SAFETY, dual_bound
from testbed.intent.mdp import MDP, evaluate_policy, reward_from_states, value_iteration

FORMULATIONS = ("scalable", "dense")
METHODS = ("clarabel", "piqp", "highs-ipm", "highs-ds", "highs", "cvxpy")
DEFAULT_METHOD = "clarabel"
PIQP_MAX_STATES = 500
"""The critical lambda's LP (whatever solved the fit: its optimal value is unique) goes to
PIQP up to this many states and to Clarabel above. PIQP (a proximal interior point method,
bounds native, a KKT system of the variables and equalities only) is the faster on small
dense problems, Clarabel's supernodal factorisation on large sparse ones. bench_irl.py's
`critical_lambda` rows (fresh clone, 2 cores, best of 3 side by side; random MDPs with 5
actions, states x successors per pair): 400 x 40, PIQP 0.53 s, Clarabel 0.95 s; 600 x 4,
0.66 s and 0.60 s; 800 x 4, 1.72 s and 1.06 s; 1000 x 4, 3.22 s and 1.41 s."""
PIQP_TOLERANCE = 1e-10  # residuals and duality gap (checked: PIQP's default leaves a 6e-9 gap)
CLARABEL_TOLERANCE = 1e-10  # duality gap and feasibility (Clarabel's default 1e-8 leaves a 1e-9 lambda of 0)


# --------------------------------------------------------------------------------------------
# The competing (s, a) pairs: rows of P_a* - P_a over available a != a*(s)
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class CompetingPairs:
    """Row i is the pair (states[i], actions[i]); `advantage` row i is P_a*(s) - P_a(s).

    `competing` lists the states with at least one competitor; `position[i]` is the index
    of pair i's state in it (the t variable of that state).
    """

    states: np.ndarray
    actions: np.ndarray
    advantage: sp.csr_array
    competing: np.ndarray
    position: np.ndarray
    p_star: sp.csr_array

    @property
    def selector(self) -> sp.csr_array:
        """E (m x k): E[i, position[i]] = 1."""
        m, k = len(self.states), len(self.competing)
        return sp.csr_array((np.ones(m), (np.arange(m), self.position)), shape=(m, k))


def competing_pairs(mdp: MDP, policy: np.ndarray) -> CompetingPairs:
    p_star = mdp.policy_matrix(policy)
    blocks, st, ac = [], [], []
    for a in range(mdp.n_actions):
        rows = np.nonzero(mdp.available[:, a] & (policy != a))[0]
        if rows.size:
            blocks.append(p_star[rows] - mdp.transitions[a][rows])
            st.append(rows)
            ac.append(np.full(rows.size, a))
    if blocks:
        states = np.concatenate(st)
        actions = np.concatenate(ac)
        order = np.lexsort((actions, states))
        advantage = sp.csr_array(sp.vstack(blocks).tocsr()[order])
        states, actions = states[order], actions[order]
    else:
        states = actions = np.zeros(0, dtype=int)
        advantage = sp.csr_array((0, mdp.n_states))
    competing = np.unique(states)
    position = np.searchsorted(competing, states)
    return CompetingPairs(states, actions, advantage, competing, position, p_star)


# --------------------------------------------------------------------------------------------
# The two formulations
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LpSolution:
    """The LP's answer as the solver gave it (max form), and how long the solve took."""

    reward: np.ndarray
    objective: float
    formulation: str
    solver: str
    seconds: float


@contextmanager
def _quiet_c_stdout():
    """Send C-level stdout to /dev/null: highspy prints a banner there on its first use, which
    would break a verb's one-JSON-object output."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # a replaced stdout (pytest capture): leave it
        yield
        return
    sys.stdout.flush()
    saved = os.dup(fd)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), fd)
            yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)


def _fail(source: str, formulation: str, status: str) -> BadInput:
    return BadInput(source, Problem(
        "", f"an MDP and policy whose eq. 4 LP ({formulation}) the solver solves to optimality",
        f"solver status: {status}"))


def solve_dense(mdp: MDP, policy: np.ndarray, l1_penalty: float = LAMBDA, r_max: float = R_MAX,
                solver: str = "HIGHS", source: str = "IRL problem",
                pairs: CompetingPairs | None = None) -> LpSolution:
    """Eq. 4 as written: the explicit inverse and R as the only variable (plus t), in cvxpy."""
    import cvxpy as cp

    t0 = time.perf_counter()
    n = mdp.n_states
    pairs = pairs or competing_pairs(mdp, policy)
    k = len(pairs.competing)
    if k == 0:
        return LpSolution(np.zeros(n), 0.0, "dense", f"cvxpy/{solver}", time.perf_counter() - t0)
    inverse = np.linalg.inv(np.eye(n) - mdp.gamma * pairs.p_star.toarray())
    g = np.asarray(pairs.advantage @ inverse)
    r = cp.Variable(n)
    t = cp.Variable(k)
    constraints = [g @ r >= pairs.selector @ t, t >= 0, r <= r_max, r >= -r_max]
    problem = cp.Problem(cp.Maximize(cp.sum(t) - l1_penalty * cp.norm1(r)), constraints)
    try:
        with _quiet_c_stdout():
            problem.solve(solver=solver)
    except cp.error.SolverError as err:
        raise _fail(source, "dense", str(err)) from None
    if problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or r.value is None:
        raise _fail(source, "dense", str(problem.status))
    return LpSolution(np.asarray(r.value, dtype=float), float(problem.value), "dense",
                      f"cvxpy/{solver}", time.perf_counter() - t0)


def _scalable_matrices(mdp: MDP, pairs: CompetingPairs, l1_penalty: float, r_max: float,
                       v_bound: float | None = None):
    """c, A_ub, A_eq, bounds of the value-as-variable LP; x = [V, R+, R-, t] (minimised).

    |V| <= v_bound (default R_max / (1 - gamma)) is implied by |R| <= R_max (V = sum_t
    gamma^t P^t R), so it changes no optimum; stating it makes HiGHS's interior point
    method about a quarter faster at |S| = 1000.
    """
    n, k, m = mdp.n_states, len(pairs.competing), len(pairs.states)
    if v_bound is None:
        v_bound = r_max / (1.0 - mdp.gamma)
    eye = sp.eye_array(n, format="csr")
    a_ub = sp.hstack([-pairs.advantage, sp.csr_array((m, 2 * n)), pairs.selector], format="csc")
    a_eq = sp.hstack([eye - mdp.gamma * pairs.p_star, -eye, eye, sp.csr_array((n, k))], format="csc")
    c = np.concatenate([np.zeros(n), np.full(2 * n, l1_penalty), -np.ones(k)])
    lower = np.concatenate([np.full(n, -v_bound), np.zeros(2 * n + k)])
    upper = np.concatenate([np.full(n, v_bound), np.full(2 * n, r_max), np.full(k, np.inf)])
    return c, a_ub, a_eq, lower, upper


def solve_scalable(mdp: MDP, policy: np.ndarray, l1_penalty: float = LAMBDA, r_max: float = R_MAX,
                   method: str = DEFAULT_METHOD, source: str = "IRL problem",
                   pairs: CompetingPairs | None = None) -> LpSolution:
    """Eq. 4 with V as a variable: (I - gamma P_a*) V = R, sparse, no inverse. `pairs`:
    competing_pairs(mdp, policy) where the caller has them."""
    if method not in METHODS:
        raise BadInput(source, Problem("method", f"one of {', '.join(METHODS)}", method))
    t0 = time.perf_counter()
    n = mdp.n_states
    pairs = pairs or competing_pairs(mdp, policy)
    k = len(pairs.competing)
    if k == 0:
        return LpSolution(np.zeros(n), 0.0, "scalable", method, time.perf_counter() - t0)
    if method == "cvxpy":
        return _scalable_cvxpy(mdp, pairs, l1_penalty, r_max, source, t0)
    c, a_ub, a_eq, lower, upper = _scalable_matrices(mdp, pairs, l1_penalty, r_max)
    x, value = _solve_lp(c, a_ub, np.zeros(a_ub.shape[0]), a_eq, lower, upper, method, source, "scalable")
    reward = x[n:2 * n] - x[2 * n:3 * n]
    solver = method if method in ("clarabel", "piqp") else f"scipy/{method}"
    return LpSolution(reward, -value, "scalable", solver, time.perf_counter() - t0)


def _solve_lp(c, a_ub, b_ub, a_eq, lower, upper, method: str, source: str, formulation: str):
    """min c x s.t. a_ub x <= b_ub, a_eq x = 0, lower <= x <= upper: (x, min value).
    "clarabel": Clarabel's own API (a zero cone for the equalities, the non-negative cone for
    the rest, finite bounds as rows); "piqp": PIQP's sparse API (bounds native, the duality
    gap checked); otherwise scipy's linprog with that HiGHS method."""
    if method == "piqp":
        import piqp

        solver = piqp.SparseSolver()
        settings = solver.settings
        settings.verbose = False
        settings.eps_abs = settings.eps_rel = PIQP_TOLERANCE
        settings.check_duality_gap = True
        settings.eps_duality_gap_abs = settings.eps_duality_gap_rel = PIQP_TOLERANCE
        n = len(c)
        solver.setup(P=sp.csc_matrix((n, n)), c=np.asarray(c, float), A=sp.csc_matrix(a_eq),
                     b=np.zeros(a_eq.shape[0]), G=sp.csc_matrix(a_ub), h_l=np.full(a_ub.shape[0], -np.inf),
                     h_u=np.asarray(b_ub, float), x_l=np.asarray(lower, float), x_u=np.asarray(upper, float))
        status = solver.solve()
        if status != piqp.PIQP_SOLVED:
            raise _fail(source, formulation, f"PIQP: {status}")
        return np.asarray(solver.result.x, dtype=float), float(solver.result.info.primal_obj)
    if method == "clarabel":
        import clarabel

        n_eq, ident = a_eq.shape[0], sp.eye_array(len(c), format="csc")
        has_up, has_lo = np.isfinite(upper), np.isfinite(lower)
        g = sp.vstack([a_eq, a_ub, ident[has_up], -ident[has_lo]], format="csc")
        h = np.concatenate([np.zeros(n_eq), b_ub, upper[has_up], -lower[has_lo]])
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = CLARABEL_TOLERANCE
        cones = [clarabel.ZeroConeT(n_eq), clarabel.NonnegativeConeT(g.shape[0] - n_eq)]
        solution = clarabel.DefaultSolver(sp.csc_matrix((len(c), len(c))), np.asarray(c, float),
                                          sp.csc_matrix(g), h, cones, settings).solve()
        status = str(solution.status)
        if status not in ("Solved", "AlmostSolved"):
            raise _fail(source, formulation, f"Clarabel: {status}")
        return np.asarray(solution.x, dtype=float), float(solution.obj_val)
    from scipy.optimize import linprog

    res = linprog(c, A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=np.zeros(a_eq.shape[0]),
                  bounds=np.column_stack([lower, upper]), method=method)
    if res.status != 0 or res.x is None:
        raise _fail(source, formulation, res.message)
    return res.x, float(res.fun)


def _scalable_cvxpy(mdp, pairs, l1_penalty, r_max, source, t0) -> LpSolution:
    import cvxpy as cp

    n, k = mdp.n_states, len(pairs.competing)
    v, r, t = cp.Variable(n), cp.Variable(n), cp.Variable(k)
    system = sp.csr_array(sp.eye_array(n) - mdp.gamma * pairs.p_star)
    v_bound = r_max / (1.0 - mdp.gamma)  # implied, as in _scalable_matrices
    constraints = [system @ v == r, pairs.advantage @ v >= pairs.selector @ t, t >= 0,
                   r <= r_max, r >= -r_max, v <= v_bound, v >= -v_bound]
    problem = cp.Problem(cp.Maximize(cp.sum(t) - l1_penalty * cp.norm1(r)), constraints)
    try:
        with _quiet_c_stdout():
            problem.solve(solver="HIGHS")
    except cp.error.SolverError as err:
        raise _fail(source, "scalable", str(err)) from None
    if problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or r.value is None:
        raise _fail(source, "scalable", str(problem.status))
    return LpSolution(np.asarray(r.value, dtype=float), float(problem.value), "scalable",
                      "cvxpy/HIGHS", time.perf_counter() - t0)


def critical_lambda(mdp: MDP, policy, method: str | None = None, source: str = "IRL problem",
                    pairs: CompetingPairs | None = None) -> float:
    """The smallest lambda at which R = 0 is optimal: max sum_s t_s over ||R||_1 <= 1.

    Eq. 4's margin term is concave and positively homogeneous in R, so R = 0 is optimal iff
    lambda >= max_{||R||_1 = 1} sum_s min_a margin. 0 means no reward makes the demonstrated
    action strictly better anywhere. Only the optimal value matters here (it is unique), so
    every method gives the same number; "cvxpy" is solved as "highs". Default method: PIQP up
    to PIQP_MAX_STATES states, Clarabel above.
    """
    if method is None:
        method = "piqp" if mdp.n_states <= PIQP_MAX_STATES else "clarabel"
    policy = mdp.check_policy(policy, source=source)
    pairs = pairs or competing_pairs(mdp, policy)
    n, k = mdp.n_states, len(pairs.competing)
    if k == 0:
        return 0.0
    # ||R||_1 <= 1 bounds every |R_s| by 1, hence |V| by 1 / (1 - gamma)
    c, a_ub, a_eq, lower, upper = _scalable_matrices(mdp, pairs, 0.0, np.inf, v_bound=1.0 / (1.0 - mdp.gamma))
    norm_row = sp.csr_array(np.concatenate([np.zeros(n), np.ones(2 * n), np.zeros(k)])[None, :])
    a_ub = sp.vstack([a_ub, norm_row], format="csc")
    b_ub = np.concatenate([np.zeros(a_ub.shape[0] - 1), [1.0]])
    _, value = _solve_lp(c, a_ub, b_ub, a_eq, lower, upper, method if method != "cvxpy" else "highs",
                         source, "critical lambda")
    return max(0.0, -value)


# --------------------------------------------------------------------------------------------
# The result, recomputed from R
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class IrlResult:
    """Eq. 4's answer: the reward, the policy it makes optimal, and what to know about it.

    margins[s] = min over available a != a*(s) of (P_a*(s) - P_a(s)) V (NaN: no competitor);
    objective = sum of margins - lambda ||R||_1, recomputed from R (lp_objective: the
    solver's own value); tied_states: states whose margin is 0 (within the tie tolerance);
    policy: greedy under R, ties toward the demonstrated action, then the lowest index;
    demonstrated_is_optimal: a* attains max_a Q* everywhere (value iteration under R).
    """

    reward: np.ndarray
    values: np.ndarray
    policy: np.ndarray
    demonstrated: np.ndarray
    margins: np.ndarray
    objective: float
    lp_objective: float
    l1_penalty: float
    r_max: float
    gamma: float
    formulation: str
    solver: str
    seconds: float
    degenerate: bool
    critical_lambda: float | None
    tied_states: tuple[int, ...]
    demonstrated_is_optimal: bool
    message: str

    def to_dict(self, mdp: MDP | None = None) -> dict:
        """JSON-ready: lists of floats and ints, NaN margins as null; names if `mdp` is given."""
        doc = {
            "reward": [float(x) for x in self.reward],
            "policy": [int(a) for a in self.policy],
            "demonstrated": [int(a) for a in self.demonstrated],
            "margins": [None if math.isnan(x) else float(x) for x in self.margins],
            "values": [float(x) for x in self.values],
            "objective": float(self.objective),
            "lp_objective": float(self.lp_objective),
            "l1_penalty": float(self.l1_penalty),
            "r_max": float(self.r_max),
            "gamma": float(self.gamma),
            "formulation": self.formulation,
            "solver": self.solver,
            "seconds": float(self.seconds),
            "degenerate": bool(self.degenerate),
            "critical_lambda": None if self.critical_lambda is None else float(self.critical_lambda),
            "tied_states": [int(s) for s in self.tied_states],
            "tie_rule": "demonstrated action, then lowest action index",
            "demonstrated_is_optimal": bool(self.demonstrated_is_optimal),
            "message": self.message,
        }
        if mdp is not None:
            doc["policy_names"] = [mdp.actions[int(a)].name for a in self.policy]
        return doc


def margins_of(mdp: MDP, policy: np.ndarray, reward: np.ndarray, pairs: CompetingPairs | None = None):
    """(V, per-state margins): V = (I - gamma P_a*)^-1 R, margins = min_a (P_a* - P_a)(s) V."""
    pairs = pairs or competing_pairs(mdp, policy)
    values = evaluate_policy(mdp, policy, reward_from_states(mdp, reward))
    per_pair = pairs.advantage @ values
    margins = np.full(mdp.n_states, np.nan)
    if per_pair.size:
        mins = np.full(len(pairs.competing), np.inf)
        np.minimum.at(mins, pairs.position, per_pair)
        margins[pairs.competing] = mins
    return values, margins


def _check_parameters(l1_penalty, r_max, formulation, source) -> None:
    problems = []
    if not (isinstance(l1_penalty, (int, float)) and math.isfinite(l1_penalty) and l1_penalty >= 0):
        problems.append(Problem("l1_penalty", "a finite lambda >= 0", repr(l1_penalty)))
    if not (isinstance(r_max, (int, float)) and math.isfinite(r_max) and r_max > 0):
        problems.append(Problem("r_max", "a finite R_max > 0", repr(r_max)))
    if formulation not in FORMULATIONS:
        problems.append(Problem("formulation", f"one of {', '.join(FORMULATIONS)}", repr(formulation)))
    if problems:
        raise BadInput(source, problems)


def fit(mdp: MDP, policy, *, l1_penalty: float = LAMBDA, r_max: float = R_MAX,
        formulation: str = "scalable", method: str = DEFAULT_METHOD, source: str | None = None,
        known_critical_lambda: float | None = None) -> IrlResult:
    """Solve eq. 4 for the demonstrated `policy` (one action per state) and report on it.

    The scalable formulation first tries to prove R = 0 optimal without the LP: with the
    MDP's critical lambda when the caller knows it (`known_critical_lambda`, lambda_sweep),
    else by a dual certificate (irl_certificate: a dual point bounding lambda_c below
    lambda). Proven degenerate, only the critical lambda's LP runs; otherwise the fit's LP
    decides, and the critical lambda is computed only if that came out degenerate. The
    dense formulation is the textbook reference and always solves its LP.
    """
    source = source or mdp.source
    _check_parameters(l1_penalty, r_max, formulation, source)
    policy = mdp.check_policy(policy, source=source)
    l1_penalty, r_max = float(l1_penalty), float(r_max)
    pairs = competing_pairs(mdp, policy)
    if formulation == "dense":
        lp = solve_dense(mdp, policy, l1_penalty, r_max, source=source, pairs=pairs)
    else:
        t0 = time.perf_counter()
        proof = _zero_reward_proof(mdp, pairs, l1_penalty, known_critical_lambda)
        lp = (LpSolution(np.zeros(mdp.n_states), 0.0, "scalable", f"none: {proof}", time.perf_counter() - t0)
              if proof else solve_scalable(mdp, policy, l1_penalty, r_max, method=method, source=source, pairs=pairs))
    return analyse(mdp, policy, lp, l1_penalty, r_max, source, known_critical_lambda, pairs)


def _zero_reward_proof(mdp: MDP, pairs: CompetingPairs, l1_penalty: float,
                       known_critical_lambda: float | None) -> str | None:
    """Why R = 0 is eq. 4's unique optimum without solving it, or None: lambda above a known
    critical lambda, or a dual certificate (irl_certificate) bounding it below lambda."""
    if known_critical_lambda is not None:
        if l1_penalty > known_critical_lambda * (1.0 + SAFETY):
            return f"lambda above the critical lambda {known_critical_lambda:.6g}"
        return None
    if l1_penalty <= 0.0:
        return None
    bound = dual_bound(pairs, mdp.gamma, target=l1_penalty)
    if bound.proves_zero_reward(l1_penalty):
        return f"a dual certificate bounds the critical lambda by {bound.bound:.4g}"
    return None


def analyse(mdp: MDP, policy: np.ndarray, lp: LpSolution, l1_penalty: float, r_max: float,
            source: str = "IRL problem", known_critical_lambda: float | None = None,
            pairs: CompetingPairs | None = None) -> IrlResult:
    """Everything `IrlResult` reports, recomputed from the LP's reward (and, if it came out
    degenerate, the critical lambda: `known_critical_lambda`, else its LP)."""
    reward = np.clip(lp.reward, -r_max, r_max)
    degenerate = float(np.max(np.abs(reward), initial=0.0)) <= ZERO_REWARD_TOLERANCE * r_max
    if degenerate:
        reward = np.zeros_like(reward)
    reward = reward + 0.0  # no -0.0
    pairs = pairs or competing_pairs(mdp, policy)
    values, margins = margins_of(mdp, policy, reward, pairs)
    competing = pairs.competing
    objective = float(np.sum(margins[competing]) - l1_penalty * np.sum(np.abs(reward)))
    tol = TIE_TOLERANCE * r_max / (1.0 - mdp.gamma)
    tied = tuple(int(s) for s in competing if margins[s] <= tol)
    solution = value_iteration(mdp, reward_from_states(mdp, reward), prefer=policy, tolerance=tol)
    q = solution.q
    gaps = np.max(q, axis=1) - q[np.arange(mdp.n_states), policy]
    optimal = bool(np.all(gaps <= tol))
    lam_c = None
    if degenerate:
        if not len(competing):
            lam_c = 0.0
        elif known_critical_lambda is not None:
            lam_c = float(known_critical_lambda)
        else:
            lam_c = critical_lambda(mdp, policy, source=source, pairs=pairs)
        if len(competing) == 0:
            message = ("degenerate: R = 0, no state has a second available action, so no reward can "
                       "prefer the demonstrated policy; every action is optimal and the policy says nothing")
        elif lam_c <= tol:
            message = ("degenerate: R = 0 is the only optimum for every lambda (critical lambda 0): no "
                       "reward makes the demonstrated action strictly better in any state, i.e. the "
                       "demonstrated policy is not optimal for any informative reward")
        else:
            message = (f"degenerate: R = 0 is optimal because lambda = {l1_penalty:g} is at or above this "
                       f"MDP's critical lambda {lam_c:.4g} (the l1 penalty outweighs every margin at the "
                       f"scale R_max = {r_max:g}); every action ties, so the policy carries no information. "
                       f"Use l1_penalty < {lam_c:.4g} (see lambda_sweep)")
    else:
        message = "ok: the demonstrated policy is optimal under the recovered reward"
        if not optimal:
            message = ("check failed: the demonstrated policy is not optimal under the returned reward "
                       f"(largest gap {float(np.max(gaps)):.3g}); the solver's answer is inaccurate")
        if tied:
            message += (f"; the demonstrated action only ties (margin 0) in {len(tied)} state(s), broken "
                        "toward the demonstrated action, then the lowest action index")
    return IrlResult(
        reward=reward, values=values, policy=solution.policy, demonstrated=np.asarray(policy).copy(),
        margins=margins, objective=objective, lp_objective=lp.objective, l1_penalty=l1_penalty,
        r_max=r_max, gamma=mdp.gamma, formulation=lp.formulation, solver=lp.solver, seconds=lp.seconds,
        degenerate=degenerate, critical_lambda=lam_c, tied_states=tied, demonstrated_is_optimal=optimal,
        message=message,
    )


# --------------------------------------------------------------------------------------------
# Choosing lambda, as Ng & Russell do: sweep it
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SweepPoint:
    l1_penalty: float
    objective: float
    l1_norm: float
    nonzero_rewards: int
    tied_states: int
    min_margin: float
    degenerate: bool
    policy_is_demonstrated: bool


@dataclass(frozen=True)
class LambdaSweep:
    critical_lambda: float
    points: tuple[SweepPoint, ...]

    def to_dict(self) -> dict:
        return {"critical_lambda": self.critical_lambda,
                "points": [p.__dict__ | {"min_margin": None if math.isnan(p.min_margin) else p.min_margin}
                           for p in self.points]}


def lambda_sweep(mdp: MDP, policy, lambdas: Sequence[float] | None = None, *, r_max: float = R_MAX,
                 formulation: str = "scalable", method: str = DEFAULT_METHOD,
                 source: str | None = None) -> LambdaSweep:
    """Eq. 4 over a range of lambda (default: 11 points from 0 to 1.2 x the critical lambda,
    and the paper's 0.65): how sparse R gets, how many states tie, where R collapses to 0."""
    source = source or mdp.source
    policy = mdp.check_policy(policy, source=source)
    lam_c = critical_lambda(mdp, policy, source=source)
    if lambdas is None:
        grid = np.linspace(0.0, 1.2 * max(lam_c, LAMBDA), 11)
        lambdas = sorted(set(np.round(grid, 12).tolist()) | {LAMBDA})
    points = []
    tol = ZERO_REWARD_TOLERANCE * r_max
    for lam in lambdas:
        res = fit(mdp, policy, l1_penalty=float(lam), r_max=r_max, formulation=formulation,
                  method=method, source=source, known_critical_lambda=lam_c)
        finite = res.margins[~np.isnan(res.margins)]
        points.append(SweepPoint(
            l1_penalty=float(lam), objective=res.objective, l1_norm=float(np.sum(np.abs(res.reward))),
            nonzero_rewards=int(np.sum(np.abs(res.reward) > tol)), tied_states=len(res.tied_states),
            min_margin=float(np.min(finite)) if finite.size else math.nan, degenerate=res.degenerate,
            policy_is_demonstrated=bool(np.array_equal(res.policy, policy)),
        ))
    return LambdaSweep(lam_c, tuple(points))
