"""The Ray backend: a local Ray with this machine's cores, or a running cluster.

Ray is an optional extra (`pip install -e '.[ray]'`); it is imported here only, when a run
asks for it. Each job is one Ray task of one CPU (`local.call` with the job's function and
the job: a module-level function travels by name, the job as plain data). Ray's own task
retries are off: a task whose worker died comes back as `died`, and the scheduler gives it
its one more try, so that every backend counts tries the same way. A job past its time is
cancelled with `force`, which kills its worker process.

A local Ray (no address) binds to this machine's loopback address only: Ray's switch for
"no other machine will join" (`RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0`, set before Ray is
imported) makes it use 127.0.0.1 rather than the machine's network address; the same goes for
joining a cluster whose head is on this machine's loopback. No dashboard is started, and a
local Ray reports no usage statistics (`RAY_USAGE_STATS_ENABLED=0`).

An address is checked before Ray is asked to join it: Ray's own connect retries for minutes
against a port where no Ray head answers. The head's GCS speaks gRPC, so something must
accept a connection there and answer an HTTP/2 greeting with its settings frame.
"""

from __future__ import annotations

import ipaddress
import logging
import os
import socket
from collections.abc import Callable
from typing import Any

from testbed.batch.local import call
from testbed.batch.pool import Event
from testbed.errors import BadInput, Problem

#: How long the address check waits for the head to accept and to answer (seconds).
CONNECT_TIMEOUT = 5.0

#: The object store of a local Ray: jobs pass rows and recordings, not images.
LOCAL_OBJECT_STORE = 256 * 1024 * 1024

#: A Ray on this machine alone: on the loopback address (set before Ray is imported), and
#: sending no usage statistics anywhere.
LOCAL_RAY_ENV = {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0", "RAY_USAGE_STATS_ENABLED": "0"}

_H2_PREFACE = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + bytes([0, 0, 0, 4, 0, 0, 0, 0, 0])  # + empty SETTINGS
_EXPECTED = "the address of a running Ray head, HOST:PORT as `ray start --head` prints it (or auto)"


def local_ray_env() -> None:
    """Set `LOCAL_RAY_ENV` where the environment does not say otherwise (before importing Ray)."""
    for name, value in LOCAL_RAY_ENV.items():
        os.environ.setdefault(name, value)


def _bad(got: str) -> BadInput:
    return BadInput("address", Problem("", _EXPECTED, got))


def parse_address(address: str) -> tuple[str, int] | None:
    """(host, port) of an address, None for `auto`; BadInput when it is neither."""
    if address == "auto":
        return None
    if address.startswith("ray://"):
        raise _bad(f"{address!r} (a Ray Client address: give the head's HOST:PORT instead)")
    host, sep, port = address.rpartition(":")
    host = host.strip("[]")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise _bad(repr(address))
    return host, int(port)


def _is_loopback(host: str) -> bool:
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return host == "localhost"


def check_address(address: str) -> None:
    """BadInput unless a Ray head (a gRPC server) answers at the address, within seconds."""
    where = parse_address(address)
    if where is None or os.environ.get("RAY_USE_TLS", "0") not in ("", "0"):
        return  # auto is Ray's own look-up; a TLS head does not answer a plain greeting
    try:
        with socket.create_connection(where, timeout=CONNECT_TIMEOUT) as sock:
            sock.sendall(_H2_PREFACE)
            header = b""
            while len(header) < 9:
                chunk = sock.recv(9 - len(header))
                if not chunk:
                    break
                header += chunk
    except socket.timeout:
        raise _bad(f"{address}: no answer within {CONNECT_TIMEOUT:g} s") from None
    except OSError as err:
        raise _bad(f"{address}: nothing answers there ({err.strerror or err})") from None
    if len(header) < 9 or header[3] != 4:
        raise _bad(f"{address}: something answers, but not a Ray head (no gRPC greeting)")


def connect(address: str | None):
    """Ray, started locally (address None) or joined to the cluster at `address`. A Ray this
    process already runs (a test's, a notebook's) is used as it is. Returns (ray, started)."""
    if address is not None:
        check_address(address)
    where = parse_address(address) if address is not None else None
    if address is None or (where is not None and _is_loopback(where[0])):
        local_ray_env()
    try:
        import ray
    except ImportError:
        raise BadInput("backend", Problem("", "Ray installed for `backend` ray: pip install -e '.[ray]'",
                                            "no module named ray")) from None
    if ray.is_initialized():
        return ray, False
    options = dict(log_to_driver=False, logging_level=logging.WARNING, include_dashboard=False)
    try:
        if address is None:
            ray.init(address="local", num_cpus=os.cpu_count() or 1, object_store_memory=LOCAL_OBJECT_STORE,
                     **options)
        else:
            options.pop("include_dashboard")
            ray.init(address=address, **options)
    except (ConnectionError, RuntimeError, ValueError) as err:
        raise _bad(f"{address or 'a local Ray'}: {err}") from None
    return ray, True


class RayPool:
    """Jobs as Ray tasks; `workers` at a time, at most one per CPU of the cluster (its
    default): a job handed out starts at once, so its time counts from then."""

    def __init__(self, address: str | None = None, workers: int | None = None):
        self.ray, self.started = connect(address)
        self.remote = self.ray.remote(num_cpus=1, max_retries=0)(call)
        cpus = int(self.ray.cluster_resources().get("CPU", 1))
        self.capacity = max(1, min(workers or cpus, cpus))
        self.refs: dict[Any, int] = {}
        #: Where the jobs run: the head's address, the nodes alive and their CPUs.
        self.cluster = {"address": self.ray.get_runtime_context().gcs_address,
                        "nodes": sum(bool(n.get("Alive")) for n in self.ray.nodes()), "cpus": cpus,
                        "local": address is None}  # a Ray started for this run, not a cluster joined

    def submit(self, ticket: int, fn: Callable, job: Any) -> None:
        self.refs[self.remote.remote(fn, job)] = ticket

    def wait(self, timeout: float) -> list[Event]:
        if not self.refs:
            return []
        ready, _ = self.ray.wait(list(self.refs), num_returns=1, timeout=timeout)
        if ready:
            ready, _ = self.ray.wait(list(self.refs), num_returns=len(self.refs), timeout=0)
        events = []
        for ref in ready:
            events.append(self._event(self.refs.pop(ref), ref))
        return events

    def _event(self, ticket: int, ref) -> Event:
        from ray import exceptions

        try:
            kind, payload, worker = self.ray.get(ref)
            return Event(ticket, kind, payload, worker)
        except (exceptions.WorkerCrashedError, exceptions.NodeDiedError, exceptions.OutOfMemoryError,
                exceptions.LocalRayletDiedError) as err:
            return Event(ticket, "died", f"{type(err).__name__}: {str(err).splitlines()[0]}")
        except exceptions.RayError as err:
            return Event(ticket, "raised", f"{type(err).__name__}: {str(err).splitlines()[0]}")

    def kill(self, ticket: int) -> None:
        for ref, t in list(self.refs.items()):
            if t == ticket:
                del self.refs[ref]
                self.ray.cancel(ref, force=True)

    def close(self) -> None:
        for ref in list(self.refs):
            self.ray.cancel(ref, force=True)
        self.refs = {}
        if self.started:
            self.ray.shutdown()
