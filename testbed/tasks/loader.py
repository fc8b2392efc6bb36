"""Load and validate a task file as a whole, before anything is built.

`load_task` reads `tasks/<name>/task.yaml` (or a path), validates its types with pydantic,
merges any `include`d tasks, then checks what types cannot: model files exist and are URDFs,
props stand on the table, inside an area, clear of each other and of the robot and the bear,
and every action names real props and places. All problems are collected and raised as one
`BadInput` naming the file and each field; nothing half-loaded is ever returned.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from pydantic import TypeAdapter, ValidationError

from testbed.errors import BadInput, Problem
from testbed.paths import URDF_DIR, tasks_dir
from testbed.tasks.lines import locate
from testbed.tasks.motions import TaskView, check_action
from testbed.tasks.problems import problem_of
from testbed.tasks.spec import (
    NAMED_COLOURS,
    ActionSpec,
    AreasSpec,
    CameraSpec,
    DeclaredModel,
    HumanSpec,
    MixtureSpec,
    PropSpec,
    SubstanceSpec,
    TableSpec,
    Task,
    TaskAction,
    TaskFile,
    rgba,
)
from testbed.tasks.substances import (
    CONTAINER_LINKS,
    EMPTY,
    SOURCE_LINKS,
    Mixture,
    Substance,
    Substances,
    cycle,
    ingredients,
)
from testbed.tasks.urdf_extent import UrdfError, urdf_extent, urdf_links

TASK_FILE = "task.yaml"
_ADAPTER = TypeAdapter(TaskFile)


def available_tasks() -> list[str]:
    root = tasks_dir()
    return sorted(p.name for p in root.iterdir() if (p / TASK_FILE).is_file()) if root.is_dir() else []


def task_path(name_or_path: str | Path) -> Path:
    """The task file for a task name (`cube_stacking`) or a path to a task folder or file."""
    candidate = Path(name_or_path)
    if candidate.is_dir() and (candidate / TASK_FILE).is_file():
        return candidate / TASK_FILE
    if candidate.is_file():
        return candidate
    named = tasks_dir() / str(name_or_path) / TASK_FILE
    if named.is_file():
        return named
    raise BadInput("name_or_path", Problem("", f"a task name (one of: {', '.join(available_tasks())}) "
                                               "or a path to a task file", repr(str(name_or_path))))


def resolve_model(model: str) -> Path | None:
    """A model file: the project's urdf/ first, then the models that ship with pybullet."""
    own = URDF_DIR / model
    if own.is_file():
        return own
    import pybullet_data  # a data-only package: importing it does not start pybullet

    shipped = Path(pybullet_data.getDataPath()) / model
    return shipped if shipped.is_file() else None


def load_task(name_or_path: str | Path) -> Task:
    """Read, merge and validate a task; raise BadInput with every problem found."""
    path = task_path(name_or_path)
    sections = _merged_sections(path, chain=())
    problems: list[Problem] = []
    task = _check(path, sections, problems)
    if problems:
        unique = list(dict.fromkeys(problems))  # a templated action repeats its faults
        raise BadInput(path, locate(path, unique))
    return task


# --------------------------------------------------------------------------- reading


def _read(path: Path) -> TaskFile:
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        line = mark.line + 1 if mark else None
        raise BadInput(path, Problem("", "valid YAML", str(getattr(err, "problem", err)), line)) from None
    except OSError as err:
        raise BadInput(path, Problem("", "a readable file", err.strerror)) from None
    if not isinstance(data, dict):
        raise BadInput(path, Problem("", "a mapping of task fields (name, props, actions, ...)",
                                     type(data).__name__))
    try:
        return _ADAPTER.validate_python(data)
    except ValidationError as err:
        raise BadInput(path, locate(path, [problem_of(e) for e in err.errors()])) from None


_SINGLE = ("table", "areas", "camera", "human", "robot", "bear")


