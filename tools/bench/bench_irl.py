"""Benchmark of the LP IRL (the IRL paper, eq. 4): the dense formulation beside the scalable one.

    .venv/bin/python tools/bench/bench_irl.py [--sizes 16,100,400,1000] [--actions 5]
        [--successors 4] [--dense-max 1000] [--methods clarabel,piqp,highs-ipm,cvxpy] [--seed 0]
        [--cli-states 400] [--cli-successors 40] [--cli-repeats 3]
        [--crit-sizes 400x40,600x4,800x4,1000x4] [--crit-repeats 3]

On seeded random sparse MDPs (`testbed.intent.random_mdp`: each (s, a) reaches `successors`
states with Dirichlet(1) probabilities, every action available) with a planted demonstrated
policy (optimal under a uniform random reward), at lambda = 0.65, R_max = 1, gamma = 0.5:
- dense: eq. 4 with the explicit inverse (I - gamma P_a*)^-1, m x S dense constraint matrix,
  built and solved in cvxpy with HiGHS;
- scalable: V as a variable, (I - gamma P_a*) V = R sparse, solved by Clarabel ("clarabel",
  the default) or PIQP ("piqp", the critical lambda's solver) through their own APIs, by HiGHS
  through scipy.optimize.linprog ("highs-ipm", interior point + crossover; "highs-ds", dual
  simplex) or through cvxpy ("cvxpy").
Every timing is build + solve of one LP (`LpSolution.seconds`), best of `repeats`. For each
result: the objective (recomputed from R), whether the demonstrated policy is optimal under
the returned R (value iteration, eq. 2), whether R = 0 (degenerate). The dense program is
skipped above --dense-max states: its m x S dense matrix (about 4 S^2 numbers) and cvxpy's
canonicalisation of it grow quadratically in memory and worse in time. Not a test.

`cli`: the denser case as a user meets it, `testbed irl fit MDP.json` in a fresh process
(process start, imports, reading the file, the LP, and the critical lambda where the fit is
degenerate) on a --cli-states MDP with --cli-successors successors per pair (the file lists
each row's successors, {"to": [...], "p": [...]}), the default scalable LP against
`--formulation dense`, alternately, --cli-repeats times each: wall seconds (each run, the
best and the median), the ratios of the medians and of the bests, and both objectives. At
lambda = 0.65 this MDP is degenerate (its critical lambda is 0.31): the scalable path proves
that by a dual certificate and solves only the critical lambda's LP; the dense one solves eq.
4 in cvxpy, then the same critical-lambda LP. `stages`: that fit's stages timed one by one in
a fresh process.

`critical_lambda`: on --crit-sizes MDPs (STATESxSUCCESSORS), the critical lambda's LP by PIQP
and by Clarabel side by side (the default is PIQP up to irl.PIQP_MAX_STATES states), and the
dual certificate's bound (irl_certificate.py) over the exact value. Prints one JSON object.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from testbed.intent import irl
from testbed.intent.constants import GAMMA, LAMBDA, R_MAX
from testbed.intent.irl_certificate import dual_bound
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


def cli_fit(args) -> dict:
    """`testbed irl fit` in fresh processes, scalable (default) against dense."""
    n = args.cli_states
    mdp = random_sparse_mdp(n, args.actions, successors=args.cli_successors, gamma=GAMMA, seed=args.seed + n)
    policy, _ = planted_policy(mdp, seed=args.seed + n + 1)
    out: dict = {"states": n, "actions": args.actions, "successors": args.cli_successors}
    def rows(m):
        return [{"to": m.indices[m.indptr[s]:m.indptr[s + 1]].tolist(), "p": m.data[m.indptr[s]:m.indptr[s + 1]].tolist()}
                for s in range(m.shape[0])]

    variants = (("scalable", []), ("dense", ["--formulation", "dense"]))
    walls: dict[str, list[float]] = {name: [] for name, _ in variants}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "mdp.json"
        path.write_text(json.dumps({"gamma": mdp.gamma, "policy": [int(a) for a in policy],
                                    "transitions": [rows(m) for m in mdp.transitions]}))
        out["file_mb"] = round(path.stat().st_size / 1e6, 1)
        testbed = [str(Path(sys.executable).with_name("testbed"))]
        for _ in range(args.cli_repeats):
            for name, extra in variants:
                t = time.perf_counter()
                done = subprocess.run(testbed + ["irl", "fit", str(path), "--json", *extra],
                                      capture_output=True, text=True)
                walls[name].append(time.perf_counter() - t)
                if done.returncode != 0:
                    raise SystemExit(f"testbed irl fit ({name}) exited {done.returncode}: {done.stderr[-2000:]}")
                res = json.loads(done.stdout)
                out[name] = {"lp_seconds": round(res["seconds"], 3), "solver": res["solver"],
                             "objective": res["objective"], "degenerate": res["degenerate"],
                             "critical_lambda": res["critical_lambda"]}
        dense_path = Path(tmp) / "mdp_dense.json"
        dense_path.write_text(json.dumps({"gamma": mdp.gamma, "policy": [int(a) for a in policy],
                                          "transitions": [m.toarray().tolist() for m in mdp.transitions]}))
        out["stages"] = fit_stages(path, dense_path)
    for name, _ in variants:
        w = sorted(walls[name])
        out[name] |= {"wall_seconds": [round(x, 2) for x in walls[name]], "best": round(w[0], 2),
                      "median": round(w[len(w) // 2], 2)}
    out["dense_over_scalable_median"] = round(out["dense"]["median"] / out["scalable"]["median"], 2)
    out["dense_over_scalable_best"] = round(out["dense"]["best"] / out["scalable"]["best"], 2)
    return out


_STAGES = """
import json, sys, time
t = [time.perf_counter()]
from pathlib import Path
from testbed.cli import irl as cli
from testbed.intent import irl
from testbed.intent.irl_certificate import dual_bound
t.append(time.perf_counter())
mdp, policy, r_max, l1 = cli.load(Path(sys.argv[1]))
t.append(time.perf_counter())
pairs = irl.competing_pairs(mdp, policy)
bound = dual_bound(pairs, mdp.gamma, target=l1)
t.append(time.perf_counter())
lam_c = irl.critical_lambda(mdp, policy, pairs=pairs)
t.append(time.perf_counter())
lp = irl.LpSolution(__import__("numpy").zeros(mdp.n_states), 0.0, "scalable", "none", 0.0)
json.dumps(irl.analyse(mdp, policy, lp, l1, r_max, known_critical_lambda=lam_c, pairs=pairs).to_dict(mdp))
t.append(time.perf_counter())
names = ("imports", "reading the file", "certificate", "critical lambda LP", "report")
out = {n: round(b - a, 3) for n, a, b in zip(names, t, t[1:])} | {"certificate_steps": bound.iterations}
# beside them, what the fit avoids: the same MDP as A x S x S lists, and scipy.sparse.linalg
t0 = time.perf_counter()
cli.load(Path(sys.argv[2]))
out["reading the A x S x S file (not used)"] = round(time.perf_counter() - t0, 3)
assert "scipy.sparse.linalg" not in sys.modules
t0 = time.perf_counter()
import scipy.sparse.linalg
out["import scipy.sparse.linalg (not used)"] = round(time.perf_counter() - t0, 3)
print(json.dumps(out))
"""


def fit_stages(path: Path, dense_path: Path) -> dict:
    """The degenerate fit's stages, timed one by one in a fresh process (as `irl fit` runs them),
    and what it no longer pays: reading the dense file, importing scipy.sparse.linalg."""
    done = subprocess.run([sys.executable, "-c", _STAGES, str(path), str(dense_path)], capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"the stages of irl fit exited {done.returncode}: {done.stderr[-2000:]}")
    return json.loads(done.stdout)


def critical_lambda_solvers(args) -> list[dict]:
    """The critical lambda's LP by PIQP and by Clarabel, side by side (best of --crit-repeats,
    alternately), and the dual certificate's bound beside the exact value, per MDP."""
    rows = []
    for spec in args.crit_sizes.split(","):
        n, successors = map(int, spec.split("x"))
        mdp = random_sparse_mdp(n, args.actions, successors=successors, gamma=GAMMA, seed=args.seed + n)
        policy, _ = planted_policy(mdp, seed=args.seed + n + 1)
        times: dict[str, list[float]] = {"piqp": [], "clarabel": []}
        values = {}
        for _ in range(args.crit_repeats):
            for method in times:
                t = time.perf_counter()
                values[method] = irl.critical_lambda(mdp, policy, method=method)
                times[method].append(time.perf_counter() - t)
        bound = dual_bound(irl.competing_pairs(mdp, policy), mdp.gamma)
        rows.append({"states": n, "successors": successors,
                     "piqp_seconds": round(min(times["piqp"]), 3), "clarabel_seconds": round(min(times["clarabel"]), 3),
                     "default": "piqp" if n <= irl.PIQP_MAX_STATES else "clarabel",
                     "critical_lambda": values["clarabel"], "value_difference": abs(values["piqp"] - values["clarabel"]),
                     "certificate_bound": round(bound.bound, 4), "bound_over_critical": round(bound.bound / values["clarabel"], 2)})
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="16,100,400,1000")
    parser.add_argument("--actions", type=int, default=5)
    parser.add_argument("--successors", type=int, default=4)
    parser.add_argument("--dense-max", type=int, default=1000,
                        help="skip the dense formulation above this many states")
    parser.add_argument("--cli-states", type=int, default=400)
    parser.add_argument("--cli-successors", type=int, default=40)
    parser.add_argument("--cli-repeats", type=int, default=3, help="fresh processes of each, alternately")
    parser.add_argument("--crit-sizes", default="400x40,600x4,800x4,1000x4",
                        help="STATESxSUCCESSORS MDPs for the critical lambda's solvers (empty: skip)")
    parser.add_argument("--crit-repeats", type=int, default=3)
    parser.add_argument("--methods", default="clarabel,piqp,highs-ipm,cvxpy",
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
        "cli": cli_fit(args) if args.cli_states else None,
        "critical_lambda": critical_lambda_solvers(args) if args.crit_sizes else None,
        "total_seconds": round(time.perf_counter() - t0, 1),
        "machine": describe_machine(),
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
