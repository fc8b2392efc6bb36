"""Task authoring: `testbed task new / validate / record / compile / diagram / preview`.

A scaffolded task validates as it comes; each broken task folder in tests/broken_tasks/ is
caught at its stage, with file, line and field; a recording is seeded, resumable and the same
whichever number of workers made it; compiling is deterministic, and an unchanged task is not
compiled again while an edited one is; the diagram marks where IRL and frequency differ; and
every verb goes round on the three shipped tasks (a trial or two, not 100).
"""

from __future__ import annotations

import gzip
import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from irl_paper import TABLE_3, TABLE_3_TEXT_FREQUENCY_TASK_3

BROKEN = Path(__file__).with_name("broken_tasks")


def cli(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "testbed.cli", "task", *map(str, args)], capture_output=True,
                          text=True, timeout=timeout)


def ok(out) -> dict:
    assert out.returncode == 0, out.stdout + out.stderr
    return json.loads(out.stdout)


@pytest.fixture
def scaffold(tmp_path) -> Path:
    """A task made by `testbed task new` in a temporary folder: its folder."""
    ok(cli("new", "my_task", "--dir", tmp_path, "--json"))
    return tmp_path / "my_task"


# ----------------------------------------------------------------------------- new


def test_a_new_task_comes_with_a_file_that_validates(scaffold):
    assert (scaffold / "task.yaml").is_file() and (scaffold / "demonstrations").is_dir()
    assert [p.name for p in (scaffold / "scenarios").iterdir()] == ["example.yaml"]
    report = json.loads(cli("validate", scaffold, "--json").stdout)
    assert report["ok"] and [s["ran"] for s in report["stages"]] == [True, True, False]
    assert all(not s["problems"] for s in report["stages"])
    assert any("not recorded yet" in n for n in report["stages"][1]["notes"])


def test_new_refuses_an_existing_folder_and_a_bad_name(scaffold):
    out = cli("new", "my_task", "--dir", scaffold.parent)
    assert out.returncode == 2 and "exists" in out.stderr and str(scaffold) in out.stderr
    out = cli("new", "My Task!", "--dir", scaffold.parent)
    assert out.returncode == 2 and "NAME" in out.stderr and "Traceback" not in out.stderr


def test_new_from_a_shipped_task_copies_it_renamed(tmp_path):
    ok(cli("new", "my_cubes", "--from", "cube_stacking", "--dir", tmp_path, "--json"))
    folder = tmp_path / "my_cubes"
    assert yaml.safe_load((folder / "task.yaml").read_text())["name"] == "my_cubes"
    scenarios = sorted((folder / "scenarios").glob("*.yaml"))
    assert scenarios and all(yaml.safe_load(p.read_text())["task"] == "my_cubes" for p in scenarios)
    assert (folder / "demonstrations" / "blue_green_red.jsonl.gz").is_file()  # its recordings come along
    assert ok(cli("validate", folder, "--json"))["ok"]


# ----------------------------------------------------------------------------- validate


#: The broken task folders that ship beside this file (an empty or missing folder must not pass
#: as "no cases").
BROKEN_FOLDERS = {"goal_unreachable", "misspelt_field", "no_way_on", "off_the_table", "perception_disagrees",
                  "plan_breaks_a_precondition", "scenario_unknown_action"}


def test_every_broken_task_ships():
    assert BROKEN_FOLDERS <= {p.name for p in BROKEN.iterdir() if p.is_dir()}


def _cases(stage3: bool):
    for folder in sorted(p for p in BROKEN.iterdir() if p.is_dir()):
        expected = yaml.safe_load((folder / "expected.yaml").read_text())
        if (expected["stage"] == 3) == stage3:
            yield pytest.param(folder, expected, id=folder.name)


@pytest.mark.parametrize("folder, expected", list(_cases(stage3=False)))
def test_validate_catches_each_broken_task_at_its_stage(folder, expected):
    out = cli("validate", folder)
    assert out.returncode == expected["exit"], out.stdout + out.stderr
    for fragment in expected["fragments"]:
        assert fragment in out.stdout, f"{fragment!r} not in:\n{out.stdout}"
    report = json.loads(cli("validate", folder, "--json").stdout)
    stage = expected["stage"]
    assert report["stages"][stage - 1]["problems"], report
    assert all(not s["problems"] for s in report["stages"][:stage - 1])
    assert not any(s["ran"] for s in report["stages"][stage:])  # later stages wait for this one
    assert all(p["line"] for p in report["stages"][stage - 1]["problems"])  # every problem has its line
    assert "Traceback" not in out.stderr


@pytest.mark.parametrize("folder, expected", list(_cases(stage3=True)))
def test_validate_in_the_scene_reports_the_first_step_perception_disagrees(folder, expected, tmp_path):
    import cv2

    out = cli("validate", folder, "--physical", "--out", tmp_path)
    assert out.returncode == expected["exit"], out.stdout + out.stderr
    for fragment in expected["fragments"]:
        assert fragment in out.stdout, f"{fragment!r} not in:\n{out.stdout}"
    frames = list(tmp_path.glob("*.png"))
    assert len(frames) == 1 and cv2.imread(str(frames[0])).shape[:2] == (256, 256)