def _merged_sections(path: Path, chain: tuple[Path, ...]) -> dict[str, Any]:
    """The file's sections with its includes merged in (own values win; includes must agree)."""
    if path.resolve() in chain:
        cycle = " -> ".join(p.parent.name for p in (*chain, path.resolve()))
        raise BadInput(path, Problem("include", "no include cycle", cycle))
    spec = _read(path)
    merged: dict[str, Any] = {"name": spec.name, "description": spec.description, "places": {},
                              "props": [], "actions": [], "models": [], "sources": {}, "substances": {},
                              "mixtures": [], "files": []}
    for key in _SINGLE:
        merged[key] = None
    for k, name in enumerate(spec.include):
        try:
            inc_path = task_path(name)
        except BadInput:
            raise BadInput(path, Problem(f"include[{k}]", f"a task name (one of: "
                                         f"{', '.join(available_tasks())})", repr(name))) from None
        inc = _merged_sections(inc_path, (*chain, path.resolve()))
        for key in _SINGLE:
            if inc[key] is None:
                continue
            if merged[key] is not None and merged[key] != inc[key] and getattr(spec, key) is None:
                raise BadInput(path, Problem(key, f"the included tasks to agree on '{key}' (or this "
                                             f"file to set it)", f"{merged['sources'][key]} and {name} differ"))
            merged[key] = inc[key]
            merged["sources"][key] = name
        merged["places"].update(inc["places"])
        for name, origin in inc["substances"].items():
            merged["substances"].setdefault(name, []).extend(origin)
        merged["mixtures"] += inc["mixtures"]
        merged["props"] += inc["props"]
        merged["actions"] += inc["actions"]
        merged["models"] += inc["models"]
        merged["files"] += [f for f in inc["files"] if f not in merged["files"]]
    for key in _SINGLE:
        own = getattr(spec, key)
        if own is not None:
            merged[key] = own
    merged["places"].update(spec.places)
    for name, substance in spec.substances.items():
        merged["substances"].setdefault(name, []).append((str(path), substance))
    merged["mixtures"] += [(str(path), k, m) for k, m in enumerate(spec.mixtures)]
    merged["props"] += [(str(path), k, p) for k, p in enumerate(spec.props)]
    merged["actions"] += [(str(path), k, a) for k, a in enumerate(spec.actions)]
    merged["files"].append(str(path))
    if spec.model is not None:
        merged["models"].append((str(path), spec.model, spec.name, tuple(merged["files"])))
    return merged


# --------------------------------------------------------------------------- checking


def _where(origin: tuple[str, int, Any], path: Path, section: str) -> str:
    file, k, item = origin
    name = getattr(item, "name", "")
    label = f"{section}[{k}] ({name})" if name else f"{section}[{k}]"
    return label if file == str(path) else f"{label} from {Path(file).parent.name}"


