"""The PyBullet world: bodies from urdf/, the simulated human, the robot arm, the bear and the
overhead camera. Knows nothing of models or viewer (DESIGN.md): it gives snapshots and
camera frames, and takes commands."""

import os as _os
import sys as _sys


def _flush_c_stdio() -> None:
    try:
        import ctypes

        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):  # pragma: no cover - no libc to flush
        pass


def _import_pybullet_quietly() -> None:
    """PyBullet's C module prints its build time on import, which would corrupt
    the one JSON object a `--json` verb prints: import it once with stdout pointed away
    (and C's stdout buffer flushed while it still is)."""
    if "pybullet" in _sys.modules:
        return
    _sys.stdout.flush()
    _sys.stderr.flush()
    saved = {fd: _os.dup(fd) for fd in (1, 2)}
    try:
        with open(_os.devnull, "w") as null:
            for fd in saved:
                _os.dup2(null.fileno(), fd)
            import pybullet  # noqa: F401

            _flush_c_stdio()
    finally:
        for fd, copy in saved.items():
            _os.dup2(copy, fd)
            _os.close(copy)


_import_pybullet_quietly()
