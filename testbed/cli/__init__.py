"""The `testbed` command line: one module per verb in this package.

Each verb module defines `register(subparsers)`, which adds its parser and sets
`func(args) -> int` as the handler; `VERBS` lists them, so that a command imports only its own
verb's module (and a verb imports heavy libraries inside the function that needs them). Verbs
print a human summary by default and one JSON object with `--json`; exit 0 ok, 1 a check
failed, 2 bad input (DESIGN.md).
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys

from testbed.errors import EXIT_BAD_INPUT, EXIT_CHECK_FAILED, BadInput, CheckFailed

#: Every verb and its one-line help. `testbed --help` lists them from here without importing
#: any verb; a command imports only the module of its own verb (tests check the two agree).
VERBS = {
    "act": "run human actions in a task's scene, a frame after each",
    "evaluate": "intention models compared: next action, wrong steps, a leaderboard",
    "gestures": "gesture CNNs: train, eval, classify",
    "hbkn": "HBKN intention reading: replay actions, recognise behaviours",
    "irl": "linear-programming inverse RL (eq. 4) on an MDP file",
    "policy": "the intention model's policy for a task (Table 3)",
    "render": "write one overhead camera frame of a task's scene",
    "run": "the main job: the full tabletop scene, live in the browser",
    "scenario": "run scripted scenarios in the real scene, headless",
    "sweep": "scenarios over seeds and perception noise: pass rates, on Ray or here",
    "task": "author a task: new, validate, record, compile, diagram, preview",
    "view": "serve a task's live scene to browsers (viser)",
}

#: The reader of stdout went away (`testbed ... | head`): the status of a Unix tool that
#: SIGPIPE ended, 128 + 13.
EXIT_BROKEN_PIPE = 141


def build_parser(verb: str | None = None) -> argparse.ArgumentParser:
    """The parser; the named verb's own arguments are loaded (all of them with "*")."""
    parser = argparse.ArgumentParser(prog="testbed", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="verb", metavar="VERB")
    subparsers.required = True
    for name, text in VERBS.items():
        if verb in (name, "*"):
            importlib.import_module(f"{__name__}.{name}").register(subparsers)
        else:
            subparsers.add_parser(name, help=text)
    return parser


def _verb(argv: list[str]) -> str | None:
    """The verb of a command line: its first word that is not an option."""
    return next((a for a in argv if not a.startswith("-")), None)


def main(argv: list[str] | None = None) -> int:
    try:
        return _run(argv)
    except BrokenPipeError:
        return _reader_gone()


def _run(argv: list[str] | None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(_verb(argv))
    args = parser.parse_args(argv)
    try:
        status = int(args.func(args) or 0)
        sys.stdout.flush()  # a closed pipe shows up here, not at the interpreter's exit
        return status
    except BadInput as err:
        _report(args, "bad_input", err.for_flags(flags(parser, args)).message)
        return EXIT_BAD_INPUT
    except CheckFailed as err:
        _report(args, "check_failed", str(err))
        return EXIT_CHECK_FAILED
    except KeyboardInterrupt:
        return 130


def flags(parser: argparse.ArgumentParser, args: argparse.Namespace) -> dict[str, str]:
    """Library parameter -> what this command line calls it, for `BadInput.for_flags`: each
    argument of the verb that ran (its parser and the subverb's, `dest` -> `--flag`, a
    positional by its metavar), then the aliases the verb declared where a parameter and its
    flag differ (`_common.flag_aliases`: `workers` -> the argument `jobs`, so `--jobs`)."""
    out: dict[str, str] = {}
    while parser is not None:
        chosen = None
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                chosen = action.choices.get(getattr(args, action.dest, None) or "")
            elif action.option_strings:
                out[action.dest] = max(action.option_strings, key=len)
            elif action.dest is not argparse.SUPPRESS:
                out[action.dest] = action.metavar if isinstance(action.metavar, str) else action.dest
        parser = chosen
    aliases = getattr(args, "flag_aliases", None) or {}
    return out | {parameter: out.get(argument, argument) for parameter, argument in aliases.items()}


def _reader_gone() -> int:
    """End quietly, as Unix tools do when the reader of their output is gone: what is still
    buffered for stdout goes nowhere (not into a traceback at exit)."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)
    return EXIT_BROKEN_PIPE


def _report(args: argparse.Namespace, kind: str, message: str) -> None:
    """The error on stderr, and as one JSON object on stdout with `--json` (if anyone reads it:
    the exit status says what happened either way)."""
    print(f"testbed {args.verb}: {message}", file=sys.stderr)
    if getattr(args, "json", False):
        try:
            print(json.dumps({"error": kind, "message": message}), flush=True)
        except BrokenPipeError:
            _reader_gone()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
