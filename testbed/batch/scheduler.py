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
from typing import Any

from testbed.batch.pool import Pool

#: A job whose worker died is given this many more tries (the issue: "retried once").
RETRIES = 1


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
