"""Bear scenario files: the shipped ones load, name their task and are what their generator
writes; a bad one is one clear message naming the file, every field at fault and its line
(exit 2 from the command line, and from `testbed task validate` on its task folder), never a
traceback or a scene."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from testbed.errors import BadInput
from testbed.hbkn.bear_scenario import load_bear_scenario
from testbed.paths import PROJECT_ROOT

SCENARIOS = sorted((PROJECT_ROOT / "tasks" / "bear_play" / "scenarios").glob("*.yaml"))
TABLE = json.loads((PROJECT_ROOT / "testbed" / "hbkn" / "table1.json").read_text())


def test_the_paper_s_experiments_and_every_table_1_participant_are_shipped():
    names = {p.stem for p in SCENARIOS}
    assert {"experiment1_ball", "experiment1_car", "experiment2_ball", "experiment2_car"} <= names
    assert {f"table1_{row['participant']}" for row in TABLE["c_both"]} <= names


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_shipped_scenarios_load(path):
    scenario = load_bear_scenario(path)
    assert scenario.trials and scenario.task.name == "bear_play"
    assert scenario.task.path == str(PROJECT_ROOT / "tasks" / "bear_play" / "task.yaml")  # the folder's own task
    for trial in scenario.trials:
        assert trial.expect.intention is not None and trial.expect.object in trial.objects
        for step in trial.steps:
            assert not step.is_behaviour or step.target in trial.objects


def test_table_1_files_follow_the_table():
    scenario = load_bear_scenario(PROJECT_ROOT / "tasks/bear_play/scenarios/table1_P2.yaml")
    steps = [[str(s) for s in t.steps] for t in scenario.trials]
    assert steps == [["Th ball", "HI(Th)"], ["Tch toy_car", "Pu toy_car"], ["Tch toy_car", "Gr toy_car", "HI(Gr)"],
                     ["Th ball"]]
    wrong = scenario.trials[1].expect  # 1(b) P2, 1st trial: the robot pushed, against his intention
    assert wrong.intention == "Pu" and wrong.confirmed is False


def test_the_generator_writes_the_shipped_table_1_files(tmp_path):
    done = subprocess.run([sys.executable, "tools/make_bear_scenarios.py", "--out", str(tmp_path)],
                          capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=120)
    assert done.returncode == 0, done.stderr
    written = sorted(tmp_path.glob("*.yaml"))
    assert len(written) == len(TABLE["c_both"])
    for path in written:
        assert path.read_text() == (PROJECT_ROOT / "tasks/bear_play/scenarios" / path.name).read_text(), path.name


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(text if text.startswith("task:") else "task: bear_play\n" + text)
    return path


BAD = {
    "unknown behaviour": ("trials: [{objects: [ball], steps: [Kick]}]", "trials[0].steps[0]"),
    "malformed feedback": ("trials: [{objects: [ball], steps: ['Pos(Tch']}]", "trials[0].steps[0]"),
    "feedback on nothing": ("trials: [{objects: [ball], steps: ['Neg()']}]", "trials[0].steps[0]"),
    "unknown object": ("trials: [{objects: [teapot], steps: [Pu]}]", "trials[0].objects"),
    "object not in the trial": ("trials: [{objects: [ball], steps: ['Pu toy_car']}]", "trials[0].steps[0]"),
    "which object": ("trials: [{objects: [ball, toy_car], steps: [Pu]}]", "trials[0].steps[0]"),
    "bad expectation": ("trials: [{objects: [ball], steps: [Pu], expect: {intention: Kick}}]", "trials[0].expect.intention"),
    "misspelt field": ("trials: [{objects: [ball], stepz: [Pu]}]", "stepz"),
    "unknown task": ("task: teaparty\ntrials: [{objects: [ball]}]", "task"),
    "bad learned sequence": ("learned: {ball: 'Po, Zz'}\ntrials: [{objects: [ball]}]", "learned.ball"),
    "bad participant": ("participant: '../x'\ntrials: [{objects: [ball]}]", "participant"),
}


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_bad_files_name_the_file_and_the_field(tmp_path, case):
    text, field = BAD[case]
    path = _write(tmp_path, text)
    with pytest.raises(BadInput) as err:
        load_bear_scenario(path)
    assert str(path) in err.value.message and field in err.value.message


def test_every_problem_is_reported_at_once(tmp_path):
    path = _write(tmp_path, "trials: [{objects: [ball], steps: [Kick, 'HI(Zz)', 'Pu toy_car']}]")
    with pytest.raises(BadInput) as err:
        load_bear_scenario(path)
    assert len(err.value.problems) == 3


def test_the_command_line_says_bad_input_with_exit_2(tmp_path):
    path = _write(tmp_path, "trials: [{objects: [ball], steps: [Kick]}]")
    done = subprocess.run([sys.executable, "-m", "testbed.cli", "hbkn", "scenario", str(path), "--json"],
                          capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=120)
    assert done.returncode == 2
    document = json.loads(done.stdout)
    assert document["error"] == "bad_input" and "steps[0]" in document["message"] and "Kick" in document["message"]
    missing = subprocess.run([sys.executable, "-m", "testbed.cli", "hbkn", "scenario", str(tmp_path / "none.yaml")],
                             capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=120)
    assert missing.returncode == 2 and "none.yaml" in missing.stderr and "Traceback" not in missing.stderr


def test_task_validate_reports_a_broken_bear_scenario_with_its_file_and_line(tmp_path):
    import shutil

    folder = tmp_path / "bear_play"
    shutil.copytree(PROJECT_ROOT / "tasks" / "bear_play", folder)
    broken = folder / "scenarios" / "experiment1_ball.yaml"
    text = broken.read_text()
    line = next(k for k, row in enumerate(text.splitlines(), 1) if row.strip().startswith("steps:"))
    broken.write_text(text.replace("steps: [Po,", "steps: [Kick,", 1))
    done = subprocess.run([sys.executable, "-m", "testbed.cli", "task", "validate", str(folder), "--json"],
                          capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=300)
    assert done.returncode == 2, done.stdout + done.stderr
    (problem,) = json.loads(done.stdout)["stages"][1]["problems"]
    assert problem["file"] == str(broken) and problem["line"] == line
    assert problem["field"] == "trials[0].steps[0]" and "Kick" in problem["got"]
