"""The demonstrations recorded in the scene (testbed/intent/data/, tools/record_demonstrations.py).

What was stored is what perception saw, frame by frame; the state tracker must turn it back
into the steps the simulated human performed. This scores the committed recordings against
the performed steps stored beside them (ground truth used for scoring only).
"""

from __future__ import annotations

import gzip
import json

import pytest

from testbed.errors import BadInput
from testbed.intent.catalog import MODELS
from testbed.intent.recorded import load_trials, score

TRIALS = 100  # the paper: "we implement each task 100 times"


@pytest.mark.parametrize("model", sorted(MODELS))
def test_recordings_give_back_the_performed_episodes(model):
    trials = load_trials(model)
    assert [t.trial for t in trials] == list(range(TRIALS))
    assert len({t.seed for t in trials}) == TRIALS  # a fresh world each
    result = score(model, trials)
    # measured: 100/100 for every model (see README); a few misread episodes would still
    # leave the counted transitions usable, a perception regression would not
    assert result["exact_episodes"] >= 0.97 * TRIALS, result
    assert result["unexplained_changes"] <= 3, result


def test_a_damaged_recording_names_the_file_and_line(tmp_path):
    path = tmp_path / "broken.jsonl.gz"
    with gzip.open(path, "wt") as f:
        f.write(json.dumps({"trial": 0, "seed": 0, "actions": [], "truth": [], "readings": []}) + "\n")
        f.write('{"trial": 1, "seed": \n')
    with pytest.raises(BadInput) as err:
        load_trials("cube_stacking", path)
    assert f"{path}:2" in str(err.value)
    with pytest.raises(BadInput, match="no file"):
        load_trials("cube_stacking", tmp_path / "missing.jsonl.gz")
