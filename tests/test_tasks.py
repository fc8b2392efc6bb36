"""Task files: every shipped task loads; each malformed variant is one clear BadInput naming
the file and the field, never a traceback and never a half-loaded task."""

from __future__ import annotations

import subprocess
import sys

import pytest
import yaml

from testbed.errors import BadInput
from testbed.tasks.loader import available_tasks, load_task

SHIPPED = ["bear_play", "coffee_making", "cube_sorting", "cube_stacking", "milk_tea", "table_setting", "tabletop",
           "two_cups"]


def test_every_shipped_task_is_listed_and_loads():
    assert set(SHIPPED) <= set(available_tasks())
    for name in SHIPPED:
        task = load_task(name)
        assert task.props and task.actions
        assert task.areas.outside.contains(*task.areas.inside.centre)


def test_tabletop_holds_all_three_tasks():
    task = load_task("tabletop")
    assert {"cup", "pot", "spoon", "coffee_can", "cube_blue", "cube_green", "cube_red", "ball",
            "toy_car"} == set(task.prop_names)
    assert task.robot is not None and task.bear is not None
    for action in ("pour water", "place blue", "remove red", "Pu toy_car", "Th ball", "stop"):
        assert action in task.actions


def test_actions_expand_over_their_targets():
    task = load_task("cube_stacking")
    place_blue = task.actions["place blue"]
    assert (place_blue.motion, place_blue.target, place_blue.to) == ("stack", "cube_blue", "stack")
    assert task.actions["remove red"].target == "cube_red"


def _rewrite(path, change) -> None:
    data = yaml.safe_load(path.read_text())
    change(data)
    path.write_text(yaml.safe_dump(data))


BROKEN = {
    "missing_areas": (lambda d: d.pop("areas"), ["areas", "inside and outside areas"]),
    "missing_model": (lambda d: d["props"][0].pop("model"), ["props[0].model", "required"]),
    "wrong_type": (lambda d: d["props"][0].update(position="left"), ["props[0].position", "'left'"]),
    "unknown_model_file": (lambda d: d["props"][0].update(model="nothing_here.urdf"),
                           ["props[0] (cube_blue).model", "nothing_here.urdf"]),
    "overlapping_props": (lambda d: d["props"][1].update(position=d["props"][0]["position"]),
                          ["props[1] (cube_green).position", "clear of prop cube_blue"]),
    "prop_off_the_table": (lambda d: d["props"][2].update(position=[0.79, 0.0]),
                           ["props[2] (cube_red).position", "stands on the table top"]),
    "prop_on_the_robot": (lambda d: d["props"][0].update(position=[0.0, 0.40]),
                          ["props[0] (cube_blue).position", "clear of robot"]),
    "misspelt_field": (lambda d: d["props"][0].update(colur="blue"), ["props[0].colur", "no such field"]),
    "bad_colour": (lambda d: d["props"][0].update(colour="mauve"), ["props[0] (cube_blue).colour", "mauve"]),
    "colour_out_of_range": (lambda d: d["props"][0].update(colour=[2, 0, 0]), ["props[0] (cube_blue).colour"]),
    "duplicate_prop": (lambda d: d["props"].append(dict(d["props"][0], position=[-0.5, 0.3])),
                       ["props[3] (cube_blue).name", "no other prop"]),
    "unknown_motion": (lambda d: d["actions"][2].update(motion="fly"), ["actions[2].motion", "'fly'"]),
    "action_unknown_target": (lambda d: d["actions"][0]["targets"].update(pink="cube_pink"),
                              ["actions[0]", "cube_pink"]),
    "action_unknown_place": (lambda d: d["actions"][0].update(to="shelf"), ["actions[0] (place {target}).to", "'shelf'"]),
    "inside_not_within_outside": (lambda d: d["areas"]["outside"].update(min=[0.0, 0.0]),
                                  ["areas.inside", "within areas.outside"]),
    "no_actions": (lambda d: d.update(actions=[]), ["actions", "at least one action"]),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_malformed_task_is_rejected_with_the_file_and_field(task_copy, case):
    path = task_copy("cube_stacking")
    change, fragments = BROKEN[case]
    _rewrite(path, change)
    with pytest.raises(BadInput) as err:
        load_task(path)
    message = err.value.message
    assert str(path) in message
    for fragment in fragments:
        assert fragment in message, message


def test_all_problems_of_a_file_are_reported_together(task_copy):
    path = task_copy("cube_stacking")

    def two_faults(d):
        d["props"][0]["model"] = "missing.urdf"
        d["props"][2]["position"] = [0.79, 0.0]

    _rewrite(path, two_faults)
    with pytest.raises(BadInput) as err:
        load_task(path)
    assert len(err.value.problems) == 2
    assert "2 problems" in err.value.message


def test_yaml_syntax_error_and_non_mapping(task_copy):
    path = task_copy("cube_stacking")
    path.write_text("name: [unclosed\n")
    with pytest.raises(BadInput, match="valid YAML"):
        load_task(path)
    path.write_text("- just\n- a list\n")
    with pytest.raises(BadInput, match="a mapping of task fields"):
        load_task(path)


def test_unreadable_urdf_is_rejected(task_copy):
    path = task_copy("cube_stacking")
    (path.parent / "junk.urdf").write_text("<robot name='x'><joint name='j' type='bogus'/></robot>")
    _rewrite(path, lambda d: d["props"][0].update(model=str(path.parent / "junk.urdf")))
    with pytest.raises(BadInput, match="a readable URDF"):
        load_task(path)


def test_include_cycle_and_unknown_include(tmp_path, monkeypatch):
    monkeypatch.setenv("TESTBED_TASKS", str(tmp_path))
    for name, inc in (("a", ["b"]), ("b", ["a"])):
        (tmp_path / name).mkdir()
        (tmp_path / name / "task.yaml").write_text(yaml.safe_dump({"name": name, "include": inc}))
    with pytest.raises(BadInput, match="no include cycle"):
        load_task("a")
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "task.yaml").write_text(yaml.safe_dump({"name": "c", "include": ["zzz"]}))
    with pytest.raises(BadInput, match=r"include\[0\]"):
        load_task("c")


def test_unknown_task_name_lists_the_tasks():
    with pytest.raises(BadInput) as err:
        load_task("no_such_task")
    assert "cube_stacking" in err.value.message and err.value.source == "name_or_path"


def test_cli_reports_a_bad_task_file_with_exit_2_and_no_traceback(task_copy, tmp_path):
    path = task_copy("cube_stacking")
    _rewrite(path, lambda d: d["props"][0].update(model="nothing_here.urdf"))
    result = subprocess.run([sys.executable, "-m", "testbed.cli", "render", "--task", str(path),
                             "--out", str(tmp_path / "x.png")], capture_output=True, text=True)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert str(path) in result.stderr and "props[0] (cube_blue).model" in result.stderr
    assert not (tmp_path / "x.png").exists()
