"""What a pool is: the door every backend (serial, processes, Ray) meets, and what it reports.

A pool keeps at most `capacity` jobs running; `submit` starts one under a ticket, `wait`
returns an `Event` per ticket that ended (`done`: the function's value, `raised`: its error,
`died`: its worker went away mid-job, `timeout`: a pool that times its own jobs), `kill` ends
one, `close` ends them all. The bookkeeping (hand-out, retries, time limits) is the
scheduler's (`scheduler.run_jobs`), the same for every backend.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol


@dataclass(frozen=True)
class Event:
    """What a pool saw happen to one ticket."""

    ticket: int
    kind: str  # "done", "raised", "died" or "timeout"
    payload: Any = None  # the value (done) or what went wrong (text)
    worker: str = ""  # host:pid of the worker, where known


class Pool(Protocol):
    """A backend: serial and processes in `local`, Ray in `ray_pool`; made by `backends.make_pool`."""

    capacity: int

    def submit(self, ticket: int, fn: Callable, job: Any) -> None: ...

    def wait(self, timeout: float) -> list[Event]: ...

    def kill(self, ticket: int) -> None: ...

    def close(self) -> None: ...
