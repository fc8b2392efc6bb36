"""The layers of DESIGN.md hold through every import, for every package of testbed/.

`RULES` below is DESIGN.md's layer diagram and its rules as data: for each package, the
packages it may import and the libraries that importing it must never load. Each rule is
checked two ways:

- **`sys.modules`**: a fresh interpreter imports every module of the package and lists what
  got loaded (importing the viewer must not load pybullet at all; a model must not load the
  simulator through some helper);
- **the import graph** of `testbed/`, read from the source (every import statement, also
  those under `if TYPE_CHECKING:` and inside functions): each package imports only what its
  rule allows (downwards, never a sibling of its own row), uses no other package's private
  names (DESIGN.md: "none imports another's insides"), and has no import cycle (among the
  imports that run: a type-only import under `if TYPE_CHECKING:` is how a cycle is broken).
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path
from typing import NamedTuple

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "testbed"


class Rule(NamedTuple):
    may_import: frozenset[str]  # the packages of testbed/ it may import (its own modules aside)
    never_loads: frozenset[str]  # libraries that importing all of it must not load
    design: str  # what DESIGN.md says


def _rule(may_import, never_loads, design: str) -> Rule:
    return Rule(frozenset(may_import), frozenset(never_loads), design)


#: DESIGN.md's layers, bottom to top:
#:
#:     cli                                  the command line: composes everything
#:     envs                                 Gymnasium / PettingZoo: the app's loop and the validator
#:     app  authoring  sweep  evaluate      the app row: each composes the layers below, none
#:     training                             imports another (authoring, sweep and evaluate run the
#:                                          app's headless loop)
#:     viewer                               mirrors the scene; never calls pybullet
#:     perception  intent  hbkn  predict    pure models: no pybullet, no viser (predict: the
#:                                          predictor interface, on intent's compiled models)
#:     sim                                  PyBullet: knows nothing of models or viewer
#:     tasks  contract                      the bottom: task files, the types that cross layers
#:     batch  report                        job infrastructure and its figures, under the app row
#:     errors  paths  machine               top-level modules every layer may use
TOP_LEVEL = {"errors", "paths", "machine"}
BOTTOM = TOP_LEVEL | {"tasks", "contract"}
MODELS = {"perception", "intent", "hbkn", "predict"}
BELOW_THE_APPS = BOTTOM | {"sim"} | MODELS | {"viewer"}
APP_ROW = {"app", "authoring", "sweep", "evaluate", "training"}
PHYSICS, BROWSER, NETWORKS, IMAGES = "pybullet", "viser", "torch", "cv2"
HEAVY = {"numpy", PHYSICS, BROWSER, NETWORKS, IMAGES}

RULES: dict[str, Rule] = {
    "errors": _rule((), HEAVY, "errors every layer raises: below everything, importing nothing"),
    "paths": _rule((), HEAVY, "where the project's folders are: below everything"),
    "machine": _rule((), HEAVY, "what machine a benchmark ran on: below everything"),
    "contract": _rule(TOP_LEVEL, {PHYSICS, BROWSER, NETWORKS, IMAGES},
                      "the contract types that cross layers (scene description, snapshot, frame): plain data"),
    "tasks": _rule(TOP_LEVEL, {PHYSICS, BROWSER, NETWORKS, IMAGES},
                   "task files: typed, validated specs, the bottom layer"),
    "batch": _rule({"errors"}, {PHYSICS, "ray"},
                   "infrastructure under sweep and authoring, importing nothing of the project but errors"),
    "report": _rule({"errors"}, {PHYSICS, BROWSER, NETWORKS},
                    "intervals and figures for batch runs, importing nothing of the project but errors"),
    "sim": _rule(BOTTOM, {BROWSER, NETWORKS}, "sim knows nothing of models or viewer"),
    "perception": _rule(BOTTOM, {PHYSICS, BROWSER}, "perception never imports pybullet or viser"),
    "intent": _rule(BOTTOM, {PHYSICS, BROWSER}, "intent never imports pybullet or viser"),
    "hbkn": _rule(BOTTOM, {PHYSICS, BROWSER}, "hbkn never imports pybullet or viser"),
    "predict": _rule(BOTTOM | {"intent"}, {PHYSICS, BROWSER, NETWORKS},
                     "predictors are pure models on intent's compiled ones: no pybullet, no viser, and torch "
                     "only where a predictor is fitted"),
    "viewer": _rule(BOTTOM | MODELS, {PHYSICS},
                    "viewer never calls pybullet: it receives a scene description once and poses each tick"),
    "app": _rule(BELOW_THE_APPS, (), "the loop: composes the layers below, imports no sibling of its row"),
    "training": _rule(BELOW_THE_APPS, (), "composes sim and perception like app does, a sibling of app"),
    "authoring": _rule(BELOW_THE_APPS | {"batch", "app"}, (),
                       "the task tools: run the app's loop headless on batch's pools; no other sibling"),
    "sweep": _rule(BELOW_THE_APPS | {"batch", "report", "app"}, (),
                   "batch runs of scenarios: run the app's loop on batch's pools; no other sibling"),
    "evaluate": _rule(BELOW_THE_APPS | {"batch", "report", "app"}, (PHYSICS, BROWSER),
                      "predictors scored on what perception recorded, on batch's pools; the scene (the app's "
                      "headless loop) only for --in-scene, imported when such a job runs"),
    "envs": _rule(BELOW_THE_APPS | {"app", "authoring", "batch", "report"}, (BROWSER,),
                  "the Gymnasium and PettingZoo environments: the app's headless loop (physical mode) and the "
                  "validator's checks, above the app row; never the browser"),
    "cli": _rule(BELOW_THE_APPS | APP_ROW | {"batch", "report", "envs"}, (), "on top: composes every layer"),
}

#: Private names of other libraries that our packages may touch (a name our own packages also
#: define would otherwise read as reaching into one of them).
FOREIGN_PRIVATE = {"_actions": "argparse's list of a parser's arguments (the one way to read them)"}


def _package_of(module: str) -> str:
    """testbed.sim.world -> sim; testbed.errors -> errors; testbed -> '' (the root)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _packages_on_disk() -> set[str]:
    """Every sub-package (a folder of modules, with or without `__init__.py`) and top-level module."""
    return ({p.name for p in PACKAGE.iterdir() if p.is_dir() and any(p.glob("*.py"))}
            | {p.stem for p in PACKAGE.glob("*.py") if p.stem != "__init__"})


