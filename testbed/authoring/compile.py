"""`testbed task compile`: the learned model of each demonstrated task, written next to it.

Every model the task declares (its own and its includes') and each of its demonstrations, or
those named, compiled by the one learning path (`testbed/intent/compiled.py`: what it learns
from, what it writes, when a compiled file is up to date). A compiled model whose inputs are
unchanged is not compiled again (`force` compiles anyway); an edited task file, a changed
scene or a new recording changes them. From a recording made in another scene nothing is
learned: the error names `testbed task record` as the remedy, and the symbolic source as
the explicit alternative.
"""

from __future__ import annotations

from pathlib import Path

from testbed.errors import BadInput, Problem
from testbed.intent.compiled import CompileResult, compile_demonstration
from testbed.intent.recorded import sessions_file
from testbed.intent.task_model import models_of
from testbed.tasks.spec import Task


def compile_task(task: Task, source: str = "auto", force: bool = False,
                 demonstrations: tuple[str, ...] | None = None,
                 sessions: Path | None = None) -> list[CompileResult]:
    """Compile every model of the task (and each of its demonstrations, or those named).

    `sessions`: a `--record` folder (`testbed run|view --record DIR`): each demonstration with
    people's sessions there learns from them beside its own source; a folder with none of the
    task's is refused, naming what it looked for."""
    models = models_of(task)
    if not models:
        raise BadInput(task.path, Problem("model", "an intention model to compile (a model: section)", "none"))
    wanted = [(model, name) for model in models for name in model.demonstrations
              if demonstrations is None or name in demonstrations]
    mixed: dict[tuple[str, str], Path | None] = {}
    for model, name in wanted:
        path = sessions_file(sessions, model.name, name) if sessions is not None else None
        mixed[model.name, name] = path if path is not None and path.exists() else None
    if sessions is not None and not any(mixed.values()):
        looked = ", ".join(str(sessions_file(sessions, m.name, n)) for m, n in wanted)
        raise BadInput(sessions, Problem("--include-sessions", "a folder of sessions recorded with --record that "
                                         f"carried out a demonstration of {task.name} ({looked})", "none there"))
    out = []
    for model, name in wanted:
        out.append(compile_demonstration(model, name, source, force, sessions=mixed[model.name, name])[0])
    if demonstrations is not None and not out:
        known = ", ".join(d for m in models for d in m.demonstrations)
        raise BadInput("demonstrations", Problem("", f"a demonstration of the task ({known})",
                                                 ", ".join(demonstrations)))
    return out
