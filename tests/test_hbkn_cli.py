"""`testbed hbkn replay` and `testbed hbkn recognize`: output contract and bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from testbed.cli import main
from testbed.hbkn import synthetic
from testbed.hbkn.constants import BEHAVIOURS


def run(capsys, *argv) -> tuple[int, str, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def run_json(capsys, *argv) -> tuple[int, dict]:
    code, out, _ = run(capsys, *argv, "--json")
    return code, json.loads(out)  # exactly one JSON object, nothing else on stdout


# ------------------------------------------------------------------------------------------
# replay
# ------------------------------------------------------------------------------------------
def test_replay_json_is_table_1a_p5(capsys):
    code, doc = run_json(capsys, "hbkn", "replay", "--sequence", "Tch,Gr,Th,HI(Th)")
    assert code == 0
    assert doc["behaviours"] == list(BEHAVIOURS)
    assert np.allclose(doc["utility"], [1.80, 1.80, 1.80, 1.00, 0.00, 4.00, 0.00, 5.00], atol=0.005)
    tp = doc["transition_probability"]
    assert tp["Po"] == pytest.approx({"Tch": 0.4, "Pu": 0.2, "Gr": 0.4})
    assert tp["Gr"] == pytest.approx({"Re": 1 / 3, "Th": 2 / 3})
    assert all(p > 0 for row in tp.values() for p in row.values())
    assert "Th" not in tp and "Tch" not in tp
    assert doc["cbkl"] == ["Gr", "Th"]
    assert doc["status"] == "human_intent" and doc["intent"] == "Th" and doc["intent_confirmed"] is True
    assert [s["action"] for s in doc["steps"]] == ["Tch", "Gr", "Th", "HI(Th)"]


def test_replay_human_summary(capsys):
    code, out, _ = run(capsys, "hbkn", "replay", "--sequence", "Po")
    assert code == 0
    assert "trial behaviours Tch, Pu, Gr" in out and "Po=1.00" in out
    with pytest.raises(json.JSONDecodeError):
        json.loads(out)


@pytest.mark.parametrize(
    "sequence,fragment",
    [
        ("Tch,Kick", "[1]: expected a behaviour"),
        ("Tch,Pos(Gr", "[1]: expected a human action"),
        ("Pu,HI(Pu),Th", "[2]: expected no action after HI(Pu)"),
        (",", "[0]"),
    ],
)
def test_replay_bad_sequence_exits_2(capsys, sequence, fragment):
    code, out, err = run(capsys, "hbkn", "replay", "--sequence", sequence, "--json")
    assert code == 2
    doc = json.loads(out)
    assert doc["error"] == "bad_input" and "--sequence" in doc["message"] and fragment in doc["message"]
    assert "Traceback" not in err


# ------------------------------------------------------------------------------------------
# recognize
# ------------------------------------------------------------------------------------------
@pytest.fixture
def npz_files(tmp_path):
    rng = np.random.default_rng(21)
    xs, ys = synthetic.dataset(rng, per_label=1, length=100)
    templates = tmp_path / "templates.npz"
    np.savez(templates, X=np.stack(xs), y=np.array(ys))
    qx, qy = synthetic.dataset(np.random.default_rng(22), per_label=2)  # lengths 80-120: ragged
    queries = tmp_path / "queries.npz"
    ragged = np.empty(len(qx), dtype=object)
    ragged[:] = qx
    np.savez(queries, X=ragged, y=np.array(qy))
    return templates, queries, qy


def test_recognize_json(capsys, npz_files):
    templates, queries, truth = npz_files
    code, doc = run_json(capsys, "hbkn", "recognize", "--templates", str(templates), "--queries", str(queries))
    assert code == 0
    assert len(doc["predicted"]) == len(truth)
    assert doc["accuracy"] == pytest.approx(np.mean([p == t for p, t in zip(doc["predicted"], truth)]))
    assert doc["accuracy"] >= 0.9
    assert any("allow_pickle" in note for note in doc["notes"])  # only the ragged file needed it
    assert not any("templates.npz" in note for note in doc["notes"])


def test_recognize_summary(capsys, npz_files):
    templates, queries, truth = npz_files
    code, out, _ = run(capsys, "hbkn", "recognize", "--templates", str(templates), "--queries", str(queries), "--backend", "numpy")
    assert code == 0 and "accuracy" in out and f"[{len(truth) - 1}]" in out


@pytest.mark.parametrize(
    "make,fragment",
    [
        (lambda p: np.savez(p, X=np.zeros((3, 10, 3))), "y: expected an array of labels"),
        (lambda p: np.savez(p, y=np.array(["a"])), "X: expected an array of trajectories"),
        (lambda p: np.savez(p, X=np.zeros((3, 10)), y=np.array(["a", "b", "c"])), "X: expected a numeric array n x length x dims"),
        (lambda p: np.savez(p, X=np.zeros((3, 10, 3)), y=np.array(["a", "b"])), "y: expected a 1-D array of 3 labels"),
        (lambda p: np.savez(p, X=np.full((1, 4, 3), np.inf), y=np.array(["a"])), "X[0]: expected finite numbers"),
        (lambda p: p.write_text("not an archive"), "expected an .npz archive"),
    ],
)
def test_recognize_bad_templates_exit_2(capsys, tmp_path, npz_files, make, fragment):
    _, queries, _ = npz_files
    bad = tmp_path / "bad.npz"
    make(bad)
    code, out, err = run(capsys, "hbkn", "recognize", "--templates", str(bad), "--queries", str(queries), "--json")
    assert code == 2
    doc = json.loads(out)
    assert str(bad) in doc["message"] and fragment in doc["message"], doc["message"]
    assert "Traceback" not in err


def test_recognize_missing_file_and_dims_mismatch(capsys, tmp_path, npz_files):
    templates, _, _ = npz_files
    code, out, _ = run(capsys, "hbkn", "recognize", "--templates", str(tmp_path / "none.npz"), "--queries", str(templates), "--json")
    assert code == 2 and "no such file" in json.loads(out)["message"]
    flat = tmp_path / "flat.npz"
    np.savez(flat, X=np.zeros((2, 10, 2)), y=np.array(["WB", "WO"]))
    code, out, _ = run(capsys, "hbkn", "recognize", "--templates", str(templates), "--queries", str(flat), "--json")
    assert code == 2 and "dims" in json.loads(out)["message"]
