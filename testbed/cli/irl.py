"""`testbed irl`: linear-programming inverse RL (the IRL paper, eq. 4) on an MDP file.

    testbed irl fit MDP.json [--formulation scalable|dense] [--method clarabel|highs-ipm|...] [--json]
        the reward under which the file's policy is optimal, that policy's margins, ties and
        the degenerate flag (R = 0)
    testbed irl sweep MDP.json [--lambdas 0,0.25,0.65,1] [--json]
        eq. 4 over a range of lambda, and the critical lambda above which R = 0

MDP.json is one object:
    gamma        discount in [0, 1)
    transitions  A x S rows: transitions[a][s] is the distribution P(s, a, .), either as S
                 probabilities (transitions[a][s][s'] = P(s, a, s')) or, for sparse rows, as
                 {"to": [s', ...], "p": [P(s, a, s'), ...]} listing only the successors
                 (unlisted states 0); the two kinds may be mixed
    policy       S action indices: the demonstrated action of each state
    available    optional, A x S booleans (the same leading axis as transitions):
                 available[a][s] says whether action a is possible in state s. Rows of
                 unavailable pairs are ignored (zeros are fine). Default: all available
    r_max        optional, R_max > 0 (default 1)
    l1_penalty   optional, lambda >= 0 (default 0.65, the paper's)
    states, actions  optional lists of names, for the summary
Exit: 0 ok, 1 the demonstrated policy came out not optimal under the returned reward (a
check failed: the solver was inaccurate), 2 bad input (a message naming the file and field).
A degenerate optimum (R = 0) exits 0 with "degenerate": true and its message.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from testbed.errors import EXIT_CHECK_FAILED, EXIT_OK, BadInput, Problem
from testbed.intent.constants import LAMBDA, R_MAX
from testbed.intent.irl import DEFAULT_METHOD, FORMULATIONS, METHODS, fit, lambda_sweep
from testbed.intent.mdp import MDP

_KNOWN = {"gamma", "transitions", "policy", "available", "r_max", "l1_penalty", "states", "actions"}


def register(subparsers) -> None:
    parser = subparsers.add_parser("irl", help="linear-programming inverse RL (eq. 4) on an MDP file")
    sub = parser.add_subparsers(dest="irl_verb", metavar="SUBVERB")
    sub.required = True

    p = sub.add_parser("fit", help="the reward that makes the file's policy optimal")
    p.add_argument("mdp", type=Path, help="MDP.json (gamma, transitions, policy, ...)")
    p.add_argument("--formulation", choices=FORMULATIONS, default="scalable",
                   help="scalable: V as a variable, sparse (default); dense: the explicit inverse, cvxpy")
    p.add_argument("--method", choices=METHODS, default=DEFAULT_METHOD, help="solver of the scalable LP")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_fit)

    p = sub.add_parser("sweep", help="eq. 4 over a range of lambda, and the critical lambda")
    p.add_argument("mdp", type=Path, help="MDP.json")
    p.add_argument("--lambdas", default=None, help="comma-separated lambdas (default: 0 .. 1.2 x critical)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_sweep)


# --------------------------------------------------------------------------------------------
# Reading MDP.json
# --------------------------------------------------------------------------------------------
def load(path: Path) -> tuple[MDP, np.ndarray, float, float]:
    """(mdp, policy, r_max, l1_penalty) from the file, or BadInput naming the file and field."""
    source = str(path)
    try:
        text = Path(path).read_text()
    except OSError as err:
        raise BadInput(source, Problem("", "a readable JSON file", err.strerror or str(err))) from None
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as err:
        raise BadInput(source, Problem("", "valid JSON", f"line {err.lineno} column {err.colno}: {err.msg}")) from None
    if not isinstance(doc, dict):
        raise BadInput(source, Problem("", "a JSON object with gamma, transitions and policy", type(doc).__name__))
    problems = [Problem(k, "a known field (" + ", ".join(sorted(_KNOWN)) + ")", "unknown") for k in doc if k not in _KNOWN]
    problems += [Problem(k, "a value (required)", "missing") for k in ("gamma", "transitions", "policy") if k not in doc]
    if problems:
        raise BadInput(source, problems)

    gamma = _number(doc["gamma"], "gamma", "a discount in [0, 1)", source, lambda x: 0.0 <= x < 1.0)
    r_max = _number(doc.get("r_max", R_MAX), "r_max", "a number > 0", source, lambda x: x > 0)
    l1 = _number(doc.get("l1_penalty", LAMBDA), "l1_penalty", "a number >= 0", source, lambda x: x >= 0)

    transitions = _transitions(doc["transitions"], source)
    n_actions, n_states = len(transitions), transitions[0].shape[0]

    available = None
    if "available" in doc:
        raw = doc["available"]
        ok = isinstance(raw, list) and all(isinstance(row, list) for row in raw) and \
            all(isinstance(x, bool) or x in (0, 1) for row in raw for x in row)
        if not ok:
            raise BadInput(source, Problem("available", f"A x S = {n_actions} x {n_states} booleans", "other values"))
        arr = np.array([[bool(x) for x in row] for row in raw], dtype=object)
        if arr.ndim != 2 or arr.shape != (n_actions, n_states):
            got = f"{len(raw)} rows" if arr.ndim != 2 else f"shape {list(arr.shape)}"
            hint = " (S x A given? this file format is A x S, like transitions)" \
                if arr.ndim == 2 and arr.shape == (n_states, n_actions) else ""
            raise BadInput(source, Problem("available", f"A x S = {n_actions} x {n_states} booleans{hint}", got))
        available = arr.astype(bool)
        empty = [s for s in range(n_states) if not available[:, s].any()]
        if empty:
            raise BadInput(source, [Problem(f"available[*][{s}]", "at least one available action in every state", "none")
                                    for s in empty[:12]])

    names = {}
    for key, n in (("states", n_states), ("actions", n_actions)):
        if key in doc:
            raw = doc[key]
            if not (isinstance(raw, list) and len(raw) == n and all(isinstance(x, str) for x in raw)):
                raise BadInput(source, Problem(key, f"a list of {n} names", repr(raw)[:60]))
            names[key] = raw

    mdp = MDP.build(transitions, float(gamma), None if available is None else available.T,
                    names.get("states"), names.get("actions"), source=source)
    raw_policy = doc["policy"]
    if not (isinstance(raw_policy, list) and all(isinstance(a, int) and not isinstance(a, bool) for a in raw_policy)):
        raise BadInput(source, Problem("policy", f"a list of {n_states} integer action indices", repr(raw_policy)[:60]))
    policy = mdp.check_policy(raw_policy, source=source)
    return mdp, policy, float(r_max), float(l1)


def _transitions(raw, source: str) -> list:
    """The A matrices P_a from `transitions` (dense rows, {"to", "p"} rows, or both)."""
    if not (isinstance(raw, list) and raw and all(isinstance(rows, list) for rows in raw)):
        raise BadInput(source, Problem("transitions", "A lists of S rows (an A x S x S array)",
                                       type(raw).__name__ if not isinstance(raw, list) else "other values"))
    if not any(isinstance(row, dict) for rows in raw for row in rows):
        dense = _array(raw, "transitions", 3, "an A x S x S array of probabilities", source)
        if dense.shape[2] != dense.shape[1] or dense.shape[1] == 0:
            raise BadInput(source, Problem("transitions", "an A x S x S array (square per action)",
                                           f"shape {list(dense.shape)}"))
        if not np.all(np.isfinite(dense)):
            raise BadInput(source, Problem("transitions", "finite probabilities", "NaN or infinity"))
        return list(dense)
    n_states = len(raw[0])
    if n_states == 0 or any(len(rows) != n_states for rows in raw):
        raise BadInput(source, Problem("transitions", "A lists of the same S rows", f"{[len(r) for r in raw]} rows"))
    mats = []
    for a, rows in enumerate(raw):
        mat = _sparse_rows_fast(rows, n_states)
        if mat is None:  # something is wrong or dense: row by row, naming the row at fault
            cols, vals, counts = [], [], []
            for s, row in enumerate(rows):
                to, p = _row(row, n_states, f"transitions[{a}][{s}]", source)
                cols.append(to)
                vals.append(p)
                counts.append(len(to))
            indptr = np.concatenate([[0], np.cumsum(counts)])
            mat = sp.csr_array((np.concatenate(vals), np.concatenate(cols), indptr), shape=(n_states, n_states))
        mats.append(mat)
    return mats


def _sparse_rows_fast(rows: list, n_states: int):
    """One action's matrix when every row is a well-formed {"to", "p"} object, checked in bulk
    (about ten times faster than row by row on 400 x 40 entries); None otherwise."""
    if not all(type(row) is dict and len(row) == 2 and "to" in row and "p" in row for row in rows):
        return None
    to, p = [row["to"] for row in rows], [row["p"] for row in rows]
    if not all(type(x) is list for x in itertools.chain(to, p)):
        return None
    counts = np.fromiter(map(len, to), dtype=np.int64, count=len(rows))
    if not np.array_equal(counts, np.fromiter(map(len, p), dtype=np.int64, count=len(rows))):
        return None
    cols, vals = list(itertools.chain.from_iterable(to)), list(itertools.chain.from_iterable(p))
    if not (all(type(j) is int for j in cols) and all(type(x) in (float, int) for x in vals)):
        return None  # (JSON's true and false are bool, not int)
    cols, vals = np.array(cols, dtype=np.int64), np.array(vals, dtype=float)
    if cols.size and (cols.min() < 0 or cols.max() >= n_states):
        return None
    if not np.all(np.isfinite(vals)):
        return None
    indptr = np.concatenate([[0], np.cumsum(counts)])
    mat = sp.csr_array((vals, cols, indptr), shape=(n_states, n_states))
    mat.sort_indices()
    row_of = np.repeat(np.arange(len(rows)), counts)
    if np.any((np.diff(mat.indices) == 0) & (np.diff(row_of) == 0)):
        return None  # a successor listed twice in a row
    return mat


def _row(row, n_states: int, field: str, source: str) -> tuple[np.ndarray, np.ndarray]:
    """(successor indices, probabilities) of one row, dense or {"to", "p"}."""
    if isinstance(row, dict):
        if set(row) != {"to", "p"}:
            raise BadInput(source, Problem(field, 'an object with exactly "to" and "p"', f"keys {sorted(row)}"))
        to, p = row["to"], row["p"]
        if not (isinstance(to, list) and all(isinstance(j, int) and not isinstance(j, bool) and 0 <= j < n_states
                                             for j in to)):
            raise BadInput(source, Problem(f"{field}.to", f"a list of state indices in 0..{n_states - 1}",
                                           repr(to)[:60]))
        if len(set(to)) != len(to):
            raise BadInput(source, Problem(f"{field}.to", "each successor once", "a repeated index"))
        if not (isinstance(p, list) and len(p) == len(to) and all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in p)):
            raise BadInput(source, Problem(f"{field}.p", f"{len(to)} finite probabilities, one per successor",
                                           repr(p)[:60]))
        order = np.argsort(to, kind="stable")
        return np.asarray(to, dtype=np.int64)[order], np.asarray(p, dtype=float)[order]
    if not (isinstance(row, list) and len(row) == n_states and all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in row)):
        raise BadInput(source, Problem(field, f"{n_states} finite probabilities or {{\"to\": ..., \"p\": ...}}",
                                       repr(row)[:60]))
    dense = np.asarray(row, dtype=float)
    to = np.nonzero(dense)[0]
    return to, dense[to]


def _number(value, field: str, expected: str, source: str, ok) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or not ok(value):
        raise BadInput(source, Problem(field, expected, repr(value)))
    return float(value)


def _array(value, field: str, ndim: int, expected: str, source: str) -> np.ndarray:
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise BadInput(source, Problem(field, expected, "ragged or non-numeric nested lists")) from None
    if arr.ndim != ndim:
        raise BadInput(source, Problem(field, expected, f"{arr.ndim} dimension(s), shape {list(arr.shape)}"))
    return arr


# --------------------------------------------------------------------------------------------
# Verbs
# --------------------------------------------------------------------------------------------
def _fit(args: argparse.Namespace) -> int:
    mdp, policy, r_max, l1 = load(args.mdp)
    result = fit(mdp, policy, l1_penalty=l1, r_max=r_max, formulation=args.formulation, method=args.method,
                 source=str(args.mdp))
    doc = {"file": str(args.mdp), "states": mdp.n_states, "actions": mdp.n_actions} | result.to_dict(mdp)
    if args.json:
        print(json.dumps(doc))
    else:
        print("\n".join(_summary(mdp, result, args.mdp)))
    return EXIT_OK if result.demonstrated_is_optimal else EXIT_CHECK_FAILED


def _summary(mdp: MDP, result, path) -> list[str]:
    l1 = float(np.abs(result.reward).sum())
    lines = [
        (f"irl fit {path}: {mdp.n_states} states, {mdp.n_actions} actions, gamma {mdp.gamma:g}, "
         f"lambda {result.l1_penalty:g}, R_max {result.r_max:g} ({result.formulation}, {result.solver}, "
         f"{result.seconds:.3f} s)"),
        (f"objective {result.objective:.6g} (sum of margins - lambda ||R||_1 = "
         f"{result.objective + result.l1_penalty * l1:.6g} - {result.l1_penalty:g} x {l1:.6g})"),
        "state  reward     margin     policy",
    ]
    tied = set(result.tied_states)
    for s in range(mdp.n_states):
        m = result.margins[s]
        margin = "   -     " if math.isnan(m) else f"{m:9.4f}"
        a = int(result.policy[s])
        note = "" if a == result.demonstrated[s] else f"  (demonstrated: {mdp.actions[result.demonstrated[s]].name})"
        tie = "  tie" if s in tied else ""
        label = f"{s:5d}" if mdp.states[s].name == f"state {s + 1}" else f"{s:5d} ({mdp.states[s].name})"
        lines.append(f"{label}  {result.reward[s]:8.4f}  {margin}  {mdp.actions[a].name}{note}{tie}")
    lines.append(f"degenerate: {'yes' if result.degenerate else 'no'}")
    lines.append(result.message)
    return lines


def _sweep(args: argparse.Namespace) -> int:
    mdp, policy, r_max, _ = load(args.mdp)
    lambdas = None
    if args.lambdas:
        try:
            lambdas = [float(x) for x in args.lambdas.split(",") if x.strip()]
        except ValueError:
            raise BadInput("--lambdas", Problem("", "comma-separated numbers", args.lambdas)) from None
        if not lambdas or any(not math.isfinite(x) or x < 0 for x in lambdas):
            raise BadInput("--lambdas", Problem("", "numbers >= 0", args.lambdas))
    sweep = lambda_sweep(mdp, policy, lambdas, r_max=r_max, source=str(args.mdp))
    doc = {"file": str(args.mdp)} | sweep.to_dict()
    lines = [f"irl sweep {args.mdp}: critical lambda {sweep.critical_lambda:.6g} (R = 0 at and above it)",
             "lambda      objective   ||R||_1   nonzero  ties  min margin  degenerate"]
    for p in sweep.points:
        mm = "-" if math.isnan(p.min_margin) else f"{p.min_margin:.4g}"
        lines.append(f"{p.l1_penalty:<10.4g}  {p.objective:9.5g}  {p.l1_norm:8.4g}  {p.nonzero_rewards:7d}  "
                     f"{p.tied_states:4d}  {mm:>10s}  {'yes' if p.degenerate else 'no'}")
    if args.json:
        print(json.dumps(doc))
    else:
        print("\n".join(lines))
    return EXIT_OK
