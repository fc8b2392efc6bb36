"""Errors every layer raises for bad input, and the exit status each maps to.

DESIGN.md: exit 0 ok, 1 a check failed, 2 bad input (a message naming the file, the field
and what was expected). A `BadInput` is never a traceback at the command line.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

EXIT_OK = 0
EXIT_CHECK_FAILED = 1
EXIT_BAD_INPUT = 2


@dataclass(frozen=True)
class Problem:
    """One thing wrong with an input: where (`field`, dotted; `line` of the file where known)
    and what was expected."""

    field: str
    expected: str
    got: str | None = None
    line: int | None = None

    def __str__(self) -> str:
        tail = f", got {self.got}" if self.got is not None else ""
        where = f"{self.field}: " if self.field else ""
        line = f"line {self.line}: " if self.line is not None else ""
        return f"{line}{where}expected {self.expected}{tail}"

    def to_dict(self) -> dict:
        return {"field": self.field, "expected": self.expected, "got": self.got, "line": self.line}


class BadInput(Exception):
    """Bad input from a user: a file, a command-line argument or a browser command.

    `source` names the file (or the argument / command) and `problems` each field at fault.
    Library code names its own parameters, never a command-line flag: `BadInput("workers",
    ...)` for a bad `workers=`, and `` `force` `` (in backquotes) where a message points to
    another parameter. The command line turns those names into its flags in one place
    (`for_flags`, applied by `testbed.cli`), so `workers` reads `--jobs` there.
    """

    def __init__(self, source: str | Path, problems: list[Problem] | Problem | str):
        if isinstance(problems, str):
            problems = [Problem("", problems)]
        elif isinstance(problems, Problem):
            problems = [problems]
        self.source = str(source)
        self.problems: list[Problem] = list(problems)
        super().__init__(self.message)

    @property
    def message(self) -> str:
        if len(self.problems) == 1:
            return f"{self.source}: {self.problems[0]}"
        lines = [f"{self.source}: {len(self.problems)} problems"]
        lines += [f"  - {p}" for p in self.problems]
        return "\n".join(lines)

    def for_flags(self, flags: Mapping[str, str]) -> BadInput:
        """The same error as the command line says it: a source that is a parameter named in
        `flags` (parameter -> flag, `{"workers": "--jobs"}`) becomes the flag, and so does each
        `` `parameter` `` in a problem's text. Itself when nothing is renamed."""
        if not flags:
            return self
        named = re.compile(r"`(" + "|".join(re.escape(k) for k in sorted(flags, key=len, reverse=True)) + r")`")

        def say(text: str | None) -> str | None:
            return named.sub(lambda m: flags[m.group(1)], text) if text else text

        problems = [dataclasses.replace(p, expected=say(p.expected), got=say(p.got)) for p in self.problems]
        source = flags.get(self.source, self.source)
        if source == self.source and problems == self.problems:
            return self
        return BadInput(source, problems)


class CheckFailed(Exception):
    """A check the user asked for did not hold (exit 1), e.g. a scenario step mismatched."""
