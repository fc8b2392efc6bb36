"""Helpers every verb shares: --json output, task and seed arguments, output paths."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from testbed.errors import BadInput, Problem


def add_json(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of a summary")


def add_task(parser: argparse.ArgumentParser, default: str | None = None) -> None:
    parser.add_argument("--task", default=default, required=default is None,
                        help="a task name (a folder of tasks/) or a path to a task file")
    parser.add_argument("--seed", type=int, default=0, help="seed of every random draw (default 0)")
    flag_aliases(parser, name_or_path="task")


def flag_aliases(parser: argparse.ArgumentParser, **aliases: str) -> None:
    """Where a library parameter is not named as the verb's argument: `workers="jobs"` makes
    a `BadInput("workers", ...)` from the library read `--jobs` (testbed.cli `flags`). An
    argument's own name needs no alias (`backend` is `--backend` already)."""
    parser.set_defaults(flag_aliases={**(parser.get_default("flag_aliases") or {}), **aliases})


def emit(args: argparse.Namespace, document: dict, lines: list[str]) -> None:
    """Print one JSON object with --json, else the human summary."""
    if getattr(args, "json", False):
        print(json.dumps(document))
    else:
        print("\n".join(lines))


def output_file(path: str, argument: str = "--out") -> Path:
    out = Path(path)
    if out.parent and not out.parent.exists():
        raise BadInput(argument, Problem("", "a file in an existing folder", str(out)))
    return out


def output_dir(path: str, argument: str = "--out") -> Path:
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise BadInput(argument, Problem("", "a folder (it is created if missing)", f"{out} is a file"))
    out.mkdir(parents=True, exist_ok=True)
    return out

