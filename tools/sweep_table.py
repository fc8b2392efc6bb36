"""README's pass-rate table from sweep folders: one row per scenario, one column per condition.

    python tools/sweep_table.py sweeps/faults sweeps/noise10 [--json]

Reads each folder's `results.jsonl` (rows of `testbed sweep`), sums them up with
`testbed.sweep.summary` (the same cells as the sweep's own summary), and prints a Markdown
table: a cell is `passed/runs` (with `, N errors` where some runs did not finish), a column is
a condition (an image fault and its level, or a reading-noise rate), the last rows are every
scenario pooled and the mean lag a step. It also says which code made the rows (their `code`
digests) and which seeds they hold, so a table is not quoted from a mix without saying so.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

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
            "failed": [f"{r['file']} seed {r['seed']} {r.get('fault') or ''} noise {r['noise']}"
                       for r in rows if not r.get("error") and not r["passed"]],
            "errors": [f"{r['file']} seed {r['seed']}: {r['error']}" for r in rows if r.get("error")]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path, help="sweep results folders (--out)")
    parser.add_argument("--json", action="store_true", help="print the provenance and the table as JSON")
    args = parser.parse_args()
    rows = rows_of(args.folders)
    if not rows:
        raise SystemExit("no rows in " + ", ".join(map(str, args.folders)))
    table, made = markdown(rows), provenance(rows)
    if args.json:
        print(json.dumps({**made, "table": table}, indent=1))
        return
    print("\n".join(table))
    print(f"\n{made['rows']} rows, seeds {made['seeds']}, code {', '.join(made['codes'])}")
    for line in made["failed"]:
        print("failed:", line)
    for line in made["errors"]:
        print("error:", line)


if __name__ == "__main__":
    main()
