"""`testbed gestures eval` and `classify`: the whole pipeline from rendered frames; bad input
is a clear error with exit 2."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from testbed.perception.gesture_cnn import GESTURES


def _testbed(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "testbed.cli", *args], capture_output=True, text=True)


# Both shipped networks classify all 12 frames of seed 7 right (measured with the CNNs of
# `ef871a0`: accuracy 1.0 and baseline_accuracy 1.0, confusion diagonal 0/3/3/2/4; held-out
# accuracy at training 0.97/0.976).
# The floor allows two misses in twelve; a constant answer scores the majority share, 3/12 here.
EVAL_FLOOR = 10 / 12


def test_eval_reports_both_networks_on_fresh_frames():
    result = _testbed("gestures", "eval", "--n", "12", "--seed", "7", "--workers", "1", "--json")
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    assert {"accuracy", "baseline_accuracy", "per_class", "confusion", "n", "seed"} <= set(doc)
    assert doc["n"] == 12 and doc["seed"] == 7
    assert set(doc["per_class"]) == set(GESTURES)
    for key in ("confusion", "baseline_confusion"):
        confusion = np.array(doc[key])
        assert confusion.shape == (len(GESTURES), len(GESTURES))
        assert confusion.sum() + doc["missing"] == 12
    # What always answering the commonest true gesture (rows: true gesture) would score.
    true_counts = np.array(doc["confusion"]).sum(axis=1)
    majority_share = true_counts.max() / 12
    assert EVAL_FLOOR > max(majority_share, 1 / len(GESTURES)) + 0.25, f"frames nearly all one gesture: {true_counts}"
    for key, confusion_key in (("accuracy", "confusion"), ("baseline_accuracy", "baseline_confusion")):
        assert doc[key] == pytest.approx(np.trace(doc[confusion_key]) / 12), f"{key} disagrees with its confusion matrix"
        assert doc[key] >= EVAL_FLOOR, (f"{key} {doc[key]:.2f} on 12 fresh frames, below {EVAL_FLOOR:.2f} "
                                        f"(a constant answer scores {majority_share:.2f}); {doc[confusion_key]}")


def test_eval_refuses_a_training_seed():
    result = _testbed("gestures", "eval", "--n", "5", "--seed", "1000", "--json")
    assert result.returncode == 2 and "not trained or checked on" in result.stderr


def test_classify_one_close_up(tmp_path):
    import cv2

    from testbed.sim.world import World

    with World.build("coffee_making", seed=0) as world:
        world.perform("grasp pot")
        truth = world.task_state().gestures["hand_right"]  # GripTrans (Table 1): scoring only
        palm = np.array(world.human.hand.palm().position)
        frame = world.render()
        col, row = frame.intrinsics.project(palm)[0]
        close = world.camera.render_window(0, (col * 2, row * 2), (116, 116), (512, 512))
    path = tmp_path / "hand.png"
    cv2.imwrite(str(path), close.rgb[:, :, ::-1])
    result = _testbed("gestures", "classify", str(path), "--json")
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    # measured: GripTrans at confidence 0.998 from the modified CNN, GripTrans from the traditional one
    assert (doc["gesture"], doc["baseline_gesture"]) == (truth, truth), doc
    assert 0.5 < doc["confidence"] <= 1


def test_classify_rejects_what_is_not_an_image(tmp_path):
    bad = tmp_path / "broken.png"
    bad.write_bytes(b"\x89PNG but not really")
    result = _testbed("gestures", "classify", str(bad))
    assert result.returncode == 2 and "broken.png" in result.stderr and "Traceback" not in result.stderr
    signed = tmp_path / "signed.png"  # a PNG signature, then no IHDR: OpenCV's PNG reader tries it
    signed.write_bytes(b"\x89PNG\r\n\x1a\n" + b"not the chunks a PNG has" * 4)
    result = _testbed("gestures", "classify", str(signed))
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.splitlines() == [f"testbed gestures: {signed}: expected a readable image (PNG, JPEG), "
                                          "got cannot be decoded"]  # the project's message, no library noise
    blank = tmp_path / "blank.png"
    import cv2

    cv2.imwrite(str(blank), np.full((80, 80, 3), 128, np.uint8))
    result = _testbed("gestures", "classify", str(blank))
    assert result.returncode == 2 and "no hand" in result.stderr
    result = _testbed("gestures", "classify", str(tmp_path / "missing.png"))
    assert result.returncode == 2 and "no such file" in result.stderr
