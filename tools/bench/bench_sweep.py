"""Benchmark: the same 40 sweep jobs on the serial, processes and local Ray backends, side by side.

    .venv/bin/python tools/bench/bench_sweep.py [--jobs 40] [--workers 2] [--backends serial,processes,ray]

The jobs are short on purpose, so that what is measured is the backends, not the scene: a
one-step scenario (the first suggestion of cube stacking: a world built, 0.6 s simulated,
perception on its frames), over 20 seeds at 0 and 10 % noise. Each backend runs them into a
fresh folder, through `testbed.sweep.runner.sweep` (what `testbed sweep --backend B --jobs N`
runs), from its own start: Ray's start-up (a local Ray with --workers CPUs) and each worker's
imports count, as they would for a user. Reported per backend: the wall time, how long the
pool took to start, and the rows' agreement with the serial rows (they must be the same);
then the per-job overhead of Ray against processes, (wall_ray - wall_processes) / jobs, with
and without Ray's start-up, and the same 40 jobs as empty functions (dispatch alone). Prints
one JSON object, the machine included. Not a test.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from testbed.batch.backends import make_pool  # noqa: E402
from testbed.batch.scheduler import run_jobs  # noqa: E402
from testbed.machine import describe_machine  # noqa: E402
from testbed.sweep.grid import plan  # noqa: E402
from testbed.sweep.job import deterministic  # noqa: E402
from testbed.sweep.runner import sweep  # noqa: E402

SCENARIO = """# the benchmark's one-step scenario
task: cube_stacking
seed: 0
steps:
  - expect: place blue
"""


def nothing(job):
    """An empty job: what dispatching costs."""
    return job


class _Timed:
    """Makes the pool when asked, and notes how long that took."""

    def __init__(self, backend: str, workers: int):
        self.backend, self.workers, self.seconds = backend, workers, 0.0

    def __call__(self):
        t0 = time.perf_counter()
        if self.backend == "ray":
            import logging

            from testbed.batch.ray_pool import local_ray_env

            local_ray_env()  # before Ray is imported
            import ray

            if not ray.is_initialized():
                ray.init(address="local", num_cpus=self.workers, include_dashboard=False, log_to_driver=False,
                         logging_level=logging.WARNING, object_store_memory=256 * 1024 * 1024)
        pool = make_pool(self.backend, self.workers)
        self.seconds = time.perf_counter() - t0
        return pool


class _KeepOpen:
    """A pool that `run_jobs` does not close, so that it stays warm between two runs."""

    def __init__(self, pool):
        self.pool = pool
        self.capacity = pool.capacity

    def submit(self, ticket, fn, job):
        self.pool.submit(ticket, fn, job)

    def wait(self, timeout):
        return self.pool.wait(timeout)

    def kill(self, ticket):
        self.pool.kill(ticket)

    def close(self):
        pass


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=40)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--backends", default="serial,processes,ray")
    args = ap.parse_args(argv)
    backends = args.backends.split(",")
    folder = Path(tempfile.mkdtemp(prefix="bench_sweep_"))
    scenario = folder / "first_suggestion.yaml"
    scenario.write_text(SCENARIO)
    jobs = plan([scenario], tuple(range(args.jobs // 2)), (0.0, 0.1))
    report: dict = {"benchmark": "sweep backends", "jobs": len(jobs),
                    "workers": args.workers, "scenario": "cube stacking, the first suggestion (one step)"}
    rows = {}
    for backend in backends:
        timed = _Timed(backend, args.workers)
        t0 = time.perf_counter()
        result = sweep(jobs, folder / backend, timed)
        wall = time.perf_counter() - t0
        rows[backend] = [deterministic(r) for r in result.rows]
        job_s = [r["run"]["wall_s"] for r in result.rows]
        # the same number of empty jobs on a warm pool of the same kind: dispatch alone
        pool = _KeepOpen(_Timed(backend, args.workers)())
        list(run_jobs(pool, nothing, range(args.workers)))  # its workers started
        t1 = time.perf_counter()
        list(run_jobs(pool, nothing, range(len(jobs))))
        empty = time.perf_counter() - t1
        pool.pool.close()
        report[backend] = {"wall_s": round(wall, 2), "pool_start_s": round(timed.seconds, 2),
                           "job_wall_s_mean": round(sum(job_s) / len(job_s), 3), "errors": result.errors,
                           "same_rows_as_serial": rows[backend] == rows.get("serial", rows[backend]),
                           "empty_jobs_wall_s": round(empty, 3)}
        if backend == "ray":
            import ray

            ray.shutdown()
    if "processes" in report and "ray" in report:
        p, r = report["processes"], report["ray"]
        report["ray_vs_processes"] = {
            "overhead_per_job_s": round((r["wall_s"] - p["wall_s"]) / len(jobs), 3),
            "overhead_per_job_s_without_start": round(((r["wall_s"] - r["pool_start_s"]) - p["wall_s"]) / len(jobs), 3),
            "empty_job_overhead_ms": round(1000 * (r["empty_jobs_wall_s"] - p["empty_jobs_wall_s"]) / len(jobs), 2),
            "wall_ratio": round(r["wall_s"] / p["wall_s"], 3)}
    if "serial" in report:
        for backend in backends:
            report[backend]["speedup_vs_serial"] = round(report["serial"]["wall_s"] / report[backend]["wall_s"], 2)
    import ray

    report["machine"] = {**describe_machine(), "ray": ray.__version__}  # after the runs: their libraries loaded
    print(json.dumps(report))
    return 0


if __name__ == "__main__":
    sys.exit(main())
