"""The scripted scenarios in the real scene: the simulated human acts, the camera renders,
perception and the intention model suggest, and every shipped scenario must pass.

Also the command line: `testbed scenario run` (JSON, JUnit, exit 0 / 1 / 2) and
`testbed policy` (Table 3's columns), and perception noise injected at a seeded rate.
"""

from __future__ import annotations

import json
import subprocess
import sys
from xml.etree import ElementTree as ET

import pytest
from irl_paper import TABLE_3, TABLE_3_TEXT_FREQUENCY_TASK_3

from testbed.paths import tasks_dir

INTENT_SCENARIOS = sorted(p for p in tasks_dir().glob("*/scenarios/*.yaml") if p.parent.parent.name != "bear_play"
                          and p.parent.parent.name != "tabletop")


def cli(*args, timeout=900):
    return subprocess.run([sys.executable, "-m", "testbed.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


@pytest.fixture(scope="module")
def perception():
    from testbed.app.perception_agent import PerceptionAgent

    return PerceptionAgent()


# Every intention scenario that ships (the parametrized test below runs each one): a glob that
# found fewer would silently run fewer.
SHIPPED = {"coffee_making": {"stop_early", "task3", "water_before_coffee"},
           "cube_sorting": {"arm_sorts_one"},
           "cube_stacking": {"fig10", "robot_assist", "two_wrong_in_a_row", "wrong_first_cube"},
           "table_setting": {"as_laid", "bowl_first", "cup_before_bowl", "cup_first"}}


def test_the_wrong_sequences_asked_for_are_shipped():
    names = {p.stem for p in INTENT_SCENARIOS}
    assert {"fig10", "wrong_first_cube", "two_wrong_in_a_row", "water_before_coffee", "stop_early"} <= names
    found = {(p.parent.parent.name, p.stem) for p in INTENT_SCENARIOS}
    missing = {(task, name) for task, names in SHIPPED.items() for name in names} - found
    assert not missing, f"shipped scenarios the glob did not find: {sorted(missing)}"


@pytest.mark.parametrize("path", INTENT_SCENARIOS, ids=lambda p: f"{p.parent.parent.name}/{p.stem}")
def test_every_shipped_scenario_passes_in_the_scene(path, perception):
    from testbed.app.scenario_runner import run_scenario
    from testbed.tasks.scenario import load_scenario

    result = run_scenario(load_scenario(path), perception=perception)
    failed = [(s.index, s.human or s.robot, s.expected, s.suggested, s.message) for s in result.steps if not s.ok]
    assert result.passed, failed
    assert any(s.expected for s in result.steps)


def test_fig10_from_the_command_line_with_perception_noise(tmp_path):
    """10 % of the frames' readings replaced by wrong ones: Fig. 10 still comes out exactly."""
    junit = tmp_path / "fig10.xml"
    out = cli("scenario", "run", tasks_dir() / "cube_stacking/scenarios/fig10.yaml", "--perception-noise", "0.1",
              "--json", "--junit", junit)
    assert out.returncode == 0, out.stdout + out.stderr
    doc = json.loads(out.stdout)
    assert doc["passed"] is True and doc["noise"] == 0.1
    assert [(s["human"], s["expected"], s["suggested"], s["ok"]) for s in doc["steps"]] == [
        (None, "place blue", "place blue", True), ("place blue", "place green", "place green", True),
        ("place red", "remove red", "remove red", True), ("remove red", "place green", "place green", True),
        ("place green", "place red", "place red", True), ("place red", "stop", "stop", True)]
    assert [s["correction"] for s in doc["steps"]] == [False, False, True, False, False, False]
    suite = ET.parse(junit).getroot().find("testsuite")
    assert suite.get("tests") == "6" and suite.get("failures") == "0"


def test_a_mismatch_exits_1_and_says_what_was_suggested(tmp_path):
    path = tmp_path / "wrong.yaml"
    path.write_text("task: cube_stacking\nseed: 1\nsteps:\n  - expect: place red\n")
    junit = tmp_path / "wrong.xml"
    out = cli("scenario", "run", path, "--json", "--junit", junit)
    assert out.returncode == 1, out.stdout + out.stderr
    doc = json.loads(out.stdout)
    assert doc["passed"] is False
    assert doc["steps"][0]["suggested"] == "place blue" and doc["steps"][0]["expected"] == "place red"
    assert ET.parse(junit).getroot().find("testsuite").get("failures") == "1"


@pytest.mark.parametrize("text, field", [
    ("task: cube_stacking\nsteps:\n  - human: place purple\n", "steps[0].human"),
    ("task: cube_stacking\nsteps:\n  - expect: fly\n", "steps[0].expect"),
    ("task: cube_stacking\nsteps:\n  - {}\n", "steps[0]"),
    ("task: cube_stacking\nsteps:\n  - {human: place red, robot: place red}\n", "steps[0]"),
    ("task: coffee_making\nsteps:\n  - robot: grasp cup\n", "steps[0].robot"),
    ("task: cube_stacking\nsteps:\n  - {human: place red, expect: stop, colour: red}\n", "colour"),
    ("task: no_such_task\nsteps: []\n", "task"),
    ("task: [cube_stacking\n", "valid YAML"),
])
def test_bad_scenario_files_exit_2_naming_the_file_and_field(tmp_path, text, field):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    out = cli("scenario", "run", path, timeout=120)
    assert out.returncode == 2, out.stdout + out.stderr
    assert str(path) in out.stderr and field in out.stderr
    assert "Traceback" not in out.stderr


def test_a_missing_file_and_a_bad_noise_rate_exit_2(tmp_path):
    out = cli("scenario", "run", tmp_path / "none.yaml", timeout=120)
    assert out.returncode == 2 and "none.yaml" in out.stderr
    out = cli("scenario", "run", tasks_dir() / "cube_stacking/scenarios/fig10.yaml", "--perception-noise", "2",
              timeout=120)
    assert out.returncode == 2 and "--perception-noise" in out.stderr


@pytest.mark.parametrize("source", ["symbolic", "recorded"])
def test_policy_prints_table_3_task_3(source):
    out = cli("policy", "coffee_making", "--method", "irl", "--source", source, "--json", timeout=300)
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert [s["id"] for s in doc["states"]] == list(range(1, 11))
    assert tuple(s["action"] for s in doc["states"]) == TABLE_3[3]["irl"]
    assert doc["source"] == source and doc["trials"] == 100
    freq = json.loads(cli("policy", "coffee_making", "--method", "frequency", "--source", source, "--json",
                          timeout=300).stdout)
    assert tuple(s["action"] for s in freq["states"]) == TABLE_3_TEXT_FREQUENCY_TASK_3
    differs = [a["id"] for a, b in zip(doc["states"], freq["states"]) if a["action"] != b["action"]]
    assert differs == [4, 8]  # section 4.1: pour water at 4, spoon up coffee at 8


def test_policy_of_cube_stacking_follows_the_demonstrated_order():
    doc = json.loads(cli("policy", "cube_stacking", "--json", timeout=300).stdout)
    by_name = {s["name"]: s["action"] for s in doc["states"]}
    assert by_name["empty"] == "place blue" and by_name["blue"] == "place green"
    assert by_name["blue, red"] == "remove red" and by_name["blue, green, red"] == "stop"


def test_policy_rejects_an_unknown_task():
    out = cli("policy", "juggling", timeout=120)
    assert out.returncode == 2 and "juggling" in out.stderr
