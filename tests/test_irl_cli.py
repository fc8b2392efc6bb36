"""`testbed irl fit|sweep MDP.json`: answers, and bad input as exit 2 naming file and field."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from irl_paper import TABLE_3, coffee_task

from testbed.cli import main

TASK = coffee_task(3)


def mdp_document(**changes) -> dict:
    mdp = TASK.nominal_mdp()
    doc = {
        "gamma": 0.5,
        "transitions": [mdp.transitions[a].toarray().tolist() for a in range(mdp.n_actions)],
        "policy": [TASK.action_index(a) for a in TABLE_3[3]["irl"]],
        "available": mdp.available.T.tolist(),
        "actions": [a.name for a in mdp.actions],
    }
    doc.update(changes)
    return {k: v for k, v in doc.items() if v is not None}


def write(tmp_path: Path, doc, name="mdp.json") -> Path:
    path = tmp_path / name
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return path


def run_json(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr().out.strip().splitlines()
    assert len(out) == 1, out  # exactly one JSON object
    return code, json.loads(out[0])


def test_fit_json_holds_reward_policy_margins_and_the_flag(tmp_path, capsys):
    code, doc = run_json(capsys, "irl", "fit", str(write(tmp_path, mdp_document())), "--json")
    assert code == 0
    assert len(doc["reward"]) == 10 and len(doc["margins"]) == 10
    assert doc["policy"] == mdp_document()["policy"] and doc["degenerate"] is False
    assert doc["margins"][1] is None  # state 2 has one possible action
    assert doc["policy_names"][3] == "place pot" and doc["tied_states"] == [3, 6, 7, 9]
    assert doc["l1_penalty"] == 0.65 and doc["r_max"] == 1.0


def test_fit_summary_by_default(tmp_path, capsys):
    assert main(["irl", "fit", str(write(tmp_path, mdp_document()))]) == 0
    out = capsys.readouterr().out
    assert "objective" in out and "degenerate: no" in out and "tie" in out


def test_dense_formulation_same_objective(tmp_path, capsys):
    path = str(write(tmp_path, mdp_document()))
    _, scalable = run_json(capsys, "irl", "fit", path, "--json")
    _, dense = run_json(capsys, "irl", "fit", path, "--json", "--formulation", "dense")
    assert (scalable["formulation"], dense["formulation"]) == ("scalable", "dense")  # each LP was the one asked for
    assert dense["objective"] == pytest.approx(scalable["objective"], abs=1e-6)
    assert dense["policy"] == scalable["policy"] and dense["degenerate"] is scalable["degenerate"] is False


def test_dense_json_is_one_object_even_with_highs_banner(tmp_path):
    # highspy prints a banner on C stdout at first use: the verb must keep it out
    path = str(write(tmp_path, mdp_document()))
    proc = subprocess.run([sys.executable, "-m", "testbed.cli", "irl", "fit", path, "--formulation", "dense",
                           "--json"], capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["formulation"] == "dense"


def test_too_large_a_lambda_reports_degenerate(tmp_path, capsys):
    code, doc = run_json(capsys, "irl", "fit", str(write(tmp_path, mdp_document(l1_penalty=3.0))), "--json")
    assert code == 0 and doc["degenerate"] is True
    assert doc["critical_lambda"] == pytest.approx(2.0) and "degenerate" in doc["message"]


def test_sweep_json(tmp_path, capsys):
    code, doc = run_json(capsys, "irl", "sweep", str(write(tmp_path, mdp_document())), "--json",
                         "--lambdas", "0,0.65,2.5")
    assert code == 0 and doc["critical_lambda"] == pytest.approx(2.0)
    assert [p["degenerate"] for p in doc["points"]] == [False, False, True]


@pytest.mark.parametrize("doc, field", [
    ("{not json", "valid JSON"),
    ("[1, 2]", "JSON object"),
    (mdp_document(gamma=1.0), "gamma"),
    (mdp_document(gamma=None), "gamma: expected a value"),
    (mdp_document(transitions=[[[0.5, 0.4], [0, 1]]], policy=[0, 0], available=None, actions=None),
     "transitions[0][0]"),
    (mdp_document(transitions=[[[1, 0, 0], [0, 1, 0]]], policy=[0, 0], available=None, actions=None),
     "transitions"),
    (mdp_document(transitions=[[[1, 0], [0, 1, 0]]], policy=[0, 0], available=None, actions=None),
     "ragged"),
    (mdp_document(policy=[0] * 9), "policy"),
    (mdp_document(policy=[8] * 10), "policy[1]"),
    (mdp_document(available=[[True] * 9] * 10), "S x A given"),
    (mdp_document(r_max=-1), "r_max"),
    (mdp_document(l1_penalty="a lot"), "l1_penalty"),
    (mdp_document(lambda_=0.65), "lambda_"),
])
def test_bad_files_exit_2_naming_the_file_and_field(tmp_path, capsys, doc, field):
    path = write(tmp_path, doc)
    code = main(["irl", "fit", str(path), "--json"])
    captured = capsys.readouterr()
    assert code == 2
    error = json.loads(captured.out)
    assert error["error"] == "bad_input"
    assert str(path) in error["message"] and field in error["message"], error["message"]


def test_unreadable_file_exits_2(tmp_path, capsys):
    assert main(["irl", "fit", str(tmp_path / "missing.json")]) == 2
    assert "missing.json" in capsys.readouterr().err


def sparse_rows(transitions, dense_every=0):
    """The same matrices with each row as {"to": [...], "p": [...]} (every `dense_every`-th row
    kept as S probabilities: the two kinds mixed)."""
    out = []
    for rows in transitions:
        out.append([row if dense_every and s % dense_every == 0 else
                    {"to": [j for j, p in enumerate(row) if p], "p": [p for p in row if p]}
                    for s, row in enumerate(rows)])
    return out


@pytest.mark.parametrize("dense_every", [0, 3])
def test_sparse_rows_give_the_dense_files_answer(tmp_path, capsys, dense_every):
    dense = mdp_document()
    _, expected = run_json(capsys, "irl", "fit", str(write(tmp_path, dense, "dense.json")), "--json")
    doc = mdp_document(transitions=sparse_rows(dense["transitions"], dense_every))
    assert any(isinstance(row, dict) for row in doc["transitions"][0])
    code, got = run_json(capsys, "irl", "fit", str(write(tmp_path, doc, "sparse.json")), "--json")
    assert code == 0
    for key in ("reward", "policy", "margins", "objective", "tied_states", "degenerate"):
        assert got[key] == expected[key], key


def _with_row(row, a=0, s=0):
    doc = mdp_document(transitions=sparse_rows(mdp_document()["transitions"]))
    doc["transitions"][a][s] = row
    return doc


@pytest.mark.parametrize("doc, field", [
    (_with_row({"to": [0, 12], "p": [0.5, 0.5]}), "transitions[0][0].to: expected a list of state indices in 0..9"),
    (_with_row({"to": [0, 1], "p": [1.0]}), "transitions[0][0].p: expected 2 finite probabilities"),
    (_with_row({"to": [1, 1], "p": [0.5, 0.5]}, s=2), "transitions[0][2].to: expected each successor once"),
    (_with_row({"to": [1], "p": [1.0], "q": 0}), 'transitions[0][0]: expected an object with exactly "to" and "p"'),
    (_with_row({"to": [1], "p": [2.0]}), "transitions[0][0]: expected a stochastic row"),
    (_with_row({"to": [1], "p": ["1"]}), "transitions[0][0].p"),
    (_with_row([0.5, 0.5]), "transitions[0][0]: expected 10 finite probabilities"),
    (_with_row({"to": [True], "p": [1.0]}), "transitions[0][0].to"),
    (_with_row({"to": [2, True], "p": [0.5, 0.5]}), "transitions[0][0].to"),
])
def test_bad_sparse_rows_exit_2_naming_the_row(tmp_path, capsys, doc, field):
    path = write(tmp_path, doc)
    assert main(["irl", "fit", str(path), "--json"]) == 2
    error = json.loads(capsys.readouterr().out)
    assert str(path) in error["message"] and field in error["message"], error["message"]


def test_actions_with_different_numbers_of_rows_are_bad_input(tmp_path, capsys):
    doc = mdp_document(transitions=sparse_rows(mdp_document()["transitions"]))
    doc["transitions"][1] = doc["transitions"][1][:-1]
    assert main(["irl", "fit", str(write(tmp_path, doc)), "--json"]) == 2
    assert "A lists of the same S rows" in json.loads(capsys.readouterr().out)["message"]


def test_a_fit_loads_only_its_solver(tmp_path):
    # a one-shot command pays for what it uses: no modelling layer, no scipy.optimize, and,
    # below DENSE_SOLVE_MAX states, no scipy.sparse.linalg (70 ms to import)
    path = write(tmp_path, mdp_document())
    heavy = ("cvxpy", "scipy.optimize", "scipy.sparse.linalg", "torch", "pybullet", "viser")
    code = ("import contextlib, io, json, sys\nfrom testbed.cli import main\n"
            f"with contextlib.redirect_stdout(io.StringIO()):\n    code = main(['irl', 'fit', {str(path)!r}, '--json'])\n"
            f"print(json.dumps([code, sorted(m for m in {heavy!r} if m in sys.modules)]))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout.strip().splitlines()[-1]) == [0, []]
