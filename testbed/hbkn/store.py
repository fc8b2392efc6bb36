"""Saved HBKNs: one JSON file per participant and object, `<root>/<participant>/<object>.json`.

Fig. 3(a) loads HBKN(HIO) when one was learned before and creates the initial one otherwise;
Fig. 3(b) loads the learned HBKNs of every perceived object. This module is that memory.

Rules:
- writes are atomic: the JSON goes to a temporary file in the same folder, is flushed to disk,
  then `os.replace`d over the target, so a crash leaves the old file or the new one, never half;
- a file that does not parse or validate is a `BadInput` naming the file and the field;
- a corrupt file is never overwritten silently: `save` refuses unless `replace_corrupt=True`,
  and even then the corrupt file is first moved aside to `<name>.corrupt` (or `.corrupt.N`).
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import tempfile
from pathlib import Path

from testbed.errors import BadInput, Problem
from testbed.hbkn.network import FILE_FORMAT, FILE_VERSION, HBKN

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")


def check_name(kind: str, name: str) -> str:
    """A participant or object name usable as one path component (no separators, no '..')."""
    if not isinstance(name, str) or not _NAME.match(name) or ".." in name:
        raise BadInput(
            kind,
            Problem(kind, "a name of 1-64 letters, digits, '_', '-' or '.', starting with a letter or digit", repr(name)),
        )
    return name


def read_hbkn(path: str | Path, participant: str | None = None, obj: str | None = None) -> HBKN:
    """Load one HBKN file; `BadInput` (naming the file and field) for anything wrong with it.

    With `participant` / `obj`, the file's own fields must name the same participant and object
    (a file copied to the wrong place is as wrong as a corrupt one).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise BadInput(path, Problem("", "an existing HBKN file", "no such file")) from None
    except (OSError, UnicodeDecodeError) as err:
        raise BadInput(path, Problem("", "a readable UTF-8 JSON file", str(err))) from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise BadInput(path, Problem(f"(line {err.lineno}, column {err.colno})", "valid JSON", err.msg)) from None
    if not isinstance(data, dict):
        raise BadInput(path, Problem("", "a JSON object holding an HBKN", type(data).__name__))
    problems: list[Problem] = []
    if data.get("format") != FILE_FORMAT:
        problems.append(Problem("format", repr(FILE_FORMAT), repr(data.get("format"))))
    if data.get("version") != FILE_VERSION:
        problems.append(Problem("version", str(FILE_VERSION), repr(data.get("version"))))
    for key, want in (("participant", participant), ("object", obj)):
        got = data.get(key)
        if not isinstance(got, str):
            problems.append(Problem(key, "a string", repr(got)))
        elif want is not None and got != want:
            problems.append(Problem(key, repr(want), repr(got)))
    if problems:
        raise BadInput(path, problems)
    return HBKN.from_dict(data, str(path))


def write_hbkn(path: str | Path, hbkn: HBKN, participant: str, obj: str) -> Path:
    """Atomically write one HBKN file (temp file in the same folder, fsync, os.replace)."""
    path = Path(path)
    document = {
        "format": FILE_FORMAT,
        "version": FILE_VERSION,
        "participant": participant,
        "object": obj,
        **hbkn.to_dict(),
    }
    text = json.dumps(document, indent=1) + "\n"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as err:
        raise BadInput(path, Problem("", "a writable folder", str(err))) from None
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except OSError as err:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise BadInput(path, Problem("", "a writable file", str(err))) from None
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path


class HBKNStore:
    """The folder of learned HBKNs, addressed by (participant, object)."""

    def __init__(self, root: str | Path):
        self.root = Path(root)

    def path(self, participant: str, obj: str) -> Path:
        return self.root / check_name("participant", participant) / f"{check_name('object', obj)}.json"

    def exists(self, participant: str, obj: str) -> bool:
        return self.path(participant, obj).is_file()

    def load(self, participant: str, obj: str) -> HBKN:
        """The saved HBKN; `BadInput` when it is missing or corrupt."""
        return read_hbkn(self.path(participant, obj), participant, obj)

    def load_or_initial(self, participant: str, obj: str) -> tuple[HBKN, bool]:
        """Fig. 3(a): the learned HBKN(obj) if one exists, else the initial one; and which.

        A corrupt saved file is an error here too, not a silent fresh start.
        """
        if self.exists(participant, obj):
            return self.load(participant, obj), True
        return HBKN.initial(), False

    def save(self, hbkn: HBKN, participant: str, obj: str, *, replace_corrupt: bool = False) -> Path:
        """Write HBKN(obj) for a participant. Refuses to replace a corrupt file unless told to.

        With `replace_corrupt=True` the corrupt file is moved aside (never deleted) first.
        """
        path = self.path(participant, obj)
        if path.exists():
            try:
                read_hbkn(path, participant, obj)
            except BadInput as err:
                if not replace_corrupt:
                    raise BadInput(
                        path,
                        Problem(
                            err.problems[0].field,
                            "a valid HBKN file before it is overwritten (it is corrupt: "
                            f"{err.problems[0]}); save with replace_corrupt=True to move it aside",
                        ),
                    ) from None
                _move_aside(path)
        return write_hbkn(path, hbkn, participant, obj)


def _move_aside(path: Path) -> Path:
    target = path.with_name(path.name + ".corrupt")
    n = 1
    while target.exists():
        target = path.with_name(f"{path.name}.corrupt.{n}")
        n += 1
    os.replace(path, target)
    return target
