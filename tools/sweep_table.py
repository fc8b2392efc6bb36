"""README's pass-rate table from sweep folders: one row per scenario, one column per condition.

    python tools/sweep_table.py sweeps/faults sweeps/noise10 [--against OLD ...] [--json]

Reads each folder's `results.jsonl` (rows of `testbed sweep`), sums them up with
`testbed.sweep.summary` (the same cells as the sweep's own summary), and prints a Markdown
table: a cell is `passed/runs` (with `, N errors` where some runs did not finish), a column is
a condition (an image fault and its level, or a reading-noise rate), the last rows are every
scenario pooled and the mean lag a step. It also says which code made the rows (their `code`
digests) and which seeds they hold, so a table is not quoted from a mix without saying so.

`--against OLD ...` compares the rows with those of other folders (another code's sweep of the
same jobs): rows of the same job (`sweep.grid.key_of`: file, predictor, noise, fault, seed) are
matched and sorted into the same field for field (but for `code` and `run`, which name the code
and the worker), different only in a step's lag (`lag_s`), or different otherwise (listed, with
the fields that differ), with the mean lag a step of the matched rows on each side.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from testbed.sweep.grid import key_of  # noqa: E402
from testbed.sweep.results import FILE, read_rows  # noqa: E402
from testbed.sweep.summary import pooled, summarise  # noqa: E402


def condition(cell) -> str:
    """A column's heading: the fault (`sensor=0.5`), the noise rate (`noise 0.1`), or both."""
    parts = [cell.fault] if cell.fault else []
    if cell.noise:
        parts.append(f"noise {cell.noise:g}")
    return " + ".join(parts) or "none"


def count(cell) -> str:
    errors = f", {cell.errors} errors" if cell.errors else ""
    return f"{cell.passed}/{cell.runs}{errors}"


def rows_of(folders: list[Path]) -> list[dict]:
    rows: list[dict] = []
    for folder in folders:
        path = folder / FILE
        if not path.exists():
            raise SystemExit(f"{path}: no results file (a folder that `testbed sweep --out` wrote)")
        rows.extend(read_rows(path).values())
    return rows


def markdown(rows: list[dict]) -> list[str]:
    cells = summarise(rows)
    pool = {condition(c): c for c in pooled(rows)}
    columns = list(pool)  # noise ascending, then no fault and the faults in FAULTS' order
    scenarios = sorted({c.scenario for c in cells})
    by = {(c.scenario, condition(c)): c for c in cells}
    lines = ["| scenario | " + " | ".join(columns) + " |", "|---" * (len(columns) + 1) + "|"]
    for s in scenarios:
        lines.append(f"| {s} | " + " | ".join(count(by[s, col]) if (s, col) in by else "-" for col in columns) + " |")
    lines.append("| **all** | " + " | ".join(f"**{count(pool[col])}**" for col in columns) + " |")
    lines.append("| 95 % interval, all | " + " | ".join(f"{100 * pool[col].low:.1f} to {100 * pool[col].high:.1f} %"
                                                     for col in columns) + " |")
    lines.append("| mean lag a step, all | " + " | ".join("-" if pool[col].lag_s is None else f"{pool[col].lag_s:.2f} s"
                                                        for col in columns) + " |")
    return lines


def provenance(rows: list[dict]) -> dict:
    seeds = sorted({int(r["seed"]) for r in rows})
    return {"rows": len(rows), "codes": sorted({str(r.get("code")) for r in rows}),
            "seeds": f"{seeds[0]}-{seeds[-1]} ({len(seeds)})" if seeds else "none",
            "failed": [job_label(r) for r in rows if not r.get("error") and not r["passed"]],
            "errors": [f"{r['file']} seed {r['seed']}: {r['error']}" for r in rows if r.get("error")]}


#: Fields that name the code and the worker, not what the run did.
NOT_COMPARED = ("code", "run")


def job_label(row: dict) -> str:
    """A row's job in words, for the lists of failures and differences."""
    return f"{row['file']} seed {row['seed']} {row.get('fault') or ''} noise {row['noise']}"


def mean_lag(rows: list[dict]) -> float | None:
    lags = [lag for r in rows for lag in (r.get("lag_s") or []) if lag is not None]
    return sum(lags) / len(lags) if lags else None


def compare(rows: list[dict], old: list[dict]) -> dict:
    """`rows` against `old`, job by job (the module doc)."""
    before = {key_of(r): r for r in old}
    matched = [(r, before[key_of(r)]) for r in rows if key_of(r) in before]
    same = lags_only = 0
    other = []
    for new, was in matched:
        fields = sorted(k for k in set(new) | set(was) if k not in NOT_COMPARED and new.get(k) != was.get(k))
        if not fields:
            same += 1
        elif fields == ["lag_s"]:
            lags_only += 1
        else:
            other.append(f"{job_label(new)}: " + ", ".join(fields))
    lag = [mean_lag([n for n, _ in matched]), mean_lag([w for _, w in matched])]
    return {"matched": len(matched), "only_here": len(rows) - len(matched), "same": same,
            "lags_only": lags_only, "other": other,
            "mean_lag_s": [None if x is None else round(x, 3) for x in lag]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path, help="sweep results folders (--out)")
    parser.add_argument("--against", nargs="+", type=Path, default=None, metavar="OLD",
                        help="compare the rows, job by job, with those of these folders")
    parser.add_argument("--json", action="store_true", help="print the provenance and the table as JSON")
    args = parser.parse_args()
    rows = rows_of(args.folders)
    if not rows:
        raise SystemExit("no rows in " + ", ".join(map(str, args.folders)))
    table, made = markdown(rows), provenance(rows)
    if args.against:
        made["against"] = compare(rows, rows_of(args.against))
    if args.json:
        print(json.dumps({**made, "table": table}, indent=1))
        return
    print("\n".join(table))
    print(f"\n{made['rows']} rows, seeds {made['seeds']}, code {', '.join(made['codes'])}")
    for line in made["failed"]:
        print("failed:", line)
    for line in made["errors"]:
        print("error:", line)
    if args.against:
        c = made["against"]
        lag = " against ".join("-" if x is None else f"{x:.3f} s" for x in c["mean_lag_s"])
        print(f"\nagainst {', '.join(map(str, args.against))}: {c['matched']} jobs in both ({c['only_here']} only here): "
              f"{c['same']} the same field for field, {c['lags_only']} differ only in lags, {len(c['other'])} otherwise; "
              f"mean lag a step {lag}")
        for line in c["other"]:
            print("differs:", line)


if __name__ == "__main__":
    main()
