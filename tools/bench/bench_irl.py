"""Benchmark of the LP IRL (the IRL paper, eq. 4): the dense formulation beside the scalable one.

    .venv/bin/python tools/bench/bench_irl.py [--sizes 16,100,400,1000] [--actions 5]
        [--successors 4] [--dense-max 1000] [--methods highs-ipm,cvxpy] [--seed 0]

On seeded random sparse MDPs (`testbed.intent.random_mdp`: each (s, a) reaches `successors`
states with Dirichlet(1) probabilities, every action available) with a planted demonstrated
policy (optimal under a uniform random reward), at lambda = 0.65, R_max = 1, gamma = 0.5:
- dense: eq. 4 with the explicit inverse (I - gamma P_a*)^-1, m x S dense constraint matrix,
  built and solved in cvxpy with HiGHS;
- scalable: V as a variable, (I - gamma P_a*) V = R sparse, solved by HiGHS through
  scipy.optimize.linprog ("highs-ipm", interior point + crossover; "highs-ds", dual simplex)
  or through cvxpy ("cvxpy").
Every timing is build + solve of one LP (`LpSolution.seconds`), best of `repeats`. For each
result: the objective (recomputed from R), whether the demonstrated policy is optimal under
the returned R (value iteration, eq. 2), whether R = 0 (degenerate). The dense program is
skipped above --dense-max states: its m x S dense matrix (about 4 S^2 numbers) and cvxpy's
canonicalisation of it grow quadratically in memory and worse in time. Not a test.
Prints one JSON object.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from testbed.intent import irl
from testbed.intent.constants import GAMMA, LAMBDA, R_MAX
from testbed.intent.mdp import is_optimal, reward_from_states
from testbed.intent.random_mdp import planted_policy, random_sparse_mdp
from testbed.machine import describe_machine


def run(mdp, policy, formulation: str, method: str, repeats: int) -> dict:
    best = None
    for _ in range(repeats):
        if formulation == "dense":
            lp = irl.solve_dense(mdp, policy, LAMBDA, R_MAX)
        else:
            lp = irl.solve_scalable(mdp, policy, LAMBDA, R_MAX, method=method)
        if best is None or lp.seconds < best.seconds:
            best = lp
    result = irl.analyse(mdp, policy, best, LAMBDA, R_MAX)
    return {
        "seconds": round(best.seconds, 4),
        "solver": best.solver,
        "objective": result.objective,
        "lp_objective": best.objective,
        "degenerate": result.degenerate,
        "demonstrated_is_optimal": bool(is_optimal(mdp, policy, reward_from_states(mdp, result.reward))),
        "tied_states": len(result.tied_states),
    }


def bench_size(n: int, args) -> dict:
    mdp = random_sparse_mdp(n, args.actions, successors=args.successors, gamma=GAMMA, seed=args.seed + n)
    policy, _ = planted_policy(mdp, seed=args.seed + n + 1)
    pairs = irl.competing_pairs(mdp, policy)
    out: dict = {"states": n, "actions": args.actions, "competing_pairs": len(pairs.states),
                 "transition_nonzeros": int(sum(m.nnz for m in mdp.transitions))}
    runs = {}
    for method in args.methods:
        runs[f"scalable/{method}"] = run(mdp, policy, "scalable", method, args.repeats)
    if n <= args.dense_max:
        runs["dense/cvxpy-HIGHS"] = run(mdp, policy, "dense", "", args.repeats)
    else:
        out["dense_skipped"] = f"above --dense-max {args.dense_max}"
    out["runs"] = runs
    objectives = [r["objective"] for r in runs.values()]
    out["max_objective_difference"] = float(max(objectives) - min(objectives))
    first = f"scalable/{args.methods[0]}"
    if "dense/cvxpy-HIGHS" in runs:
        out["dense_over_scalable"] = round(runs["dense/cvxpy-HIGHS"]["seconds"] / runs[first]["seconds"], 1)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="16,100,400,1000")
    parser.add_argument("--actions", type=int, default=5)
    parser.add_argument("--successors", type=int, default=4)
    parser.add_argument("--dense-max", type=int, default=1000,
                        help="skip the dense formulation above this many states")
    parser.add_argument("--methods", default="highs-ipm,cvxpy",
                        help="scalable solvers, from " + ", ".join(irl.METHODS))
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    args.methods = [m for m in args.methods.split(",") if m]
    warm = random_sparse_mdp(8, 2, seed=0)  # one-time imports and solver start-up, not timed
    warm_policy, _ = planted_policy(warm)
    irl.solve_dense(warm, warm_policy)
    irl.solve_scalable(warm, warm_policy, method="cvxpy")
    t0 = time.perf_counter()
    sizes = [bench_size(int(n), args) for n in args.sizes.split(",") if n]
    result = {
        "lambda": LAMBDA, "r_max": R_MAX, "gamma": GAMMA, "successors": args.successors, "seed": args.seed,
        "sizes": sizes,
        "total_seconds": round(time.perf_counter() - t0, 1),
        "machine": describe_machine(),
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