def _check(path: Path, s: dict[str, Any], problems: list[Problem]) -> Task:
    table: TableSpec = s["table"] or TableSpec()
    if s["areas"] is None:
        problems.append(Problem("areas", "the inside and outside areas (areas.inside, areas.outside)"))
    areas: AreasSpec | None = s["areas"]
    half = np.array(table.size) / 2
    if resolve_model(table.model) is None:
        problems.append(Problem("table.model", "a model file in urdf/ or pybullet_data", repr(table.model)))
    if areas is not None:
        for name in ("inside", "outside"):
            rect = getattr(areas, name)
            if not (rect.min[0] < rect.max[0] and rect.min[1] < rect.max[1]):
                problems.append(Problem(f"areas.{name}", "min below max in x and y", f"{rect.min}..{rect.max}"))
            if not (abs(np.array(rect.min)) <= half + 1e-9).all() or not (abs(np.array(rect.max)) <= half + 1e-9).all():
                problems.append(Problem(f"areas.{name}", f"a rectangle on the {table.size[0]} x "
                                        f"{table.size[1]} m table top", f"{rect.min}..{rect.max}"))
        if not (areas.outside.contains(*areas.inside.min) and areas.outside.contains(*areas.inside.max)):
            problems.append(Problem("areas.inside", "a rectangle within areas.outside"))
    for name, xy in s["places"].items():
        if not (abs(np.array(xy)) <= half).all():
            problems.append(Problem(f"places.{name}", "a point on the table top", str(xy)))

    footprints: list[tuple[str, np.ndarray]] = []
    for key in ("robot", "bear"):
        agent = s[key]
        if agent is None:
            continue
        model = resolve_model(agent.model)
        if model is None:
            problems.append(Problem(f"{key}.model", "a model file in urdf/ or pybullet_data", repr(agent.model)))
            continue
        try:
            ext = urdf_extent(str(model), base_link_only=True)
        except UrdfError as err:
            problems.append(Problem(f"{key}.model", "a readable URDF", str(err)))
            continue
        footprints.append((key, ext.footprint(*agent.base, agent.yaw)))

    substances = _substances(path, s, problems)
    names: dict[str, str] = {}
    props: list[PropSpec] = []
    for origin in s["props"]:
        prop: PropSpec = origin[2]
        where = _where(origin, path, "props")
        if prop.name in names:
            problems.append(Problem(f"{where}.name", "a name no other prop has", f"{prop.name!r}, "
                                    f"also {names[prop.name]}"))
            continue
        names[prop.name] = where
        props.append(prop)
        _check_colour(prop.colour, f"{where}.colour", problems)
        if prop.content is not None and prop.content not in substances.contents:
            problems.append(Problem(f"{where}.content", f"{EMPTY} or a substance of the task "
                                    f"({_listed(substances.by_name)})", repr(prop.content)))
        if prop.supplies is not None and prop.supplies not in substances:
            problems.append(Problem(f"{where}.supplies", f"a substance of the task ({_listed(substances.by_name)})",
                                    repr(prop.supplies)))
        model = resolve_model(prop.model)
        if model is None:
            problems.append(Problem(f"{where}.model", "a model file in urdf/ (or pybullet_data)", repr(prop.model)))
            continue
        try:
            ext = urdf_extent(str(model))
        except UrdfError as err:
            problems.append(Problem(f"{where}.model", "a readable URDF", f"{prop.model}: {err}"))
            continue
        _check_links(prop, str(model), substances, where, problems)
        poly = ext.footprint(*prop.position, prop.yaw)
        if not (np.abs(poly) <= half + 1e-9).all():
            problems.append(Problem(f"{where}.position", f"a place where the whole prop stands on the "
                                    f"table top (|x| <= {half[0]}, |y| <= {half[1]})", str(prop.position)))
        elif areas is not None and not areas.outside.contains(*prop.position):
            problems.append(Problem(f"{where}.position", "a point inside areas.outside or areas.inside",
                                    str(prop.position)))
        for other, other_poly in footprints:
            if _overlap(poly, other_poly):
                problems.append(Problem(f"{where}.position", f"a place clear of {other}", str(prop.position)))
        footprints.append((f"prop {prop.name}", poly))

    actions, by_file = _expand_actions(path, s, substances, problems)
    if not actions:
        problems.append(Problem("actions", "at least one action"))
    models = [DeclaredModel(file, spec, tuple(by_file.get(file, ())), task_name, files)
              for file, spec, task_name, files in s["models"]]
    if problems:
        return None  # type: ignore[return-value]
    return Task(name=s["name"], description=s["description"], path=str(path), table=table,
                areas=areas, places=dict(s["places"]), camera=s["camera"] or CameraSpec(),
                human=s["human"] or HumanSpec(), robot=s["robot"], bear=s["bear"],
                props=tuple(props), actions=actions, models=tuple(models), substances=substances,
                files=tuple(s["files"]))


def _check_links(prop: PropSpec, model: str, substances: Substances, where: str, problems: list[Problem]) -> None:
    """A container's model has the links its content shows on; a source's, those it gives from."""
    needs = {}
    if prop.content is not None:
        needs["a container"] = CONTAINER_LINKS
    form = substances.form(prop.supplies) if prop.supplies is not None else None
    if form is not None:
        needs[f"a source of a {form}"] = SOURCE_LINKS[form]
    links = urdf_links(model)
    for role, wanted in needs.items():
        missing = [link for link in wanted if link not in links]
        if missing:
            problems.append(Problem(f"{where}.model", f"a model with the links {role} needs ({', '.join(wanted)})",
                                    f"{prop.model} has no {', '.join(missing)}"))