def test_every_package_of_testbed_has_a_rule():
    assert _packages_on_disk() == set(RULES), "a package without a rule (or a rule without a package)"
    for name, rule in RULES.items():
        assert rule.may_import <= set(RULES) and name not in rule.may_import, name


# ------------------------------------------------------------------------------ sys.modules


def _loaded_after_importing(package: str) -> set[str]:
    """Top-level modules in `sys.modules` after importing every module of `package` (all its
    sub-packages too; a package's `__main__` is a program, not a module to import)."""
    code = ("import sys, pkgutil, importlib\n"
            f"p = importlib.import_module({package!r})\n"
            "for m in pkgutil.walk_packages(getattr(p, '__path__', []), p.__name__ + '.'):\n"
            "    if not m.name.endswith('.__main__'):\n"
            "        importlib.import_module(m.name)\n"
            "print(' '.join(sorted({m.split('.')[0] for m in sys.modules})))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                         cwd=PACKAGE.parent)
    assert out.returncode == 0, out.stderr
    return set(out.stdout.split())


@pytest.mark.parametrize("package", [p for p, rule in RULES.items() if rule.never_loads])
def test_a_package_loads_nothing_it_must_not(package):
    rule = RULES[package]
    loaded = _loaded_after_importing(f"testbed.{package}")
    assert "testbed" in loaded  # the probe did import the package
    banned = sorted(loaded & rule.never_loads)
    assert banned == [], f"importing testbed.{package} loads {banned} (DESIGN.md: {rule.design})"


# ------------------------------------------------------------------------------ the import graph


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _sources() -> dict[str, ast.Module]:
    return {_module_name(p): ast.parse(p.read_text(), str(p)) for p in PACKAGE.rglob("*.py")}


def _statements(tree: ast.AST, runtime_only: bool):
    """Every node of a module; with `runtime_only`, none under `if TYPE_CHECKING:`."""
    for node in ast.iter_child_nodes(tree):
        if runtime_only and isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for other in node.orelse:
                yield other
                yield from _statements(other, runtime_only)
            continue
        yield node
        yield from _statements(node, runtime_only)


def _import_graph(runtime_only: bool = False) -> dict[str, set[str]]:
    """Module -> the project's modules it imports, from every import statement in its source
    (with `runtime_only`, those under `if TYPE_CHECKING:` left out)."""
    sources = _sources()
    graph = {}
    for name, tree in sources.items():
        package = name if any(m.startswith(name + ".") for m in sources) else name.rpartition(".")[0]
        targets = set()
        for node in _statements(tree, runtime_only):
            if isinstance(node, ast.Import):
                targets.update(a.name for a in node.names)
            elif isinstance(node, ast.ImportFrom):
                module = node.module or ""
                if node.level:  # a relative import, resolved against the module's own package
                    base = package.split(".")[:len(package.split(".")) - node.level + 1]
                    module = ".".join(base + ([module] if module else []))
                targets.add(module)
                targets.update(f"{module}.{a.name}" for a in node.names)
        graph[name] = {t for t in targets if t in sources and t != name}
    return graph


def _cycle(graph: dict[str, set[str]], within: str) -> list[str] | None:
    """One import cycle among the modules under `within`, or None."""
    nodes = {n for n in graph if n == within or n.startswith(within + ".")}
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph[node] & nodes):
            if state.get(nxt) == 1:
                return path[path.index(nxt):] + [nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        path.pop()
        state[node] = 2
        return None

    for node in sorted(nodes):
        if node not in state and (found := visit(node)):
            return found
    return None


@pytest.mark.parametrize("package", sorted(RULES))
def test_a_package_imports_only_what_its_layer_may(package):
    rule = RULES[package]
    wrong = sorted(f"{m} imports {t}" for m, targets in _import_graph().items() if _package_of(m) == package
                   for t in targets if _package_of(t) not in rule.may_import | {package})
    assert wrong == [], f"DESIGN.md: {rule.design}; but\n  " + "\n  ".join(wrong)


def test_the_package_root_imports_nothing_of_the_project():
    assert _import_graph()["testbed"] == set()


@pytest.mark.parametrize("package", sorted(p for p in RULES if (PACKAGE / p).is_dir()))
def test_a_package_has_no_import_cycle(package):
    cycle = _cycle(_import_graph(runtime_only=True), f"testbed.{package}")
    assert cycle is None, "an import cycle: " + " -> ".join(cycle)


def test_the_project_has_no_import_cycle():
    cycle = _cycle(_import_graph(runtime_only=True), "testbed")
    assert cycle is None, "an import cycle: " + " -> ".join(cycle)


def test_the_cycle_finder_finds_a_cycle():
    graph = {"p.a": {"p.b"}, "p.b": {"p.c"}, "p.c": {"p.a"}, "p.d": set()}
    assert _cycle(graph, "p") == ["p.a", "p.b", "p.c", "p.a"]
    assert _cycle({"p.a": {"p.b"}, "p.b": set()}, "p") is None


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def _private_names(sources: dict[str, ast.Module]) -> dict[str, set[str]]:
    """Package -> the private names it defines: `_functions`, `_Classes`, `_CONSTANTS`, and
    the `_attributes` it assigns (`self._grip = ...`)."""
    out: dict[str, set[str]] = {}
    for name, tree in sources.items():
        names = out.setdefault(_package_of(name), set())
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef) and _private(node.name):
                names.add(node.name)
            elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store) and _private(node.attr):
                names.add(node.attr)
            elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store) and _private(node.id):
                names.add(node.id)
    return out


