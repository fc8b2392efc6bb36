"""The one job loop every backend shares: hand out jobs, time them, retry the dead, report.

A pool (serial, processes, Ray) keeps at most `capacity` jobs running and tells, per ticket,
what happened: `done` (the function's value), `raised` (its error), `died` (its worker went
away mid-job) or `timeout` (a pool that times its own jobs: the serial one). `run_jobs` hands
out the jobs, kills a job that runs past `timeout` seconds (counted from when a worker was
given it), gives a job whose worker died one more try, and yields exactly one `Outcome` per
job, in the order they finish.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any, Protocol

from testbed.errors import BadInput, Problem

BACKENDS = ("serial", "processes", "ray")

#: A job whose worker died is given this many more tries (the issue: "retried once").
RETRIES = 1


@dataclass(frozen=True)
class Event:
    """What a pool saw happen to one ticket."""

    ticket: int
    kind: str  # "done", "raised", "died" or "timeout"
    payload: Any = None  # the value (done) or what went wrong (text)
    worker: str = ""  # host:pid of the worker, where known


@dataclass(frozen=True)
class Outcome:
    """One job's end: its value, or the error that stopped it."""

    job: Any
    value: Any = None
    error: str | None = None
    attempts: int = 1
    seconds: float = 0.0  # wall time of its last attempt, from hand-out to result
    worker: str = ""

    @property
    def ok(self) -> bool:
        return self.error is None


class Pool(Protocol):
    capacity: int

    def submit(self, ticket: int, fn: Callable, job: Any) -> None: ...

    def wait(self, timeout: float) -> list[Event]: ...

    def kill(self, ticket: int) -> None: ...

    def close(self) -> None: ...


def run_jobs(pool: Pool, fn: Callable, jobs: Iterable, timeout: float | None = None,
             retries: int = RETRIES) -> Iterator[Outcome]:
    """`fn` over `jobs` on `pool`: one Outcome per job, as each finishes. The pool is closed
    at the end, and when the caller stops early (an interrupt): no worker is left running."""
    pending: deque[tuple[Any, int]] = deque((job, 1) for job in jobs)
    running: dict[int, tuple[Any, int, float]] = {}  # ticket -> job, attempt, handed out at
    tickets = iter(range(1 << 62))
    try:
        while pending or running:
            while pending and len(running) < max(1, pool.capacity):
                job, attempt = pending.popleft()
                ticket = next(tickets)
                running[ticket] = (job, attempt, time.monotonic())
                pool.submit(ticket, fn, job)
            now = time.monotonic()
            wait = 1.0
            if timeout is not None:
                wait = min(wait, max(0.0, min(t0 + timeout for _, _, t0 in running.values()) - now))
            for event in pool.wait(wait):
                if event.ticket not in running:
                    continue  # a killed job's late word
                job, attempt, t0 = running.pop(event.ticket)
                seconds = time.monotonic() - t0
                if event.kind == "done":
                    yield Outcome(job, event.payload, None, attempt, seconds, event.worker)
                elif event.kind == "died" and attempt <= retries:
                    pending.appendleft((job, attempt + 1))
                elif event.kind == "died":
                    yield Outcome(job, None, f"its worker died on each of {attempt} tries (last: {event.payload})",
                                  attempt, seconds, event.worker)
                elif event.kind == "timeout":
                    yield Outcome(job, None, _timed_out(timeout), attempt, seconds, event.worker)
                else:
                    yield Outcome(job, None, str(event.payload), attempt, seconds, event.worker)
            if timeout is not None:
                now = time.monotonic()
                for ticket in [t for t, (_, _, t0) in running.items() if now - t0 >= timeout]:
                    job, attempt, t0 = running.pop(ticket)
                    pool.kill(ticket)
                    yield Outcome(job, None, _timed_out(timeout), attempt, now - t0)
    finally:
        pool.close()


def _timed_out(timeout: float | None) -> str:
    return f"timed out: still running after {timeout:g} s (--job-timeout), its worker was killed"


def make_pool(backend: str, workers: int | None = None, timeout: float | None = None,
              address: str | None = None) -> Pool:
    """The pool of a backend: `serial` (this process), `processes` (this machine's cores, or
    `workers` of them), `ray` (a local Ray with this machine's cores, or the cluster at
    `address`; `workers` jobs at a time, default one per CPU of the cluster)."""
    if backend not in BACKENDS:
        raise BadInput("--backend", Problem("", f"one of {', '.join(BACKENDS)}", repr(backend)))
    if address is not None and backend != "ray":
        raise BadInput("--ray-address", Problem("", "--backend ray with it", f"--backend {backend}"))
    if workers is not None and workers < 0:
        raise BadInput("--jobs", Problem("", "a whole number of at least 1", str(workers)))
    if backend == "serial":
        from testbed.batch.local import SerialPool

        return SerialPool(timeout)
    if backend == "processes":
        import os

        from testbed.batch.local import ProcessPool

        return ProcessPool(workers or os.cpu_count() or 1)
    from testbed.batch.ray_pool import RayPool

    return RayPool(address, workers)


def record_runner(backend: str, address: str | None = None, timeout: float | None = None) -> Callable:
    """`run(fn, jobs, workers)` for `authoring.record.record`: its (job, outcome) pairs, with a
    job the backend could not finish as (job, what went wrong), as a failed trial is there."""

    def run(fn: Callable, jobs: list, workers: int) -> Iterator:
        pool = make_pool(backend, workers or None, timeout, address)
        for outcome in run_jobs(pool, fn, jobs, timeout):
            yield outcome.value if outcome.ok else (outcome.job, outcome.error)

    return run