def _listed(names) -> str:
    return ", ".join(names) or "none declared: see substances:"


def _check_colour(c, where: str, problems: list[Problem]) -> bool:
    if c is None:
        return True
    if isinstance(c, str):
        if c not in NAMED_COLOURS:
            problems.append(Problem(where, f"a colour name ({', '.join(NAMED_COLOURS)}) or [r, g, b] in 0..1",
                                    repr(c)))
            return False
    elif not all(0.0 <= v <= 1.0 for v in c):
        problems.append(Problem(where, "[r, g, b] or [r, g, b, a] with values in 0..1", str(c)))
        return False
    return True


def _substances(path: Path, s: dict[str, Any], problems: list[Problem]) -> Substances:
    """The task's substances and mixtures (its own and its includes'), checked: a name other
    than empty, a colour, mixtures of declared substances giving a declared one, no substance
    made out of itself, and files that declare one substance agreeing on it."""
    declared: dict[str, SubstanceSpec] = {}
    for name, origins in s["substances"].items():
        file, first = origins[0]
        where = f"substances.{name}" + ("" if file == str(path) else f" from {Path(file).parent.name}")
        if any(spec != first for _, spec in origins[1:]):
            problems.append(Problem(where, "the files that declare it to agree on its colour and form",
                                    ", ".join(f"{Path(f).parent.name}: {sp.colour} {sp.form}" for f, sp in origins)))
        if name == EMPTY:
            problems.append(Problem(where, f"a name other than {EMPTY} (what a container holds when it holds "
                                    "nothing)", repr(name)))
            continue
        if _check_colour(first.colour, f"{where}.colour", problems):
            declared[name] = first
    mixtures: list[tuple[tuple[str, str], str]] = []
    seen: dict[frozenset, str] = {}
    for file, k, mixture in s["mixtures"]:
        m: MixtureSpec = mixture
        where = f"mixtures[{k}]" + ("" if file == str(path) else f" from {Path(file).parent.name}")
        bad = [(f"of[{i}]", name) for i, name in enumerate(m.of) if name not in declared]
        bad += [("gives", m.gives)] if m.gives not in declared else []
        for key, name in bad:
            problems.append(Problem(f"{where}.{key}", f"a substance of the task ({_listed(declared)})", repr(name)))
        if bad:
            continue
        if m.of[0] == m.of[1]:
            problems.append(Problem(f"{where}.of", "two different substances", repr(list(m.of))))
            continue
        pair = frozenset(m.of)
        if pair in seen and seen[pair] != m.gives:
            problems.append(Problem(f"{where}.gives", f"what the other mixture of {m.of[0]} and {m.of[1]} gives "
                                    f"({seen[pair]})", repr(m.gives)))
            continue
        seen[pair] = m.gives
        mixtures.append((tuple(m.of), m.gives))
    loop = cycle(mixtures)
    if loop:
        problems.append(Problem("mixtures", "no substance made, mixture by mixture, out of itself",
                                " <- ".join(loop)))
        mixtures = []
    made_of = ingredients({n: () for n in declared}, mixtures)
    return Substances({name: Substance(name, rgba(spec.colour), spec.form, made_of[name])
                       for name, spec in declared.items()},
                      tuple(dict.fromkeys(Mixture(of, gives) for of, gives in mixtures)))


def _overlap(a: np.ndarray, b: np.ndarray, tolerance: float = 1e-3) -> bool:
    """Separating-axis test for two convex polygons; touching within `tolerance` is fine."""
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        for edge in edges:
            axis = np.array([-edge[1], edge[0]])
            norm = np.linalg.norm(axis)
            if norm == 0:
                continue
            axis /= norm
            pa, pb = a @ axis, b @ axis
            if pa.max() <= pb.min() + tolerance or pb.max() <= pa.min() + tolerance:
                return False
    return True


