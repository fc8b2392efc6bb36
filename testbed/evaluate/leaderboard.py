"""The per-episode rows summed up: one leaderboard row per predictor, task and noise level.

Each row holds, with its 95 % interval (`report.intervals`):

- `top1`, `top3`: the share of held-out steps whose action was the predictor's most likely
  (among its three most likely), Wilson's interval over the steps;
- `nll`: the mean negative log-likelihood of a step taken, nats (each probability floored at
  `next_action.NLL_FLOOR`), the normal interval over the steps;
- `correction_recall`: the share of the generated wrong steps flagged as corrections;
- `false_alarm_rate`: the share of plain plan steps flagged as corrections;
- `recovery_success`: the share of recoverable wrong steps after which a human who follows the
  suggestions reaches the goal and stops; `extra_steps`: how many steps beyond the shortest
  way back that took, the mean over those recovered.

A row per predictor over every task (`task` "all") sums the steps and cases of its tasks; the
wrong steps played in the scene (`--in-scene`) make rows of their own (`in_scene`). With
populations, `population` says whose episodes were scored (the one fitted on, held out, or the
unseen one). A predictor's error makes its rows carry `error` with the message.
"""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

from testbed.report.intervals import mean_interval, wilson

MEASURES = ("top1", "top3", "nll", "correction_recall", "false_alarm_rate", "recovery_success", "extra_steps")


def _rate(k: int, n: int) -> dict:
    low, high = wilson(k, n)
    return {"value": None if n == 0 else round(k / n, 4), "low": round(low, 4), "high": round(high, 4), "n": n}


def _mean(values: list[float]) -> dict:
    """A mean with its normal interval, kept within the values seen (extra steps are never negative)."""
    mean, low, high = mean_interval(sum(values), sum(v * v for v in values), len(values))
    if mean is None:
        return {"value": None, "low": None, "high": None, "n": 0}
    low, high = max(low, min(values)), min(high, max(values))
    return {"value": round(mean, 4), "low": round(low, 4), "high": round(high, 4), "n": len(values)}


def summarise(rows: list[dict]) -> list[dict]:
    """Leaderboard rows from the per-episode rows: per (predictor, task, noise, population),
    then per (predictor, noise, population) over every task."""
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for row in rows:
        population = row.get("population") if row.get("kind") == "next" else row.get("train")
        for task in (row["task"], "all"):
            groups[(row["predictor"], task, row["noise"], population, bool(row.get("scene")))].append(row)
    out = []
    for (predictor, task, noise, population, scene), mine in sorted(groups.items(), key=lambda kv: _order(kv[0])):
        errors = sorted({r["error"] for r in mine if r.get("error")})
        nexts = [r for r in mine if r.get("kind") == "next" and not r.get("error")]
        wrong = [r for r in mine if r.get("kind") == "wrong"]
        plain = [r for r in mine if r.get("kind") == "plain"]
        steps = sum(r["steps"] for r in nexts)
        recoverable = [r for r in wrong if r["recoverable"]]
        nll = sum(r["nll"] for r in nexts)
        nll_sq = sum(r.get("nll_sq", 0.0) for r in nexts)
        mean, low, high = mean_interval(nll, nll_sq, steps)
        row = {"predictor": predictor, "task": task, "noise": noise, "population": population, "in_scene": scene,
               "steps": steps, "episodes": len(nexts), "wrong_steps": len(wrong),
               "top1": _rate(sum(r["top1"] for r in nexts), steps),
               "top3": _rate(sum(r["top3"] for r in nexts), steps),
               "nll": {"value": None if mean is None else round(mean, 4),
                       "low": None if mean is None else round(low, 4),
                       "high": None if mean is None else round(high, 4), "n": steps},
               "correction_recall": _rate(sum(r["flagged"] for r in wrong), len(wrong)),
               "false_alarm_rate": _rate(sum(r["false_alarms"] for r in plain), sum(r["steps"] for r in plain)),
               "recovery_success": _rate(sum(bool(r["recovered"]) for r in recoverable), len(recoverable)),
               "extra_steps": _mean([r["extra_steps"] for r in recoverable if r["recovered"]])}
        if errors:
            row["error"] = "; ".join(errors)
        out.append(row)
    return out


def _order(key: tuple) -> tuple:
    predictor, task, noise, population, scene = key
    return (task == "all", task, scene, noise, population or "", predictor)


def _cell(measure: dict, percent: bool = True) -> str:
    if measure["value"] is None:
        return "-"
    if percent:
        return f"{100 * measure['value']:.1f} [{100 * measure['low']:.0f}, {100 * measure['high']:.0f}]"
    return f"{measure['value']:.2f} [{measure['low']:.2f}, {measure['high']:.2f}]"


def markdown(board: list[dict]) -> str:
    """The leaderboard as a Markdown table (rates in %, each with its 95 % interval)."""
    lines = ["| task | noise | population | predictor | top-1 % | top-3 % | NLL (nats) | correction recall % | "
             "false alarms % | recovery % | extra steps |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in board:
        task = f"{r['task']} (in the scene)" if r.get("in_scene") else r["task"]
        if r.get("error"):
            lines.append(f"| {task} | {r['noise']:g} | {r['population'] or '-'} | {r['predictor']} | "
                         f"error: {r['error']} |||||||")
            continue
        lines.append(f"| {task} | {r['noise']:g} | {r['population'] or '-'} | {r['predictor']} | "
                     f"{_cell(r['top1'])} | {_cell(r['top3'])} | {_cell(r['nll'], False)} | "
                     f"{_cell(r['correction_recall'])} | {_cell(r['false_alarm_rate'])} | "
                     f"{_cell(r['recovery_success'])} | {_cell(r['extra_steps'], False)} |")
    return "\n".join(lines) + "\n"


def write(board: list[dict], out: Path) -> tuple[Path, Path]:
    md, js = out / "leaderboard.md", out / "leaderboard.json"
    md.write_text(markdown(board))
    js.write_text(json.dumps(board, indent=1) + "\n")
    return md, js
