"""`testbed sweep FILE...`: scenarios over many seeds, perception-noise levels and image faults,
on one machine or a Ray cluster, with the pass rate of each and a plot.

    testbed sweep tasks/cube_stacking/scenarios/fig10.yaml --seeds 0-19 --perception-noise 0,0.05,0.1,0.2
    testbed sweep FILE... --seeds 0-19 --fault light=0,0.5,1 --fault sensor=0.5   # image faults
    testbed sweep FILE... --backend ray                          # a local Ray with this machine's cores
    testbed sweep FILE... --backend ray --ray-address HEAD:6379  # a running cluster (ray start --head)

Every (scenario, seed, noise, fault level) is one job; each finished job appends its row to
`OUT/results.jsonl`, and a sweep run again with the same `--out` runs only the jobs that have
no row yet. At the end: the pass rate per scenario and noise level with its 95 % interval
(printed, and in `OUT/summary.json`) and `OUT/pass_rate.png`. Exit 0 when every job finished
(whatever its pass rate: failures are what a sweep measures), 1 when a job could not finish
(its row says why), 2 for bad input.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from testbed.batch.backends import BACKENDS
from testbed.cli._common import emit, flag_aliases, output_dir
from testbed.errors import EXIT_CHECK_FAILED, EXIT_OK, BadInput, Problem


def register(subparsers) -> None:
    p = subparsers.add_parser("sweep", help="scenarios over seeds and perception noise: pass rates, on Ray or here")
    p.add_argument("files", nargs="+", type=Path, metavar="FILE", help="scenario files (YAML)")
    p.add_argument("--seeds", default=None, metavar="RANGE",
                   help="world and noise seeds, like 0-99 or 0-4,10 (default: each file's own seed)")
    p.add_argument("--perception-noise", default="0", metavar="RATES",
                   help="rates at which a frame's reading is replaced by a wrong one, like 0,0.05,0.1,0.2")
    p.add_argument("--fault", action="append", default=None, metavar="NAME=LEVELS",
                   help="an image fault and its levels from 0 to 1, like light=0,0.25,0.5 (one --fault per "
                        "fault: light, camera, sensor, occlusion, frames; each level is a condition)")
    p.add_argument("--predictor", "--method", dest="predictor", default="irl", metavar="PREDICTOR",
                   help="who suggests: irl (default), frequency, markov, bayes, gru, oracle, uniform, "
                        "package.module:Class or path/to/file.py:Class")
    p.add_argument("--backend", choices=BACKENDS, default=None,
                   help="where jobs run (default: processes; ray with --ray-address)")
    p.add_argument("--ray-address", default=None, metavar="ADDR",
                   help="join this running Ray cluster (HOST:PORT of its head, or auto); default: a local Ray")
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="jobs at a time (default: this machine's cores; the cluster's CPUs with ray)")
    p.add_argument("--job-timeout", type=float, default=1800.0, metavar="SECONDS",
                   help="a job still running after this long is killed and reported (default 1800)")
    p.add_argument("--out", default="sweep", metavar="DIR", help="the results folder (default ./sweep)")
    p.add_argument("--force", action="store_true", help="run every job again, replacing its row")
    p.add_argument("--retry-errors", action="store_true", help="run again the jobs whose row is an error")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)
    flag_aliases(p, workers="jobs", address="ray_address")


def run(args: argparse.Namespace) -> int:
    from testbed.sweep.grid import parse_fault_axes, parse_noise, parse_seeds, plan

    seeds = parse_seeds(args.seeds) if args.seeds is not None else None
    noises = parse_noise(args.perception_noise)
    faults = parse_fault_axes(args.fault)
    backend = args.backend or ("ray" if args.ray_address is not None else "processes")
    if args.ray_address is not None and backend != "ray":
        raise BadInput("--ray-address", Problem("", "--backend ray (or no --backend)", f"--backend {backend}"))
    if args.jobs is not None and args.jobs < 1:
        raise BadInput("--jobs", Problem("", "a whole number of at least 1", str(args.jobs)))
    if not args.job_timeout > 0:
        raise BadInput("--job-timeout", Problem("", "seconds, more than 0", str(args.job_timeout)))
    jobs = plan(args.files, seeds, noises, args.predictor, faults)
    if backend == "ray" and args.ray_address is not None:
        from testbed.batch.ray_pool import check_address

        check_address(args.ray_address)  # at once, before any job: Ray's own connect retries for minutes
    out = output_dir(args.out)

    from testbed.batch.backends import (
        make_pool,  # light; the pools import their libraries when made
    )
    from testbed.sweep.runner import sweep
    from testbed.sweep.summary import table

    pools = []

    def pool():
        pools.append(make_pool(backend, args.jobs, args.job_timeout, args.ray_address))
        return pools[-1]

    with _bar(len(jobs)) as progress:
        result = sweep(jobs, out, pool, args.job_timeout, args.force, args.retry_errors, progress)
    cluster = getattr(pools[0], "cluster", None) if pools else None
    where = backend if cluster is None else (f"ray ({'a local Ray' if cluster['local'] else 'the cluster'} at "
                                             f"{cluster['address']}: {cluster['nodes']} node(s), {cluster['cpus']} CPUs)")
    lines = table(result.cells)
    lines.append(f"{result.jobs} jobs: {result.ran} run on {where}, {result.kept} kept from {result.results}"
                 f"{f', {result.retried} retried after their worker died' if result.retried else ''}; "
                 f"{result.seconds:.0f} s")
    for row in (r for r in result.rows if r.get("error")):
        lines.append(f"  error: {row['file']} seed {row['seed']} noise {row['noise']:g}: {row['error']}")
    if result.errors:
        lines.append(f"{result.errors} job(s) did not finish: run again with --retry-errors to retry them")
    lines.append(f"plot: {result.plot}")
    emit(args, {"backend": backend, "cluster": cluster, **result.to_dict()}, lines)
    return EXIT_CHECK_FAILED if result.errors else EXIT_OK


class _bar:
    """A progress bar on stderr (where it is a terminal): jobs done, failed, errors and left, with an ETA."""

    def __init__(self, total: int):
        from tqdm import tqdm

        self.tqdm = tqdm(total=total, desc="sweep", unit="job", file=sys.stderr, disable=None)
        self.first = True

    def __call__(self, done: int, failed: int, errors: int, total: int) -> None:
        if self.first:  # the rows kept from before do not count towards the rate (the ETA)
            self.tqdm.reset(total)
            self.tqdm.initial = self.tqdm.n = done
            self.first = False
        self.tqdm.n = done
        self.tqdm.set_postfix(failed=failed, errors=errors, left=total - done, refresh=False)
        self.tqdm.refresh()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.tqdm.close()
