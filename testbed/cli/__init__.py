"""The `testbed` command line: one module per verb in this package.

Each verb module defines `register(subparsers)`, which adds its parser and sets
`func(args) -> int` as the handler. Verbs print a human summary by default and one JSON
object with `--json`; exit 0 ok, 1 a check failed, 2 bad input (DESIGN.md).
"""

from __future__ import annotations

import argparse
import importlib
import json
import pkgutil
import sys

from testbed.errors import EXIT_BAD_INPUT, EXIT_CHECK_FAILED, BadInput, CheckFailed


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="testbed", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="verb", metavar="VERB")
    subparsers.required = True
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        register = getattr(module, "register", None)
        if register is not None:
            register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except BadInput as err:
        _report(args, "bad_input", err.message)
        return EXIT_BAD_INPUT
    except CheckFailed as err:
        _report(args, "check_failed", str(err))
        return EXIT_CHECK_FAILED
    except KeyboardInterrupt:
        return 130


def _report(args: argparse.Namespace, kind: str, message: str) -> None:
    if getattr(args, "json", False):
        print(json.dumps({"error": kind, "message": message}))
    print(f"testbed {args.verb}: {message}", file=sys.stderr)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
