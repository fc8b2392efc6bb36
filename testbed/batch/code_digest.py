"""The digest of the code that makes a batch run's rows: every file of the `testbed` package.

A row of a sweep, an evaluation or a recording depends on more than its job (the scenario and
task files, the seed): on the code that ran it, the perception weights it read frames with
(`perception/weights/`) and the data the models ship with (`hbkn/data/`). `code_digest()` is
a sha256 over every file of the package (its path relative to the package and its bytes, in
the order of the paths; `__pycache__` left out), cut to 16 hex digits. A row carries it as
`code`, beside the digest of its input files, so a results folder resumed after a change of
the code is refused rather than mixed with rows of the new code.

It is the code of the process that writes the rows (the workers of one machine import the
same files). Reading the package's two megabytes takes a few milliseconds, and is done once a
process (`functools.cache`).
"""

from __future__ import annotations

import functools
import hashlib
from collections.abc import Iterable
from pathlib import Path

#: The package whose files are hashed: the folder above this one (`testbed/`).
PACKAGE = Path(__file__).resolve().parent.parent
LENGTH = 16


def package_files(root: Path = PACKAGE) -> list[Path]:
    """Every file of the package but compiled bytecode, sorted by its path under `root`."""
    files = [p for p in root.rglob("*") if p.is_file() and "__pycache__" not in p.relative_to(root).parts
             and p.suffix != ".pyc"]
    return sorted(files, key=lambda p: p.relative_to(root).as_posix())


def digest_of(root: Path) -> str:
    """The digest of the files under `root`: each one's relative path, its size and its bytes."""
    h = hashlib.sha256()
    for path in package_files(root):
        data = path.read_bytes()
        h.update(path.relative_to(root).as_posix().encode() + b"\0" + str(len(data)).encode() + b"\0")
        h.update(data)
    return h.hexdigest()[:LENGTH]


@functools.cache
def code_digest() -> str:
    """The digest of this process's `testbed` package (computed once)."""
    return digest_of(PACKAGE)


def made_by(codes: Iterable[str | None]) -> str:
    """What made rows of other code, for a refusal's message: the digests they name, or that
    they name none (rows from before rows named their code)."""
    codes = list(codes)
    named = sorted({c for c in codes if c is not None})
    if not named:
        return "no code digest (made before rows named their code)"
    return "other code: " + ", ".join(named) + (", and rows naming none" if None in codes else "")