def test_no_package_uses_another_package_s_private_names():
    """DESIGN.md: "none imports another's insides". A module may import or call a private name
    (`_show`, `hand._grip`) only of its own package."""
    sources = _sources()
    defined = _private_names(sources)
    wrong = []
    for name, tree in sources.items():
        own = _package_of(name)
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("testbed.") \
                    and _package_of(node.module) != own:
                wrong += [f"{name}:{node.lineno} imports {node.module}.{a.name}" for a in node.names if _private(a.name)]
            elif isinstance(node, ast.Attribute) and _private(node.attr) and node.attr not in FOREIGN_PRIVATE \
                    and not (isinstance(node.value, ast.Name) and node.value.id in ("self", "cls")) \
                    and node.attr not in defined.get(own, set()):
                owners = sorted(p for p, names in defined.items() if node.attr in names)
                if owners:
                    wrong.append(f"{name}:{node.lineno} uses {ast.unparse(node)}, private to {', '.join(owners)}")
    assert wrong == [], "another package's insides:\n  " + "\n  ".join(wrong)


def test_the_private_name_check_sees_an_attribute_reached_into():
    tree = ast.parse("def f(world):\n    return world.human.hand._grip\n")
    defined = _private_names({"testbed.sim.hand": ast.parse("class Hand:\n    def __init__(self):\n        self._grip = 1\n")})
    reached = [n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute) and _private(n.attr)]
    assert reached == ["_grip"] and "_grip" in defined["sim"]


