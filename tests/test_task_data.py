"""A task is data all the way down: substances, mixtures and any number of containers come
from the task file, every motion is one entry of one registry, and the simulator refuses only
what is physically impossible (whether an action is allowed is the model's `when:` alone).

The milk-tea task (a teapot of tea, a jug of milk, tea + milk gives milk tea) and the task with
two cups are task files alone: each goes through `validate --physical`, `record`, `compile`
and its wrong-step scenario in the real scene, as a new user would run them."""

from __future__ import annotations

import ast
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from testbed.errors import BadInput
from testbed.paths import PROJECT_ROOT
from testbed.tasks.loader import load_task
from testbed.tasks.motions import MOTIONS
from testbed.tasks.substances import EMPTY

TASKS = PROJECT_ROOT / "tasks"
PACKAGE = PROJECT_ROOT / "testbed"
#: The new tasks, each with the wrong-step scenario it ships.
NEW_TASKS = {"milk_tea": "milk_first", "two_cups": "pot_down_too_soon"}


def cli(*args, timeout=900):
    return subprocess.run([sys.executable, "-m", "testbed.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


def ok(out) -> dict:
    assert out.returncode == 0, out.stdout + out.stderr
    return json.loads(out.stdout)


# ----------------------------------------------------------------------------- substances


def test_the_substances_and_what_they_mix_into_come_from_the_task_file():
    coffee = load_task("coffee_making").substances
    assert coffee.contents == (EMPTY, "water", "coffee_powder", "water_coffee")
    assert coffee.form("water") == "liquid" and coffee.form("coffee_powder") == "solid"
    assert coffee.mix(EMPTY, "water") == "water"
    assert coffee.mix("water", "coffee_powder") == coffee.mix("coffee_powder", "water") == "water_coffee"
    assert coffee.mix("water_coffee", "water") == coffee.mix("water_coffee", "coffee_powder") == "water_coffee"
    tea = load_task("milk_tea").substances
    assert tea.mix("tea", "milk") == tea.mix("milk", "tea") == "milk_tea"
    assert tea.mix("milk_tea", "tea") == "milk_tea"  # more of what it is made of
    assert load_task("cube_stacking").substances.contents == (EMPTY,)


def _code_names(path: Path) -> set[str]:
    """The identifiers and string constants of a module's code (not its docstrings or comments)."""
    tree = ast.parse(path.read_text(), str(path))
    docstrings = {id(node.body[0].value) for node in ast.walk(tree)
                  if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef)
                  and node.body and isinstance(node.body[0], ast.Expr) and isinstance(node.body[0].value, ast.Constant)}
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docstrings:
            out.update(node.value.replace("-", " ").replace("_", " _ ").split())
            out.add(node.value)
        elif isinstance(node, ast.Name):
            out.add(node.id)
        elif isinstance(node, ast.Attribute):
            out.add(node.attr)
    return out


def test_no_python_file_names_a_substance():
    """Every substance a shipped task declares lives in its task file, none in testbed/."""
    substances = {name for folder in TASKS.iterdir() if (folder / "task.yaml").is_file()
                  for name in load_task(folder.name).substances.by_name}
    assert {"water", "coffee_powder", "water_coffee", "tea", "milk", "milk_tea"} <= substances
    named = {str(p.relative_to(PROJECT_ROOT)): sorted(_code_names(p) & substances) for p in PACKAGE.rglob("*.py")}
    assert {file: names for file, names in named.items() if names} == {}


# ----------------------------------------------------------------------------- motions


def test_no_motion_chain_outside_the_registry():
    """Nothing in testbed/ compares an action's motion with a motion's name: what a motion
    does is its registry entry's (testbed/tasks/motions.py)."""
    motions = set(MOTIONS)
    chains = []
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if not isinstance(node, ast.Compare):
                continue
            sides = [node.left, *node.comparators]
            on_motion = any(isinstance(s, ast.Attribute) and s.attr == "motion" for s in sides)
            names = {c.value for s in sides for c in ast.walk(s) if isinstance(c, ast.Constant)}
            if on_motion and names & motions:
                chains.append(f"{path.relative_to(PROJECT_ROOT)}:{node.lineno}")
    assert chains == []


def test_every_motion_names_blocks_the_human_has_and_gestures_of_table_1():
    from testbed.sim.human import BLOCKS
    from testbed.tasks.spec import GESTURES

    for entry in MOTIONS.values():
        assert entry.script and {part.block for part in entry.script} <= set(BLOCKS), entry.name
        assert entry.gesture is None or entry.gesture in GESTURES
    assert [e.name for e in MOTIONS.values() if e.ends_trial] == ["stop"]
    assert {e.name: e.arm for e in MOTIONS.values() if e.arm} == {"place": "to", "stack": "to", "unstack": "home"}


def test_the_simulator_refuses_only_what_is_physically_impossible(build_world):
    """Without the model's rule book the human stacks blue twice (the model forbids it, the
    physics does not); a hand that holds a prop cannot take another, nor pour with a pot it
    does not hold (tests/test_coffee.py); with the rule book the model refuses, with its `when:`."""
    from testbed.app.rules import with_rules
    from testbed.sim.world import HumanCommand

    world = build_world("cube_stacking", seed=2)
    world.perform("place blue")
    world.perform("place blue")  # the model's when: {stack: {lacks: cube_blue}} is not the simulator's
    assert world.task_state().stack == ("cube_blue",)
    assert not [e for e in world.events if e.kind == "refused"]
    with_rules(world)
    world.submit(HumanCommand("place blue"))
    world.run_until_idle()
    (refused,) = [e.message for e in world.events if e.kind == "refused"]
    assert "stack: {lacks: cube_blue}" in refused and "cube_stacking" in refused



def test_a_prop_the_arm_holds_cannot_be_taken(build_world):
    from testbed.sim.world import RobotAssist

    world = build_world("cube_stacking", seed=4)
    world.submit(RobotAssist("cube_green", "stack"))
    while world.robot.held != "cube_green":
        world.step()
        assert world.time < 30
    with pytest.raises(BadInput, match="another hand holds it"):
        world.human.start("place green")


def test_the_pour_shows_the_gesture_its_action_names(tmp_path, build_world):
    """The human reads each action's `gesture`: a pour declared with Hold is poured in Hold."""
    folder = tmp_path / "coffee_hold"
    shutil.copytree(TASKS / "coffee_making", folder, ignore=shutil.ignore_patterns("compiled", "demonstrations",
                                                                                   "scenarios"))
    path = folder / "task.yaml"
    path.write_text(path.read_text().replace("    into: cup\n    gesture: GripTrans", "    into: cup\n    gesture: Hold",
                                             1))
    assert load_task(path).actions["pour water"].gesture == "Hold"
    world = build_world(path, seed=1)
    for name in ("grasp cup", "place cup", "grasp pot"):
        world.perform(name)
    world.human.start("pour water")
    seen = []
    while world.human.busy:
        world.step()
        seen.append(world.task_state().gestures["hand_right"])
    assert seen.count("Hold") > 0.8 * len(seen) and world.task_state().contents["cup"] == "water"


def test_a_scenario_step_the_model_forbids_is_refused_by_the_model(tmp_path):
    scenario = tmp_path / "milk_into_nothing.yaml"
    scenario.write_text("task: milk_tea\nseed: 1\nsteps:\n  - human: grasp jug\n  - human: pour milk\n"
                        "    expect: place jug\n")
    out = cli("scenario", "run", scenario, timeout=300)
    assert out.returncode == 2, out.stdout + out.stderr
    assert f"{scenario}: line 5: steps[1].human: expected content: tea" in out.stderr
    assert "milk_tea's when:" in out.stderr and "state" in out.stderr


# ----------------------------------------------------------------------------- one learning path


def test_compile_learns_nothing_from_a_recording_made_in_another_scene(tmp_path):
    """A copy of cube_stacking with two more cubes, its three-cube recordings beside it."""
    from test_task_models import cubes_task

    folder = tmp_path / "five_cubes"
    path = cubes_task(folder, ("blue", "green", "red", "yellow", "purple"))
    shutil.copytree(TASKS / "cube_stacking" / "demonstrations", folder / "demonstrations")
    out = cli("task", "compile", path, timeout=300)
    assert out.returncode == 2
    assert "recorded in the scene task five_cubes builds now" in out.stderr
    assert "100 of 100 trials recorded in scene" in out.stderr
    assert "testbed task record" in out.stderr and "--source symbolic" in out.stderr
    assert not (folder / "compiled").exists()  # nothing learned, nothing written
    doc = ok(cli("task", "compile", path, "--source", "symbolic", "--json", timeout=300))
    assert doc["compiled"][0]["source"] == "symbolic"


def test_the_scene_suggests_from_the_compiled_model_and_recompiles_a_stale_one(tmp_path):
    """What `task compile` wrote is what the intention agent suggests from; an edited task file
    makes the compiled model stale, and the next scene compiles it again before suggesting."""
    from testbed.intent.compiled import compiled_path, current, learned_policy
    from testbed.intent.task_model import model_of

    folder = tmp_path / "two_cups"
    shutil.copytree(TASKS / "two_cups", folder, ignore=shutil.ignore_patterns("compiled", "demonstrations"))
    model = model_of(load_task(folder))
    learned = learned_policy(model)
    doc = json.loads(compiled_path(model, "left_then_right").read_text())
    assert learned.policy_names() == [s["irl"] for s in doc["states"]]
    text = (folder / "task.yaml").read_text()
    (folder / "task.yaml").write_text(text.replace("says: fill the left cup", "says: fill the cup on the left"))
    edited = model_of(load_task(folder))
    assert current(edited, "left_then_right") is None  # stale: the task file changed
    again = learned_policy(edited)
    assert current(edited, "left_then_right")["inputs"] != doc["inputs"]
    assert again.policy_names() == learned.policy_names()


# ----------------------------------------------------------------------------- the new tasks, end to end


@pytest.mark.parametrize("task", sorted(NEW_TASKS))
def test_a_new_task_written_as_data_alone_goes_through_every_tool(tmp_path, task):
    folder = tmp_path / task
    shutil.copytree(TASKS / task, folder, ignore=shutil.ignore_patterns("compiled", "demonstrations"))
    report = ok(cli("task", "validate", folder, "--physical", "--out", tmp_path / "frames", "--json"))
    assert report["ok"] and report["physical"]["trials"] == 1 and report["physical"]["mismatches"] == []
    recorded = ok(cli("task", "record", folder, "--trials", "2", "--jobs", "2", "--json"))
    (demo,) = recorded["demonstrations"]
    assert demo["recorded"] == demo["trials"] == 2 and not demo["failed"]
    (compiled,) = ok(cli("task", "compile", folder, "--json"))["compiled"]
    assert compiled["compiled"] and compiled["source"] == "recorded" and compiled["trials"] == 2
    scenario = ok(cli("scenario", "run", folder / "scenarios" / f"{NEW_TASKS[task]}.yaml", "--json"))
    assert scenario["passed"], scenario
    corrections = [s for s in scenario["steps"] if s["expected_correction"]]
    assert corrections and all(s["correction"] for s in corrections)


def test_every_shipped_task_validates():
    """`testbed task validate` exits 0 on every task that ships, bear scenarios included."""
    from testbed.authoring.validate import validate
    from testbed.errors import EXIT_OK
    from testbed.tasks.loader import available_tasks

    shipped = available_tasks()
    assert {"bear_play", "coffee_making", "cube_sorting", "cube_stacking", "milk_tea", "table_setting",
            "tabletop", "two_cups"} <= set(shipped)
    for name in shipped:
        report = validate(TASKS / name)
        assert report.exit_code == EXIT_OK, "\n".join(report.lines())
