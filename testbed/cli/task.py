"""`testbed task`: author a collaboration task, from a new folder to a learned model.

    testbed task new NAME [--from TASK] [--dir DIR]          # a folder that already validates
    testbed task validate PATH [--physical [--trials N]]     # every problem, in three stages
    testbed task record PATH [--trials 100] [--jobs N] [--backend serial|processes|ray [--ray-address ADDR]]
    testbed task compile PATH [--source auto|recorded|symbolic] [--force] [--include-sessions DIR]
    testbed task diagram PATH --out FILE.svg|.png             # IRL and frequency side by side
    testbed task preview PATH [--out FILE.png] [--view]       # the overhead camera; the browser

PATH is a task name or a task folder or file. Every verb prints a summary, or one JSON object
with `--json`; exit 0 ok, 1 a check failed, 2 bad input. docs/authoring.md walks through them.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from testbed.batch.backends import BACKENDS
from testbed.cli._common import emit, flag_aliases, output_file
from testbed.errors import EXIT_CHECK_FAILED, EXIT_OK, BadInput, Problem


def register(subparsers) -> None:
    parser = subparsers.add_parser("task", help="author a task: new, validate, record, compile, diagram, preview")
    sub = parser.add_subparsers(dest="task_verb", metavar="SUBVERB")
    sub.required = True

    p = sub.add_parser("new", help="scaffold a task folder (or copy a shipped task) that validates")
    p.add_argument("name", metavar="NAME", help="the new task's name (lower case, digits, _)")
    p.add_argument("--from", dest="source", default=None, help="copy this task instead of the template")
    p.add_argument("--dir", type=Path, default=None, help="where to put the folder (default: the tasks folder)")
    _json(p)
    p.set_defaults(func=_new)
    flag_aliases(p, folder="dir", name_or_path="source")

    p = sub.add_parser("validate", help="check the file, the model and (--physical) the scene")
    p.add_argument("path", metavar="PATH", help="a task name, folder or file")
    p.add_argument("--physical", action="store_true", help="also perform each demonstration's plan in the scene")
    p.add_argument("--trials", type=int, default=1, help="times each plan is performed (--physical; default 1)")
    p.add_argument("--seed", type=int, default=0, help="trial k's world is seeded seed + k (default 0)")
    p.add_argument("--jobs", type=int, default=1, help="trials side by side in worker processes")
    p.add_argument("--demonstration", action="append", default=None,
                   help="perform only this demonstration's plan (repeatable; default: all)")
    p.add_argument("--out", type=Path, default=None,
                   help="where mismatching frames go (default: the task folder's validate/)")
    _json(p)
    p.set_defaults(func=_validate)
    flag_aliases(p, workers="jobs", demonstrations="demonstration", name_or_path="path")

    p = sub.add_parser("record", help="record the demonstrations in the scene, through perception")
    p.add_argument("path", metavar="PATH", help="a task name, folder or file")
    p.add_argument("--trials", type=int, default=None, help="trials per demonstration (default: the model's, 100)")
    p.add_argument("--jobs", type=int, default=None,
                   help="trials side by side in worker processes (default 1; with ray: the cluster's CPUs)")
    p.add_argument("--backend", choices=BACKENDS, default=None,
                   help="where trials run (testbed sweep's backends; default: --jobs worker processes)")
    p.add_argument("--ray-address", default=None, metavar="ADDR",
                   help="with --backend ray: join this running cluster (HOST:PORT of its head); default: a local Ray")
    p.add_argument("--demonstration", action="append", default=None,
                   help="record only this demonstration (repeatable; default: all)")
    p.add_argument("--seed", type=int, default=0, help="the demonstrator's seed; trial k's world gets seed + k")
    p.add_argument("--out", type=Path, default=None,
                   help="a folder to write the recordings to (default: the task folder's demonstrations/)")
    p.add_argument("--force", action="store_true", help="record every trial again, replacing what is on file")
    _json(p)
    p.set_defaults(func=_record)
    flag_aliases(p, workers="jobs", address="ray_address", final="out", name_or_path="path")

    p = sub.add_parser("compile", help="learn the IRL and frequency models; write them beside the task")
    p.add_argument("path", metavar="PATH", help="a task name, folder or file")
    p.add_argument("--source", choices=("auto", "recorded", "symbolic"), default="auto",
                   help="learn from the recordings (auto: where they exist) or the symbolic demonstrator")
    p.add_argument("--demonstration", action="append", default=None, help="compile only this one (repeatable)")
    p.add_argument("--force", action="store_true", help="compile even where the model is up to date")
    p.add_argument("--include-sessions", type=Path, default=None, metavar="DIR",
                   help="also learn from people's sessions recorded with `testbed run|view --record DIR`")
    _json(p)
    p.set_defaults(func=_compile)
    flag_aliases(p, demonstrations="demonstration", name_or_path="path")

    p = sub.add_parser("diagram", help="draw the state diagram, IRL and frequency side by side")
    p.add_argument("path", metavar="PATH", help="a task name, folder or file")
    p.add_argument("--out", required=True, type=Path, help="FILE.svg or FILE.png")
    p.add_argument("--demonstration", default=None, help="which demonstration (default: the model's learn_from)")
    p.add_argument("--model", default=None, help="which model (default: the first)")
    p.add_argument("--source", choices=("auto", "recorded", "symbolic"), default="auto")
    _json(p)
    p.set_defaults(func=_diagram)
    flag_aliases(p, name_or_path="path")

    p = sub.add_parser("preview", help="render the scene from the overhead camera; --view serves it")
    p.add_argument("path", metavar="PATH", help="a task name, folder or file")
    p.add_argument("--out", default=None, help="the PNG to write (default: <task>_preview.png here)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--view", action="store_true",
                   help="then serve the scene to browsers, where a person picks the human's next action")
    p.add_argument("--host", default=None, help="with --view: address to serve on (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=8080, help="with --view: port (default 8080)")
    p.add_argument("--steps", type=int, default=None, help="with --view: exit after this many physics steps")
    _json(p)
    p.set_defaults(func=_preview)
    flag_aliases(p, name_or_path="path")


def _json(p) -> None:
    p.add_argument("--json", action="store_true", help="print one JSON object")


# ------------------------------------------------------------------------------ verbs


def _new(args: argparse.Namespace) -> int:
    from testbed.authoring.scaffold import new_task

    path = new_task(args.name, args.source, args.dir)
    folder = path.parent
    lines = [f"created {folder}/ ({'a copy of ' + args.source if args.source else 'from the template'})",
             f"  {path}", f"  {folder / 'demonstrations'}/", f"  {folder / 'scenarios'}/",
             f"next: testbed task validate {folder}"]
    emit(args, {"task": args.name, "folder": str(folder), "file": str(path), "from": args.source}, lines)
    return EXIT_OK


def _validate(args: argparse.Namespace) -> int:
    from testbed.authoring.validate import validate

    _positive(args.trials, "--trials")
    _positive(args.jobs, "--jobs")
    report = validate(args.path, physical=args.physical, trials=args.trials, seed=args.seed, out=args.out,
                      workers=args.jobs, demonstrations=tuple(args.demonstration) if args.demonstration else None)
    emit(args, report.to_dict(), report.lines())
    return report.exit_code


def _record(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from testbed.authoring.record import RATE_HZ, plan_jobs, record
    from testbed.intent.task_model import models_of
    from testbed.tasks.loader import load_task

    if args.jobs is not None:
        _positive(args.jobs, "--jobs")
    if args.trials is not None:
        _positive(args.trials, "--trials")
    if args.out is not None and args.out.exists() and not args.out.is_dir():
        raise BadInput("--out", Problem("", "a folder", f"{args.out} is a file"))
    pool, workers = _record_backend(args)
    task = load_task(args.path)
    models = models_of(task)
    wanted = [(m, d) for m in models for d in m.demonstrations
              if args.demonstration is None or d in args.demonstration]
    if not wanted:
        known = ", ".join(d for m in models for d in m.demonstrations) or "none: the task has no model"
        raise BadInput("--demonstration", Problem("", f"a demonstration of the task ({known})",
                                                  ", ".join(args.demonstration or [])))
    results = []
    for model, name in wanted:
        trials = args.trials or model.settings.trials
        jobs = plan_jobs(task, model, name, trials, args.seed, RATE_HZ)
        final = (args.out / f"{name}.jsonl.gz") if args.out is not None else model.data_path(name)
        with tqdm(total=trials, desc=f"{model.name}/{name}", unit="trial", file=sys.stderr, disable=None) as bar:
            def progress(done, failed, total, bar=bar):
                bar.n = done
                bar.set_postfix(failed=failed, left=total - done - failed)
                bar.refresh()
            results.append(record(jobs, final, pool, args.force, progress))
    failed = sum(len(r.failed) for r in results)
    lines = []
    for r in results:
        state = "up to date" if not r.recorded and not r.failed else f"{r.recorded} recorded, {r.kept} kept"
        lines.append(f"{r.demonstration}: {r.trials} trials in {r.path} ({state}; {r.seconds:.1f} s wall, "
                     f"{r.sim_seconds:.0f} s simulated)")
        lines += [f"  trial {t} failed: {e}" for t, e in r.failed]
    if failed:
        lines.append(f"{failed} trial(s) failed: the finished ones are kept in the .partial.jsonl file; "
                     "run the same command again to retry the rest")
    emit(args, {"task": task.name, "jobs": workers, "backend": args.backend, "demonstrations": [r.to_dict() for r in results]}, lines)
    return EXIT_CHECK_FAILED if failed else EXIT_OK


def _record_backend(args: argparse.Namespace):
    """`record`'s pool (a maker of one, per demonstration) and worker count: a backend of
    testbed.batch, the same as `testbed sweep`'s (default: this process, or --jobs worker
    processes); a Ray address is checked at once."""
    if args.ray_address is not None and args.backend != "ray":
        raise BadInput("--ray-address", Problem("", "--backend ray with it", f"--backend {args.backend}"))
    from testbed.batch.backends import make_pool

    backend = args.backend or ("processes" if (args.jobs or 1) > 1 else "serial")
    if args.ray_address is not None:
        from testbed.batch.ray_pool import check_address

        check_address(args.ray_address)
    workers = args.jobs or (0 if backend == "ray" else 1)  # 0: one per CPU of the cluster
    return (lambda: make_pool(backend, workers or None, None, args.ray_address)), workers


def _compile(args: argparse.Namespace) -> int:
    from testbed.authoring.compile import compile_task
    from testbed.tasks.loader import load_task

    task = load_task(args.path)
    only = tuple(args.demonstration) if args.demonstration else None
    results = compile_task(task, args.source, args.force, only, args.include_sessions)
    lines = []
    for r in results:
        what = "compiled" if r.compiled else "up to date"
        diff = ", ".join(map(str, r.differences)) or "none"
        trials = (f"{r.trials - r.sessions} {r.source} trials and {r.sessions} people's sessions" if r.sessions
                  else f"{r.trials} {r.source} trials")
        lines.append(f"{r.model}/{r.demonstration}: {what} from {trials} -> {r.path} "
                     f"(IRL and frequency differ at states: {diff})")
    emit(args, {"task": task.name, "compiled": [r.to_dict() for r in results]}, lines)
    return EXIT_OK


def _diagram(args: argparse.Namespace) -> int:
    from testbed.authoring.diagram import write
    from testbed.intent.compiled import compile_demonstration
    from testbed.intent.task_model import model_of
    from testbed.tasks.loader import load_task

    task = load_task(args.path)
    model = model_of(task, args.model)
    name = model.demonstration(args.demonstration).name
    # the compiled model, compiled first where stale; another source than the task's own is
    # drawn without replacing what `task compile` wrote
    result, doc = compile_demonstration(model, name, args.source, write=args.source == "auto")
    out = write(doc, args.out)
    emit(args, {"task": task.name, "model": model.name, "demonstration": name, "out": str(out),
                "compiled": result.to_dict()},
         [f"wrote {out}: {model.name}/{name}, {len(doc['states'])} states, IRL and frequency differ at "
          f"{', '.join(map(str, doc['differences'])) or 'no state'}"])
    return EXIT_OK


def _preview(args: argparse.Namespace) -> int:
    from testbed.contract.png import write_png
    from testbed.sim.world import World
    from testbed.tasks.loader import load_task

    task = load_task(args.path)
    out = output_file(args.out or f"{task.name}_preview.png")
    with World.build(task, seed=args.seed) as world:
        frame = world.render()
        write_png(out, frame.rgb)
        visible = frame.visible_pixels()
    hidden = [name for name, count in visible.items() if count == 0 and name in task.prop_names]
    lines = [f"wrote {out}: task {task.name} from the overhead camera ({task.camera.width} x {task.camera.height})",
             "props in view: " + ", ".join(f"{p} {visible.get(p, 0)} px" for p in task.prop_names)]
    if hidden:
        lines.append("not in view: " + ", ".join(hidden))
    doc = {"task": task.name, "out": str(out), "visible": visible, "hidden_props": hidden}
    if not args.view:
        emit(args, doc, lines)
        return EXIT_OK
    print("\n".join(lines), file=sys.stderr)
    from testbed.cli import view

    view_args = argparse.Namespace(task=task.path, seed=args.seed, host=args.host or "127.0.0.1", port=args.port,
                                   read_only=False, steps=args.steps, json=args.json)
    return view.run(view_args)


def _positive(value: int, flag: str) -> None:
    if value < 1:
        raise BadInput(flag, Problem("", "a whole number of at least 1", str(value)))
