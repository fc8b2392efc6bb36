"""`testbed task new`: a task folder that already validates, or a copy of a shipped task.

A new folder holds a commented `task.yaml` (a minimal table, two props, a small intention
model that moves the cup and then the cube into the inside area), an empty `demonstrations/`
and `scenarios/example.yaml`, a scenario to copy: `templates/task.yaml` and
`templates/scenario.yaml` with the name filled in. `--from TASK` copies a shipped task instead
(its task file, scenarios and recordings), renamed. An existing folder is never overwritten.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path
from string import Template

from testbed.errors import BadInput, Problem
from testbed.paths import tasks_dir
from testbed.tasks.loader import task_path

NAME = re.compile(r"^[a-z][a-z0-9_]*$")
TEMPLATES = Path(__file__).with_name("templates")


def new_task(name: str, source: str | None = None, folder: Path | None = None) -> Path:
    """Create the task folder `folder/name` (default: the tasks folder); its task file."""
    if not NAME.match(name):
        raise BadInput("name", Problem("", "a task name of lower-case letters, digits and _ (starting with a letter)",
                                       repr(name)))
    parent = Path(folder) if folder is not None else tasks_dir()
    if parent.exists() and not parent.is_dir():
        raise BadInput("folder", Problem("", "a folder", f"{parent} is a file"))
    target = parent / name
    if target.exists():
        raise BadInput(target, Problem("", "a folder that does not exist yet (nothing is overwritten)", "it exists"))
    if source is not None:
        origin = task_path(source).parent
        shutil.copytree(origin, target, ignore=shutil.ignore_patterns("compiled", "validate", "*.partial.jsonl"))
        path = target / "task.yaml"
        path.write_text(re.sub(r"(?m)^name: .*$", f"name: {name}", path.read_text(), count=1))
        for scenario in sorted((target / "scenarios").glob("*.yaml")):
            scenario.write_text(re.sub(r"(?m)^task: .*$", f"task: {name}", scenario.read_text(), count=1))
        (target / "demonstrations").mkdir(exist_ok=True)
        return path
    target.mkdir(parents=True)
    (target / "demonstrations").mkdir()
    (target / "scenarios").mkdir()
    path = target / "task.yaml"
    path.write_text(template("task.yaml", name=name, folder=_shown(target)))
    example = target / "scenarios" / "example.yaml"
    example.write_text(template("scenario.yaml", name=name, path=_shown(example)))
    return path


def template(file: str, **values: str) -> str:
    """A template of `templates/` with its `${...}` filled in."""
    return Template((TEMPLATES / file).read_text()).substitute(values)


def _shown(path: Path) -> str:
    """A path as a person would type it here: relative to the current folder if inside it."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)
