"""The demonstrations recorded in the scene (`tasks/<task>/demonstrations/`, recorded by
`testbed task record`).

What was stored is what perception saw, frame by frame; the state tracker must turn it back
into the steps the simulated human performed. This scores the committed recordings against
the steps the model predicts for the performed actions (ground truth used for scoring only).
"""

from __future__ import annotations

import gzip
import json

import pytest
from irl_paper import coffee, stacking

from testbed.errors import BadInput
from testbed.intent.recorded import load_trials, score
from testbed.intent.task_model import model_of
from testbed.tasks.loader import load_task

TRIALS = 100  # the paper: "we implement each task 100 times"
RECORDED = [("coffee_making", "task_1"), ("coffee_making", "task_2"), ("coffee_making", "task_3"),
            ("cube_stacking", "blue_green_red"), ("table_setting", "plate_bowl_cup")]


@pytest.mark.parametrize("task, demonstration", RECORDED, ids=lambda v: v)
def test_recordings_give_back_the_performed_episodes(task, demonstration):
    model = model_of(load_task(task))
    trials = load_trials(model.data_path(demonstration))
    assert [t.trial for t in trials] == list(range(TRIALS))
    assert len({t.seed for t in trials}) == TRIALS  # a fresh world each
    result = score(model, demonstration, trials)
    # measured: 100/100 for every model (see README); a few misread episodes would still
    # leave the counted transitions usable, a perception regression would not
    assert result["exact_episodes"] >= 0.97 * TRIALS, result
    assert result["unexplained_changes"] <= 3, result


def test_every_shipped_demonstration_is_recorded():
    named = set()
    for task, model in (("coffee_making", coffee()), ("cube_stacking", stacking()),
                        ("table_setting", model_of(load_task("table_setting")))):
        for name in model.demonstrations:
            named.add((task, name))
            assert model.data_path(name).is_file(), name
    assert set(RECORDED) <= named, named  # the models name the demonstrations scored above


def test_a_damaged_recording_names_the_file_and_line(tmp_path):
    path = tmp_path / "broken.jsonl.gz"
    with gzip.open(path, "wt") as f:
        f.write(json.dumps({"trial": 0, "seed": 0, "actions": [], "readings": []}) + "\n")
        f.write('{"trial": 1, "seed": \n')
    with pytest.raises(BadInput) as err:
        load_trials(path)
    assert f"{path}:2" in str(err.value)
    with pytest.raises(BadInput, match="no file"):
        load_trials(tmp_path / "missing.jsonl.gz")
    path.write_bytes(b"not gzip at all")
    with pytest.raises(BadInput, match="gzip"):
        load_trials(path)
