"""`testbed evaluate`: intention models compared on next-action prediction and on wrong steps.

    testbed evaluate                                            # the seven shipped, three tasks
    testbed evaluate --predictors irl,markov,my/planner.py:Planner --tasks cube_stacking --noise 0,0.1
    testbed evaluate --tasks cube_stacking --train-population careful --test-population hasty

Every predictor is scored on each task's recorded trials, read by perception (held out by
fold), and on the wrong steps generated from its model (`testbed/evaluate/`). Results go to
`--out` (default ./evaluation): `leaderboard.md`, `leaderboard.json`, `rows.jsonl` (resumable:
the same command again runs only what is missing) and two PNG figures. `--json` prints the
leaderboard rows. Exit 0, or 1 where a job did not finish (its worker died or timed out).
"""

from __future__ import annotations

import argparse
import sys

from testbed.cli._common import emit, flag_aliases, output_dir
from testbed.errors import EXIT_CHECK_FAILED, EXIT_OK, BadInput, Problem

PREDICTORS = "irl,frequency,markov,bayes,gru,oracle,uniform"
TASKS = "coffee_making,cube_stacking,table_setting"


def register(subparsers) -> None:
    p = subparsers.add_parser("evaluate", help="intention models compared: next action, wrong steps, a leaderboard")
    p.add_argument("--predictors", default=PREDICTORS, metavar="LIST",
                   help=f"comma separated: names, package.module:Class or path/to/file.py:Class (default {PREDICTORS})")
    p.add_argument("--tasks", default=TASKS, metavar="LIST", help=f"comma separated task names or paths (default {TASKS})")
    p.add_argument("--noise", default="0", metavar="RATES",
                   help="perception noise levels: the rate at which a frame's reading is replaced by a wrong one "
                        "(default 0)")
    p.add_argument("--folds", type=int, default=5, help="folds of the recorded trials (default 5)")
    p.add_argument("--seed", type=int, default=0, help="seed of the folds, the noise and every predictor (default 0)")
    p.add_argument("--train-population", default=None, metavar="NAME",
                   help="fit on this population of the task file (symbolic demonstrations)")
    p.add_argument("--test-population", default=None, metavar="NAME",
                   help="and test on this one too (the drop to unseen partners)")
    p.add_argument("--in-scene", action="store_true",
                   help="also play each wrong step in the scene, through perception (a minute or so a case)")
    p.add_argument("--backend", choices=("serial", "processes", "ray"), default=None,
                   help="where jobs run (default: processes; ray with --ray-address)")
    p.add_argument("--ray-address", default=None, metavar="ADDR", help="join this running Ray cluster")
    p.add_argument("--jobs", type=int, default=None, metavar="N", help="jobs at a time (default: the cores)")
    p.add_argument("--out", default="evaluation", metavar="DIR", help="the results folder (default ./evaluation)")
    p.add_argument("--force", action="store_true", help="run every job again")
    p.add_argument("--json", action="store_true", help="print the leaderboard rows as one JSON object")
    p.set_defaults(func=run)
    flag_aliases(p, workers="jobs", address="ray_address", perception_noise="noise", train="train_population",
                 test="test_population")


def _list(text: str, what: str) -> list[str]:
    items = [t.strip() for t in text.split(",") if t.strip()]
    if not items:
        raise BadInput(f"--{what}", Problem("", f"one or more {what}, comma separated", repr(text)))
    return list(dict.fromkeys(items))


def run(args: argparse.Namespace) -> int:
    from testbed.evaluate.jobs import plan_jobs
    from testbed.sweep.grid import parse_noise

    if args.folds < 2:
        raise BadInput("--folds", Problem("", "at least 2 folds (one held out, the others to fit on)", str(args.folds)))
    if args.test_population is not None and args.train_population is None:
        raise BadInput("--test-population", Problem("", "--train-population with it (what is fitted on)", "none"))
    noises = parse_noise(args.noise)
    jobs = plan_jobs(_list(args.predictors, "predictors"), _list(args.tasks, "tasks"), noises, args.folds, args.seed,
                     args.train_population, args.test_population, args.in_scene)
    out = output_dir(args.out)
    backend = args.backend or ("ray" if args.ray_address is not None else "processes")
    if args.ray_address is not None:
        from testbed.batch.ray_pool import check_address

        check_address(args.ray_address)

    from testbed.batch.backends import make_pool
    from testbed.evaluate.runner import evaluate

    with _Bar(len(jobs)) as bar:
        result = evaluate(jobs, out, lambda: make_pool(backend, args.jobs, None, args.ray_address), args.force, bar)
    lines = [f"{r['task'] + (' (scene)' if r['in_scene'] else ''):<16} noise {r['noise']:<4g} "
             f"{r['population'] or '':<10} {r['predictor']:<12} "
             + (f"error: {r['error']}" if r.get("error") else
                f"top-1 {_pct(r['top1'])}  top-3 {_pct(r['top3'])}  NLL {_num(r['nll'])}  "
                f"recall {_pct(r['correction_recall'])}  false alarms {_pct(r['false_alarm_rate'])}  "
                f"recovery {_pct(r['recovery_success'])}")
             for r in result.board]
    lines.append(f"{result.jobs} jobs: {result.ran} run on {backend}, {result.kept} kept; {result.seconds:.0f} s; "
                 f"leaderboard: {result.files['markdown']}")
    lines += [f"  did not finish: {f}" for f in result.failed]
    emit(args, {"backend": backend, **result.to_dict()}, lines)
    return EXIT_CHECK_FAILED if result.failed else EXIT_OK


def _pct(m: dict) -> str:
    return "-" if m["value"] is None else f"{100 * m['value']:5.1f} %"


def _num(m: dict) -> str:
    return "-" if m["value"] is None else f"{m['value']:.2f}"


class _Bar:
    """Jobs done and left, on stderr where it is a terminal."""

    def __init__(self, total: int):
        from tqdm import tqdm

        self.tqdm = tqdm(total=total, desc="evaluate", unit="job", file=sys.stderr, disable=None)

    def __call__(self, done: int, total: int) -> None:
        self.tqdm.n = done
        self.tqdm.refresh()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.tqdm.close()