# ----------------------------------------------------------------------------- record


def test_a_recording_is_seeded_resumable_and_the_same_on_one_or_two_workers(scaffold, tmp_path):
    two = tmp_path / "two_workers"
    doc = ok(cli("record", scaffold, "--trials", 2, "--jobs", 2, "--out", two, "--json"))
    assert doc["demonstrations"][0]["recorded"] == 2 and not doc["demonstrations"][0]["failed"]
    final = two / "cup_then_cube.jsonl.gz"
    with gzip.open(final, "rt") as f:
        lines = [json.loads(line) for line in f]
    assert [d["trial"] for d in lines] == [0, 1] and [d["seed"] for d in lines] == [0, 1]
    assert all(len(d["readings"]) > 20 for d in lines)
    # an interrupted recording: trial 0 finished, in the partial file; one worker does the rest
    resumed = tmp_path / "resumed"
    resumed.mkdir()
    (resumed / "cup_then_cube.partial.jsonl").write_text(json.dumps(lines[0]) + "\n")
    doc = ok(cli("record", scaffold, "--trials", 2, "--out", resumed, "--json"))
    assert (doc["demonstrations"][0]["kept"], doc["demonstrations"][0]["recorded"]) == (1, 1)
    assert (resumed / "cup_then_cube.jsonl.gz").read_bytes() == final.read_bytes()  # byte for byte
    assert not (resumed / "cup_then_cube.partial.jsonl").exists()
    # done already: nothing to record; fewer trials than on file would lose some: refused
    doc = ok(cli("record", scaffold, "--trials", 2, "--out", two, "--json"))
    assert doc["demonstrations"][0]["recorded"] == 0
    out = cli("record", scaffold, "--trials", 1, "--out", two)
    assert out.returncode == 2 and "--force" in out.stderr


def test_record_refuses_bad_arguments(scaffold):
    for args, fragment in ((("--jobs", 0), "--jobs"), (("--trials", -3), "--trials"),
                           (("--demonstration", "nope"), "cup_then_cube")):
        out = cli("record", scaffold, *args)
        assert out.returncode == 2 and fragment in out.stderr, out.stderr


# ----------------------------------------------------------------------------- compile, diagram


def test_compiling_is_deterministic_and_only_when_the_task_changed(scaffold):
    first = ok(cli("compile", scaffold, "--source", "symbolic", "--json"))["compiled"][0]
    assert first["compiled"] and first["source"] == "symbolic" and first["trials"] == 100
    path = Path(first["file"])
    text, stamp = path.read_text(), path.stat().st_mtime_ns
    again = ok(cli("compile", scaffold, "--source", "symbolic", "--json"))["compiled"][0]
    assert not again["compiled"] and again["inputs"] == first["inputs"] and path.stat().st_mtime_ns == stamp
    forced = ok(cli("compile", scaffold, "--source", "symbolic", "--force", "--json"))["compiled"][0]
    assert forced["compiled"] and path.read_text() == text  # the same inputs, the same model
    task = scaffold / "task.yaml"
    task.write_text(task.read_text().replace("rate: 0.2}", "rate: 0.3}"))
    edited = ok(cli("compile", scaffold, "--source", "symbolic", "--json"))["compiled"][0]
    assert edited["compiled"] and edited["inputs"] != first["inputs"]
    # the MDP file is one `testbed irl fit` reads, and gives the compiled IRL policy back
    model = json.loads(path.read_text())
    fit = subprocess.run([sys.executable, "-m", "testbed.cli", "irl", "fit", edited["mdp_file"], "--json"],
                         capture_output=True, text=True, timeout=120)
    fitted = json.loads(fit.stdout)
    assert fit.returncode == 0, fit.stderr
    names = model["actions"]
    assert [names[a] for a in fitted["policy"]] == [s["irl"] for s in model["states"]]


def test_compiling_the_coffee_recordings_gives_table_3(task_copy):
    folder = task_copy("coffee_making").parent
    doc = ok(cli("compile", folder, "--demonstration", "task_3", "--json"))["compiled"][0]
    assert doc["source"] == "recorded" and doc["trials"] == 100 and doc["differences"] == [4, 8]
    model = json.loads(Path(doc["file"]).read_text())
    assert tuple(s["irl"] for s in model["states"]) == TABLE_3[3]["irl"]
    assert tuple(s["frequency"] for s in model["states"]) == TABLE_3_TEXT_FREQUENCY_TASK_3


