"""One writer per results folder: a lock file that a batch run holds while it writes.

Two sweeps on one `--out` would both run every job and both append to one results file. A run
takes `hold(lock)` before it reads what is on file and keeps it until it ends (normally, by
an error, or by Ctrl-C): the lock is a small JSON file (`Holder`: pid, host, start time,
command line) created with `O_CREAT | O_EXCL`, so of two processes exactly one creates it. The
other is refused with a `BadInput` naming the process that holds it.

A lock whose process has died (this host, and `os.kill(pid, 0)` finds no such process) is
taken over, with a notice: an interrupted run that could not clean up (killed, or its machine
rebooted) does not keep its folder locked. A lock from another host cannot be checked from
here: it is refused, saying which file to remove if that process is gone.
"""

from __future__ import annotations

import json
import os
import shlex
import socket
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from pathlib import Path

from testbed.errors import BadInput, Problem

#: The lock of a results folder (`testbed sweep --out`, `testbed evaluate --out`).
NAME = ".lock"

#: Tries at taking a lock that other processes are taking over or releasing at the same moment.
TRIES = 20


@dataclass(frozen=True)
class Holder:
    """Who holds a lock: written into the lock file, read back by whoever finds it taken."""

    pid: int
    host: str
    started: str  # local time, ISO 8601
    command: str

    @classmethod
    def me(cls, command: str | None = None) -> Holder:
        return cls(os.getpid(), socket.gethostname(), time.strftime("%Y-%m-%dT%H:%M:%S%z"),
                   command if command is not None else shlex.join(sys.argv))

    def alive(self) -> bool:
        """Whether its process still runs (asked of this host only: see `here`)."""
        try:
            os.kill(self.pid, 0)
        except ProcessLookupError:
            return False
        except PermissionError:
            return True  # there is such a process, another user's
        return True

    @property
    def here(self) -> bool:
        return self.host == socket.gethostname()

    def __str__(self) -> str:
        return f"process {self.pid} on {self.host}, since {self.started}: {self.command}"


def lock_of(folder: Path) -> Path:
    """The lock file of a results folder."""
    return Path(folder) / NAME


def read_holder(lock: Path) -> Holder | None:
    """The holder a lock file names; None where there is no file, or it is not (yet) one."""
    try:
        doc = json.loads(lock.read_text())
        return Holder(int(doc["pid"]), str(doc["host"]), str(doc["started"]), str(doc["command"]))
    except (FileNotFoundError, json.JSONDecodeError, KeyError, TypeError, ValueError):
        return None


def _notice(text: str) -> None:
    print(text, file=sys.stderr)


@contextmanager
def hold(lock: Path, command: str | None = None,
         notice: Callable[[str], None] = _notice) -> Iterator[Holder]:
    """Hold `lock` (its folder is made if missing) for the body of the `with`; removed at the
    end, whatever ends it. A lock another live process holds is a `BadInput` naming it; one of
    a dead process of this host is taken over, saying so through `notice`."""
    lock = Path(lock)
    lock.parent.mkdir(parents=True, exist_ok=True)
    me = Holder.me(command)
    _take(lock, me, notice)
    try:
        yield me
    finally:
        if read_holder(lock) == me and os.getpid() == me.pid:  # a forked child leaves it to its parent
            lock.unlink(missing_ok=True)


def _take(lock: Path, me: Holder, notice: Callable[[str], None]) -> None:
    for _ in range(TRIES):
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            pass
        else:
            with os.fdopen(fd, "w") as f:
                f.write(json.dumps(asdict(me)) + "\n")
            return
        holder = read_holder(lock)
        if holder is None:  # being written this moment, or just released: look again
            if lock.exists() and _unreadable_for_a_while(lock):
                raise BadInput(lock, Problem("", "a lock file naming the process that writes this folder "
                                                 f"(if no run is writing it, remove {lock})", "a file that names none"))
            continue
        if holder.here and not holder.alive():
            if _remove_stale(lock, holder):
                notice(f"{lock}: took over the lock of process {holder.pid}, which is no longer running "
                       f"(started {holder.started}: {holder.command})")
            continue
        where = "" if holder.here else (f"; it is on another host, so it cannot be checked from here: if that "
                                        f"process is gone, remove {lock}")
        raise BadInput(lock, Problem("", "a results folder no other process is writing (wait for it to end, "
                                         "or give another `out`)", f"held by {holder}{where}"))
    raise BadInput(lock, Problem("", "a lock that stays put long enough to take", f"changing hands {TRIES} times"))


def _unreadable_for_a_while(lock: Path, seconds: float = 1.0) -> bool:
    """A lock file that names no holder for `seconds` was left half-written, not being written."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        time.sleep(0.05)
        if not lock.exists() or read_holder(lock) is not None:
            return False
    return True


def _remove_stale(lock: Path, stale: Holder) -> bool:
    """Remove the lock of a dead process, and only that one: it is renamed away first (one
    process wins the rename), and put back if what was moved turns out to be a live
    successor's (another process took it over between our reading and our rename)."""
    moved = lock.with_name(f"{lock.name}.{os.getpid()}.stale")
    try:
        os.rename(lock, moved)
    except FileNotFoundError:
        return False
    if read_holder(moved) == stale:
        moved.unlink(missing_ok=True)
        return True
    try:
        os.link(moved, lock)  # put the successor's lock back, unless yet another has taken it
    except FileExistsError:
        pass
    moved.unlink(missing_ok=True)
    return False
