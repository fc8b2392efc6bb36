"""The scene's command-line verbs: render, act, run (exit 0 ok, 2 bad input, JSON on request)."""

from __future__ import annotations

import json
import subprocess
import sys

import cv2
import yaml


def _testbed(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "testbed.cli", *args], capture_output=True, text=True)


def test_render_tabletop_json_shows_every_part_of_the_scene(tmp_path):
    out = tmp_path / "frame.png"
    result = _testbed("render", "--task", "tabletop", "--width", "160", "--height", "160",
                      "--out", str(out), "--json")
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    assert doc["camera"]["width"] == 160 and doc["camera"]["fov_deg"] == 53.0
    for body in ("robot", "cup", "pot", "spoon", "coffee_can", "cube_blue", "cube_green", "cube_red",
                 "hand_right", "hand_left", "bear", "ball", "toy_car"):
        assert doc["visible"][body] > 0, body
    assert cv2.imread(str(out)).shape == (160, 160, 3)


def test_act_writes_a_frame_after_each_action(tmp_path):
    result = _testbed("act", "--task", "cube_stacking", "--actions", "place blue, place green",
                      "--out", str(tmp_path), "--json")
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    assert [a["stack"] for a in doc["actions"]] == [["cube_blue"], ["cube_blue", "cube_green"]]
    assert len(doc["frames"]) == 3 and all((tmp_path / f).exists() for f in doc["frames"])


def test_unknown_task_or_action_is_exit_2(tmp_path):
    result = _testbed("act", "--task", "nothing", "--actions", "stop", "--out", str(tmp_path))
    assert result.returncode == 2 and "a task name" in result.stderr
    result = _testbed("act", "--task", "cube_stacking", "--actions", "place purple", "--out", str(tmp_path))
    assert result.returncode == 2 and "'place purple'" in result.stderr
    assert "Traceback" not in result.stderr
    assert not list(tmp_path.iterdir())  # refused before anything ran


def test_unreachable_target_is_exit_2(task_copy, tmp_path):
    path = task_copy("bear_play")
    data = yaml.safe_load(path.read_text())
    data["props"][0]["position"] = [-0.75, 0.45]  # the far corner, out of the human's reach
    path.write_text(yaml.safe_dump(data))
    result = _testbed("act", "--task", str(path), "--actions", "Pu ball", "--out", str(tmp_path / "f"))
    assert result.returncode == 2
    assert "within the human's reach" in result.stderr


def test_run_serves_the_main_job_and_exits_after_steps():
    result = _testbed("run", "--port", "0", "--steps", "480", "--json")
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    assert doc["task"] == "tabletop" and doc["steps"] >= 480
    assert doc["url"].startswith("http://127.0.0.1:")
    assert "serving tabletop at http://127.0.0.1:" in result.stderr
