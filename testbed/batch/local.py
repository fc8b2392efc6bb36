"""The two backends of one machine: this process (`serial`) and worker processes (`processes`).

`ProcessPool` keeps its own spawned workers, one pipe each, rather than a
`multiprocessing.Pool`: a pool's worker that dies takes its job with it unnoticed (the map
never ends), and a `concurrent.futures` pool breaks as a whole. Here a worker that dies is seen
by its process sentinel and replaced, so its job can be retried on another, and a job past its
time is ended by killing just its worker.
"""

from __future__ import annotations

import os
import signal
import socket
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from testbed.batch.pool import Event


def worker_name() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


def call(fn: Callable, job: Any) -> tuple[str, Any, str]:
    """Run one job where it landed: ("done", value, worker) or ("raised", error, worker)."""
    try:
        return "done", fn(job), worker_name()
    except BaseException as err:  # noqa: BLE001 - a job's failure is its outcome, not the worker's end
        return "raised", f"{type(err).__name__}: {err}", worker_name()


IMPORT_GRACE_S = 0.05
"""A serial job's alarm that lands in an import tries again this much later."""


def _importing(frame) -> bool:
    """Whether the interrupted code is a module being imported (an import's frames are
    importlib's): an exception raised there may cross a C++ extension's own imports (torch's,
    through pybind11), which aborts the process instead of unwinding it."""
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


class _JobTimeout(BaseException):
    """Raised in the serial job that ran past its time (a BaseException, so that a job which
    reports its own errors does not swallow it)."""


class SerialPool:
    """Each job in this process, one at a time, when the scheduler waits. A job past its time
    is interrupted by an alarm (in the main thread; elsewhere it runs to its end), once any
    import it is in has finished (`_importing`)."""

    capacity = 1

    def __init__(self, timeout: float | None = None):
        self.timeout = timeout
        self.queue: list[tuple[int, Callable, Any]] = []

    def submit(self, ticket: int, fn: Callable, job: Any) -> None:
        self.queue.append((ticket, fn, job))

    def wait(self, timeout: float) -> list[Event]:
        events = []
        while self.queue:
            ticket, fn, job = self.queue.pop(0)
            events.append(self._run(ticket, fn, job))
        return events

    def _run(self, ticket: int, fn: Callable, job: Any) -> Event:
        alarm = self.timeout is not None and threading.current_thread() is threading.main_thread()
        running = [True]

        def expire(signum, frame):
            if not running[0]:  # not once the job has returned
                return
            if _importing(frame):  # raised in an import, it can cross C++ (torch's) and abort
                signal.setitimer(signal.ITIMER_REAL, IMPORT_GRACE_S)
                return
            raise _JobTimeout()

        if alarm:
            previous = signal.signal(signal.SIGALRM, expire)
            signal.setitimer(signal.ITIMER_REAL, self.timeout)
        try:
            value = fn(job)
            running[0] = False
            return Event(ticket, "done", value, worker_name())
        except _JobTimeout:
            return Event(ticket, "timeout", None, worker_name())
        except KeyboardInterrupt:
            raise  # in this process an interrupt stops the whole run
        except BaseException as err:  # noqa: BLE001 - a job's failure is its outcome
            return Event(ticket, "raised", f"{type(err).__name__}: {err}", worker_name())
        finally:
            running[0] = False
            if alarm:
                signal.setitimer(signal.ITIMER_REAL, 0)
                signal.signal(signal.SIGALRM, previous)

    def kill(self, ticket: int) -> None:
        self.queue = [q for q in self.queue if q[0] != ticket]

    def close(self) -> None:
        self.queue.clear()


def serve(conn) -> None:
    """A worker process: run jobs from the pipe until told to stop (None) or the pipe closes.
    Interrupts are the parent's to handle: it ends the workers."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    while True:
        try:
            message = conn.recv()
        except (EOFError, OSError):
            return
        if message is None:
            return
        kind, payload, worker = call(*message)
        try:
            conn.send((kind, payload, worker))
        except (EOFError, OSError):
            return
        except Exception as err:  # noqa: BLE001 - a value that does not pickle is the job's failure
            conn.send(("raised", f"its result could not be sent back: {type(err).__name__}: {err}", worker))


@dataclass
class _Worker:
    process: Any
    conn: Any

    @property
    def name(self) -> str:
        return f"{socket.gethostname()}:{self.process.pid}"


class ProcessPool:
    """`workers` spawned processes (each imports what its jobs need and builds its own scene)."""

    def __init__(self, workers: int):
        import multiprocessing

        self.context = multiprocessing.get_context("spawn")
        self.capacity = max(1, workers)
        self.idle: list[_Worker] = []
        self.busy: dict[int, _Worker] = {}

    def _start(self) -> _Worker:
        parent, child = self.context.Pipe()
        process = self.context.Process(target=serve, args=(child,), daemon=True, name="testbed-worker")
        process.start()
        child.close()
        return _Worker(process, parent)

    def submit(self, ticket: int, fn: Callable, job: Any) -> None:
        while True:
            worker = self.idle.pop() if self.idle else self._start()
            try:
                worker.conn.send((fn, job))
                break
            except (EOFError, OSError):  # an idle worker that has gone: another one
                self._end(worker)
        self.busy[ticket] = worker

    def wait(self, timeout: float) -> list[Event]:
        from multiprocessing.connection import wait

        owner = {}
        for ticket, worker in self.busy.items():
            owner[worker.conn] = owner[worker.process.sentinel] = ticket
        if not owner:
            return []
        events, seen = [], set()
        for ready in wait(list(owner), timeout):
            ticket = owner[ready]
            if ticket in seen:
                continue
            seen.add(ticket)
            worker = self.busy.pop(ticket)
            try:
                if worker.conn.poll():
                    kind, payload, name = worker.conn.recv()
                    events.append(Event(ticket, kind, payload, name))
                    self.idle.append(worker)
                    continue
            except (EOFError, OSError):
                pass  # it died half-way through its answer
            worker.process.join(5)
            code = worker.process.exitcode
            self._end(worker)
            how = f"killed by signal {-code}" if code is not None and code < 0 else f"exit status {code}"
            events.append(Event(ticket, "died", f"worker {worker.name} ended mid-job ({how})", worker.name))
        return events

    def kill(self, ticket: int) -> None:
        worker = self.busy.pop(ticket, None)
        if worker is not None:
            self._end(worker)

    def _end(self, worker: _Worker) -> None:
        if worker.process.is_alive():
            worker.process.kill()
        worker.process.join(5)
        worker.conn.close()

    def close(self) -> None:
        for worker in self.idle:
            try:
                worker.conn.send(None)
            except (EOFError, OSError):
                pass
        for worker in self.idle:
            worker.process.join(5)
        for worker in [*self.idle, *self.busy.values()]:
            self._end(worker)
        self.idle, self.busy = [], {}

    def pids(self) -> dict[int, int]:
        """The process id working on each running ticket."""
        return {ticket: worker.process.pid for ticket, worker in self.busy.items()}