def _expand_actions(path: Path, s: dict[str, Any], substances: Substances,
                    problems: list[Problem]) -> tuple[dict[str, TaskAction], dict[str, list[TaskAction]]]:
    """The concrete actions by name, and each file's own actions (an intention model's).

    Two files may both declare an action (`stop`) if they agree on what the human does; what
    each file's model says of it (`when`, `then`, `says`, `cue`) is its own."""
    view = TaskView({p[2].name: p[2] for p in s["props"]}, s["places"], substances)
    actions: dict[str, TaskAction] = {}
    by_file: dict[str, list[TaskAction]] = {}
    for origin in s["actions"]:
        spec: ActionSpec = origin[2]
        where = _where(origin, path, "actions")
        templated = "{target}" in spec.name
        if templated and spec.targets is None:
            problems.append(Problem(f"{where}.targets", "the props that {target} stands for"))
            continue
        if not templated and spec.targets is not None:
            problems.append(Problem(f"{where}.name", "a name with {target} in it, since targets is given",
                                    repr(spec.name)))
            continue
        if spec.targets is None:
            triples = [(spec.name, spec.target, spec.target)]
        elif isinstance(spec.targets, dict):
            triples = [(spec.name.replace("{target}", word), prop, word) for word, prop in spec.targets.items()]
        else:
            triples = [(spec.name.replace("{target}", prop), prop, prop) for prop in spec.targets]
        for name, target, word in triples:
            fill = _filler(target)
            says = spec.says.replace("{target}", word or "") if spec.says is not None else None
            cue = spec.cue
            if cue is not None:
                cue = dataclasses.replace(cue, near=fill(cue.near), prop=fill(cue.prop))
            action = TaskAction(name=" ".join(name.split()), motion=spec.motion, target=target, to=spec.to,
                            into=spec.into, source=spec.source, behaviour=spec.behaviour,
                            gesture=spec.gesture, says=says, when=fill(dict(spec.when)),
                            then=fill(dict(spec.then)), cue=cue, assist=spec.assist,
                            word=word if templated else None, where=where)
            bad = check_action(action, view, where)
            if bad:
                problems.extend(bad)
                continue
            mine = by_file.setdefault(origin[0], [])
            if any(a.name == action.name for a in mine) or (
                    action.name in actions and _performed(actions[action.name]) != _performed(action)):
                problems.append(Problem(f"{where}.name", "a name no other action has", repr(action.name)))
                continue
            actions.setdefault(action.name, action)
            mine.append(action)
    return actions, by_file


def _performed(action: TaskAction) -> tuple:
    """What the simulated human does for an action (two files declaring one must agree)."""
    return (action.motion, action.target, action.to, action.into, action.source, action.behaviour, action.gesture)


def _filler(target: str | None):
    """Replaces `{target}` by the target prop in every string of a condition or effect."""

    def fill(value):
        if isinstance(value, str):
            return value.replace("{target}", target) if target is not None else value
        if isinstance(value, dict):
            return {fill(k): fill(v) for k, v in value.items()}
        if isinstance(value, list | tuple):
            return [fill(v) for v in value]
        return value

    return fill


def as_dict(task: Task) -> dict[str, Any]:
    """A plain-data view of a task (for --json output)."""
    return dataclasses.asdict(task)


def with_camera_size(task: Task, width: int | None, height: int | None) -> Task:
    """The task with its overhead camera resized (BadInput naming `width` or `height` outside
    16..2048 pixels)."""
    if width is None and height is None:
        return task
    try:
        camera = dataclasses.replace(task.camera, width=width or task.camera.width,
                                     height=height or task.camera.height)
    except ValidationError:
        raise BadInput("width" if width is not None and not 16 <= width <= 2048 else "height",
                       Problem("", "16..2048 pixels", f"{width} x {height}")) from None
    return dataclasses.replace(task, camera=camera)