def test_the_diagram_shows_both_policies_and_rings_the_differences_in_red(task_copy, tmp_path):
    import cv2

    from testbed.authoring.diagram import RED, draw

    folder = task_copy("coffee_making").parent
    svg, png = tmp_path / "coffee.svg", tmp_path / "coffee.png"
    ok(cli("diagram", folder, "--out", svg, "--json"))
    ok(cli("diagram", folder, "--out", png, "--json"))
    text = svg.read_text()
    assert text.startswith("<svg") and "IRL (eq. 4) policy" in text and "frequency-based policy" in text
    doc = json.loads((folder / "compiled" / "task_3.json").read_text())
    drawing = draw(doc)
    rings = [(x, y) for kind, x, y, r, fill, stroke, width in (i for i in drawing.items if i[0] == "circle")
             if stroke == RED and r > 10]
    labels = {t[3] for t in drawing.items if t[0] == "text" and any(abs(t[1] - x) < 1 and abs(t[2] - 4 - y) < 1
                                                                      for x, y in rings)}
    assert labels == {"4", "8"} and len(rings) == 4  # states 4 and 8, in both panels
    img = cv2.imread(str(png))[:, :, ::-1].astype(int)
    for x, y in rings:  # what a person sees: a red ring round each of them
        ring = img[int(y) - 14:int(y) + 15, int(x) - 14:int(x) + 15].reshape(-1, 3)
        reddish = (ring[:, 0] > 150) & (ring[:, 1] < 90) & (ring[:, 2] < 90)
        assert reddish.sum() > 30, (x, y)


def test_preview_renders_the_scene_and_says_what_is_in_view(tmp_path):
    import cv2

    out = tmp_path / "table.png"
    doc = ok(cli("preview", "table_setting", "--out", out, "--json"))
    assert doc["hidden_props"] == [] and all(doc["visible"][p] > 50 for p in ("plate", "bowl", "cup"))
    img = cv2.imread(str(out))
    assert img.shape[:2] == (256, 256) and float(img.std()) > 15


# ----------------------------------------------------------------------------- every verb, three tasks


@pytest.mark.parametrize("task, demonstration", [("coffee_making", "task_1"), ("cube_stacking", "blue_green_red"),
                                                 ("table_setting", "plate_bowl_cup")])
def test_every_verb_goes_round_on_the_shipped_tasks(task_copy, tmp_path, task, demonstration):
    folder = task_copy(task).parent
    if not (folder / "demonstrations" / f"{demonstration}.jsonl.gz").exists():
        pytest.fail(f"{task}'s demonstrations are not recorded")
    report = ok(cli("validate", folder, "--physical", "--trials", 1, "--demonstration", demonstration, "--json",
                    "--out", tmp_path / "frames"))
    assert report["ok"] and report["physical"]["trials"] == 1 and report["physical"]["steps"] >= 5
    recorded = ok(cli("record", folder, "--trials", 1, "--demonstration", demonstration, "--out", tmp_path / "rec",
                      "--json"))["demonstrations"][0]
    assert recorded["recorded"] == 1 and not recorded["failed"]
    compiled = ok(cli("compile", folder, "--demonstration", demonstration, "--json"))["compiled"][0]
    assert compiled["source"] == "recorded" and compiled["trials"] == 100
    doc = json.loads(Path(compiled["file"]).read_text())
    assert doc["irl_method"] == "irl" and len(doc["states"]) >= 10
    ok(cli("diagram", folder, "--demonstration", demonstration, "--out", tmp_path / "d.svg", "--json"))
    assert (tmp_path / "d.svg").stat().st_size > 1000
    preview = ok(cli("preview", folder, "--out", tmp_path / "p.png", "--json"))
    assert preview["hidden_props"] == []


def test_the_third_task_is_unlike_the_papers_and_big_enough():
    from testbed.intent.task_model import model_of
    from testbed.tasks.loader import load_task

    task = load_task("table_setting")
    model = model_of(task)
    manipulated = {a.target for a in task.actions.values() if a.target}
    assert len(manipulated) >= 3 and model.task.n_states >= 12
    assert {"plate.urdf", "bowl.urdf"} <= {p.model for p in task.props}
    scenarios = sorted((Path(task.path).parent / "scenarios").glob("*.yaml"))
    wrong = [p for p in scenarios if "correction: true" in p.read_text()]
    assert len(scenarios) >= 4 and len(wrong) >= 2
    assert (Path(task.path).parent / "compiled" / "plate_bowl_cup.json").is_file()


def test_the_shipped_compiled_models_are_up_to_date():
    """What is committed under tasks/*/compiled/ was compiled from what is committed beside it:
    the recordings, made in the scene each task builds now."""
    from testbed.intent.compiled import compiled_path, current
    from testbed.intent.task_model import models_of
    from testbed.tasks.loader import load_task

    checked = 0
    for name in ("coffee_making", "cube_sorting", "cube_stacking", "table_setting"):
        task = load_task(name)
        for model in models_of(task):
            for demo in model.demonstrations:
                path = compiled_path(model, demo)
                assert path.is_file(), path
                doc = current(model, demo, "recorded")
                assert doc is not None and doc["source"] == "recorded" and doc["trials"] == 100, path
                checked += 1
    assert checked == 6