def test_no_module_of_sim_imports_the_world_back():
    graph = _import_graph()
    back = sorted(m for m, targets in graph.items()
                  if m.startswith("testbed.sim.") and m != "testbed.sim.world" and "testbed.sim.world" in targets)
    assert back == [], f"{back} import testbed.sim.world"
    assert {"testbed.sim.human", "testbed.sim.robot", "testbed.sim.bear"} <= graph["testbed.sim.world"]


VIEWER_WITHOUT_PHYSICS = """
import sys, time
from testbed.contract.scene import BodyDescription, LinkDescription, SceneDescription, VisualShape
from testbed.contract.snapshot import BodyState, Pose, Snapshot, TaskState
from testbed.viewer.probe import ViserProbe
from testbed.viewer.server import Viewer
from testbed.viewer.state import StatusView, ViewState

box = VisualShape("box", (0.1, 0.1, 0.1), (0.2, 0.4, 0.9, 1.0), Pose((0, 0, 0), (0, 0, 0, 1)))
scene = SceneDescription("handmade", (BodyDescription("crate", (LinkDescription("base", (box,)),)),))
viewer = Viewer(port=0, read_only=True)
viewer.show_scene(scene, ["stop"], ["handmade"])
probe = ViserProbe(viewer.url)
where = (0.3, -0.2, 0.8)
crate = BodyState("crate", Pose(where, (0, 0, 0, 1)), {"base": Pose(where, (0, 0, 0, 1))})
task = TaskState(areas={}, held={}, contents={}, stack=(), gestures={}, motions={})
viewer.publish(ViewState(Snapshot(1, 0.1, {"crate": crate}, task), StatusView("handmade", 1, 0.1, 30.0, True, 1.0)))
ok = probe.wait_for(lambda r: r.positions.get("/scene/crate/base") is not None, timeout=20)
print(ok, probe.snapshot().positions.get("/scene/crate/base"), "pybullet" in sys.modules)
probe.close()
viewer.close()
"""


def test_a_viewer_runs_without_physics_fed_snapshots_made_by_hand():
    """DESIGN.md: a viewer process fed snapshots from elsewhere needs no simulator at all."""
    out = subprocess.run([sys.executable, "-c", VIEWER_WITHOUT_PHYSICS], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    ok, *position, physics = out.stdout.split()
    assert ok == "True" and physics == "False"
    assert [float(v.strip("(),")) for v in position] == pytest.approx([0.3, -0.2, 0.8])


def test_no_class_is_defined_twice_under_one_name():
    """A name means one thing across the package (a scenario's step is no MDP step, a validation
    stage no simulator stage)."""
    defined: dict[str, list[str]] = {}
    for path in PACKAGE.rglob("*.py"):
        for node in ast.parse(path.read_text(), str(path)).body:
            if isinstance(node, ast.ClassDef):
                defined.setdefault(node.name, []).append(str(path.relative_to(PACKAGE.parent)))
    assert len(defined) > 100
    assert {name: files for name, files in defined.items() if len(files) > 1} == {}
