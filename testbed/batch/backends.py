"""The backends by name: `make_pool("serial" | "processes" | "ray", ...)`.

The one place that knows every backend; each is imported only when asked for (Ray is an
optional extra). The scheduler knows none of them: it runs jobs on whatever `Pool` it is given.
"""

from __future__ import annotations

from testbed.batch.pool import Pool
from testbed.errors import BadInput, Problem

BACKENDS = ("serial", "processes", "ray")


def make_pool(backend: str, workers: int | None = None, timeout: float | None = None,
              address: str | None = None) -> Pool:
    """The pool of a backend: `serial` (this process), `processes` (this machine's cores, or
    `workers` of them), `ray` (a local Ray with this machine's cores, or the cluster at
    `address`; `workers` jobs at a time, default one per CPU of the cluster)."""
    if backend not in BACKENDS:
        raise BadInput("backend", Problem("", f"one of {', '.join(BACKENDS)}", repr(backend)))
    if address is not None and backend != "ray":
        raise BadInput("address", Problem("", "`backend` ray with it", f"`backend` {backend}"))
    if workers is not None and workers < 0:
        raise BadInput("workers", Problem("", "a whole number of at least 1", str(workers)))
    if backend == "serial":
        from testbed.batch.local import SerialPool

        return SerialPool(timeout)
    if backend == "processes":
        import os

        from testbed.batch.local import ProcessPool

        return ProcessPool(workers or os.cpu_count() or 1)
    from testbed.batch.ray_pool import RayPool

    return RayPool(address, workers)
