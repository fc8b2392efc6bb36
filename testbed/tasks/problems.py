"""Pydantic's validation errors as `Problem`s: 'field: expected ..., got ...'.

Every typed file (a task, an intention scenario, a bear scenario) is validated by pydantic
first; this turns each of its errors into a problem that names the field the way the loaders
do (`trials[0].expect.intention`), ready for `lines.locate` to add its line.
"""

from __future__ import annotations

from typing import Any

from testbed.errors import Problem


def problem_of(error: dict[str, Any]) -> Problem:
    """One pydantic error (an item of `ValidationError.errors()`) as a Problem."""
    loc = dotted(error["loc"])
    kind, msg = error["type"], error["msg"]
    if kind == "missing":
        return Problem(loc, "this field (it is required)")
    if kind in ("extra_forbidden", "unexpected_keyword_argument"):
        return Problem(loc, "no such field here (misspelt?)", repr(error.get("input")))
    expected = msg[0].lower() + msg[1:] if msg else kind
    expected = expected.replace("input should be ", "")
    return Problem(loc, expected, repr(error.get("input")))


def dotted(loc: tuple) -> str:
    """Pydantic's location of an error as a field name: ('trials', 0, 'steps') -> trials[0].steps."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part in ("function-after", "function-plain", "tagged-union") or "[" in str(part):
            continue  # pydantic's union branch names
        else:
            out += ("." if out else "") + str(part)
    return out
