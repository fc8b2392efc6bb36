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


def write_png(path: Path, rgb) -> None:
    import cv2

    if not cv2.imwrite(str(path), rgb[:, :, ::-1]):
        raise BadInput("--out", Problem("", "a writable .png path", str(path)))
