"""The assistive-robot benchmark: the baselines (and trained policies) over seeds, per task and mode.

A job is one episode: (task, mode, policy, seed, population). `POLICIES` names the baselines
(`none`, `random`, `follow`); `ppo=PATH` is a MaskablePPO model saved by
`tools/train_assist.py`. Jobs run on `testbed.batch`'s pools (worker processes keep their envs
between jobs: the physical scene's perception loads once per worker). `summarise` gives, per
task, mode and policy, the means with 95 % intervals (Wilson's for success, the normal one for
the rest: `testbed.report.intervals`), and `rank_agreement` how well the symbolic ranking of
the policies (by relative efficiency) predicts the physical one (Kendall's tau over the pairs).
"""

from __future__ import annotations

import itertools
import time

from testbed.batch.backends import make_pool
from testbed.batch.scheduler import run_jobs
from testbed.envs.baselines import (
    FollowSuggestion,
    MaskedPPO,
    NoHelp,
    RandomMasked,
    episode,
)
from testbed.errors import BadInput, Problem
from testbed.report.intervals import mean_interval, wilson

POLICIES = {"none": NoHelp, "random": RandomMasked, "follow": FollowSuggestion}
METRICS = ("relative_efficiency", "arm_share", "conflicts", "corrections", "time_s")

_ENVS: dict[tuple, object] = {}


def make_policy(spec: str):
    if spec.startswith("ppo="):
        return MaskedPPO(spec.removeprefix("ppo="))
    if spec not in POLICIES:
        raise BadInput("policy", Problem("", f"one of {', '.join(POLICIES)} or ppo=PATH", repr(spec)))
    return POLICIES[spec]()


def policy_name(spec: str) -> str:
    return "MaskablePPO" if spec.startswith("ppo=") else make_policy(spec).name


def run_episode_job(job: tuple) -> dict:
    """One episode: `job` is (task, mode, policy spec, seed, population or None)."""
    from testbed.envs.assist_env import AssistEnv

    task, mode, spec, seed, population = job
    key = (task, mode, population)
    if key not in _ENVS:
        keys = ("state", "reading", "action_mask")
        _ENVS[key] = AssistEnv(task, mode=mode, population=population, observations=keys)
    env = _ENVS[key]
    started = time.perf_counter()
    row = episode(env, make_policy(spec), seed)
    return {"task": task, "mode": mode, "policy": policy_name(spec), "spec": spec, "population": population
            or "demonstration", **row, "wall_s": round(time.perf_counter() - started, 2)}


def plan(tasks, modes, policies, seeds, population=None) -> list[tuple]:
    return [(t, m, p, s, population) for t, m, p, s in itertools.product(tasks, modes, policies, seeds)]


def run(jobs: list[tuple], workers: int = 1):
    """Yield each job's row as it finishes (BadInput-free errors become rows with `error`)."""
    pool = make_pool("processes" if workers > 1 else "serial", workers)
    for outcome in run_jobs(pool, run_episode_job, jobs):
        if outcome.ok:
            yield outcome.value
        else:
            task, mode, spec, seed, population = outcome.job
            yield {"task": task, "mode": mode, "policy": policy_name(spec), "spec": spec, "seed": seed,
                   "error": outcome.error}


def summarise(rows: list[dict]) -> list[dict]:
    """Per task, mode and policy: n, success with Wilson's interval, the metrics' means and intervals."""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        if "error" not in r:
            groups.setdefault((r["task"], r["mode"], r["policy"]), []).append(r)
    out = []
    for (task, mode, policy), rs in sorted(groups.items()):
        n = len(rs)
        wins = sum(bool(r["success"]) for r in rs)
        entry = {"task": task, "mode": mode, "policy": policy, "n": n, "success": wins / n,
                 "success_95": wilson(wins, n)}
        for m in METRICS:
            values = [float(r[m]) for r in rs if r.get(m) is not None]
            mean, lo, hi = mean_interval(sum(values), sum(v * v for v in values), len(values))
            entry[m], entry[m + "_95"] = mean, (lo, hi)
        out.append(entry)
    return out


def rank_agreement(summary: list[dict], metric: str = "relative_efficiency") -> dict[str, float | None]:
    """Per task, Kendall's tau between the symbolic and the physical ordering of the policies by
    `metric` (1: the same order, -1: reversed; None where either mode is missing)."""
    out = {}
    for task in sorted({e["task"] for e in summary}):
        by = {m: {e["policy"]: e[metric] for e in summary if e["task"] == task and e["mode"] == m}
              for m in ("symbolic", "physical")}
        common = sorted(set(by["symbolic"]) & set(by["physical"]))
        pairs = list(itertools.combinations(common, 2))
        if not pairs:
            out[task] = None
            continue
        agree = sum(_sign(by["symbolic"][a] - by["symbolic"][b]) * _sign(by["physical"][a] - by["physical"][b])
                    for a, b in pairs)
        out[task] = agree / len(pairs)
    return out


def _sign(x: float) -> int:
    return (x > 1e-12) - (x < -1e-12)


def markdown(summary: list[dict]) -> str:
    lines = ["| task | mode | policy | n | success | relative efficiency | arm's share | conflicts |",
             "|---|---|---|---:|---|---|---|---|"]
    for e in summary:
        def ci(m, digits=2):
            lo, hi = e[m + "_95"]
            return f"{e[m]:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"
        lo, hi = e["success_95"]
        lines.append(f"| {e['task']} | {e['mode']} | {e['policy']} | {e['n']} | {e['success']:.2f} "
                     f"[{lo:.2f}, {hi:.2f}] | {ci('relative_efficiency')} | {ci('arm_share')} | {ci('conflicts', 1)} |")
    return "\n".join(lines)
