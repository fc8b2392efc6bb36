"""Table 1 and experiments 1-2 of the HBKN paper, replayed through Algorithms 1-5.

Every row of Table 1(a)/(b) starts from the initial HBKN (Fig. 2(b)); 1(c) reads with each
participant's learned HBKNs of the ball and the car (the final ones of (a) and (b); for P2
the car's second trial). The expected numbers come from the transcribed table, never from
running the code.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import testbed.hbkn
from testbed.hbkn.constants import BEHAVIOURS, INTENTION_VERBS, U0, C
from testbed.hbkn.reading import (
    ActionKind,
    LearningSession,
    ObjectsSession,
    StatusKind,
    find_cbkl,
    infer_intent_from_hbkn,
    max_utility_nodes,
    parse_action,
    parse_sequence,
)
from testbed.paths import PROJECT_ROOT

TABLE_PATH = Path(testbed.hbkn.__file__).with_name("table1.json")
# The transcription shared beside the project (`../shared/papers/`), the one the expected numbers
# were checked against; the packaged copy must not drift from it.
SHARED_TABLE = PROJECT_ROOT.parent / "shared" / "papers" / "hbkn-table1.json"
TABLE = json.loads(TABLE_PATH.read_text())

AB_ROWS = [(part, row) for part in ("a_ball", "b_toy_car") for row in TABLE[part]]
AB_IDS = [f"{part[0]}-{row['participant'].replace(' ', '')}" for part, row in AB_ROWS]

# Experiment 1 (Section V.2.A), the ball: Po (Fig. 4(b)); trial behaviours Tch, Pu, Gr with
# feedback positive for Tch, negative for the others (Figs. 4(d)-(i)); after the robot asked,
# WB (Fig. 4(k)); after it asked again, Th (Fig. 4(n)); then the right-intent feedback (4(r)).
EXPERIMENT_1 = ["Po", "Pos(Tch)", "Neg(Pu)", "Neg(Gr)", "WB", "Th", "HI(Th)"]

# Experiment 2 needs a car HBKN whose CBKL is {WO, Pu}; Fig. 8 is not in the text. Chosen: the
# human waves one hand, the robot tries pushing and grasping (the trial behaviours from WO),
# she approves pushing, rejects grasping and confirms pushing as her intention.
CAR_FOR_EXPERIMENT_2 = ["WO", "Pos(Pu)", "Neg(Gr)", "HI(Pu)"]


def replay(sequence) -> LearningSession:
    session = LearningSession()
    for action in parse_sequence(sequence):
        session.perceive(action)
    return session


def two_decimals(got: np.ndarray, expected) -> bool:
    # The table prints two decimals, rounding half up: 1(a) P10's U(Po) is 1 + 0.9 * 1.65 =
    # 2.485, printed 2.49. So "equal to two decimals" is |got - table| <= 0.005.
    return bool(np.all(np.abs(np.asarray(got) - np.asarray(expected)) <= 0.005 + 1e-9))


def fmt(values) -> str:
    return "(" + " ".join(f"{v:.2f}" for v in values) + ")"


def test_table_is_in_utility_order_and_matches_the_shared_transcription():
    assert TABLE["utility_order"] == list(BEHAVIOURS)
    assert SHARED_TABLE.is_file(), f"the shared transcription of Table 1 is missing: expected {SHARED_TABLE}"
    assert json.loads(SHARED_TABLE.read_text()) == TABLE, f"{TABLE_PATH} differs from the shared transcription {SHARED_TABLE}"


# ------------------------------------------------------------------------------------------
# Table 1(a) and 1(b)
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("part,row", AB_ROWS, ids=AB_IDS)
def test_final_utilities(part, row):
    session = replay(row["sequence"])
    got = session.hbkn.utility
    assert two_decimals(got, row["final_utility"]), f"{row['participant']}: got {fmt(got)}, table {fmt(row['final_utility'])}"


@pytest.mark.parametrize("part,row", AB_ROWS, ids=AB_IDS)
def test_result_column(part, row):
    """Right/Wrong: what the robot inferred against the participant's intention."""
    session = replay(row["sequence"])
    wanted = INTENTION_VERBS[row["intention"]]
    inferred = session.intent
    assert inferred is not None, f"{row['participant']}: the robot ended without an inference ({session.status})"
    assert ("Right" if inferred == wanted else "Wrong") == row["result"]
    if parse_action(row["sequence"][-1]).kind is ActionKind.RIGHT_INTENT:
        # Fig. 3(a) ended on HI, and the paper's HI = the node of maximum utility agrees.
        assert session.done
        assert max_utility_nodes(session.hbkn) == (inferred,)
    else:
        # 1(b) P2, 1st trial: no confirmation; the robot acted on its inference (it pushed).
        assert not session.done
        assert session.status.kind is StatusKind.HUMAN_INTENT and not session.status.confirmed


def test_wrong_row_is_decided_by_the_search_not_by_utility():
    """1(b) P2 1st trial: U(Tch) = U(Pu) = 1.00, yet the robot pushed (the search from Pu)."""
    row = next(r for r in TABLE["b_toy_car"] if r["participant"] == "P2 (1st trial)")
    session = replay(row["sequence"])
    assert set(max_utility_nodes(session.hbkn)) == {"Tch", "Pu"}
    assert session.intent == "Pu"


@pytest.mark.parametrize("part,row", AB_ROWS, ids=AB_IDS)
def test_every_feedback_in_the_table_answers_a_trial_the_robot_offered(part, row):
    session = LearningSession()
    for action in parse_sequence(row["sequence"]):
        if action.kind in (ActionKind.POSITIVE, ActionKind.NEGATIVE):
            assert action.behaviour in session.pending_trials, f"{action} without a trial of {action.behaviour}"
        session.perceive(action)


# ------------------------------------------------------------------------------------------
# Table 1(c)
# ------------------------------------------------------------------------------------------
def learned_hbkns(participant: str) -> dict:
    ball_row = next(r for r in TABLE["a_ball"] if r["participant"] == participant)
    car_rows = [r for r in TABLE["b_toy_car"] if r["participant"].split()[0] == participant]
    return {"ball": replay(ball_row["sequence"]).hbkn, "car": replay(car_rows[-1]["sequence"]).hbkn}


def intended(row) -> tuple[str, str]:
    verb, _the, obj = row["intention"].split()
    return obj, INTENTION_VERBS[verb]


C_ROWS = TABLE["c_both"]


@pytest.mark.parametrize("row", C_ROWS, ids=[r["participant"] for r in C_ROWS])
def test_objects_session_reads_object_and_intention(row):
    hbkns = learned_hbkns(row["participant"])
    session = ObjectsSession(hbkns)
    for text in row["sequence"]:
        session.perceive(text)
        if session.done:
            break
    assert session.done, f"still confused after {row['sequence']}; CBKLs {session.cbkls}"
    assert (session.hio, session.intent) == intended(row)
    assert row["result"] == "Right"


@pytest.mark.parametrize("row", C_ROWS, ids=[r["participant"] for r in C_ROWS])
def test_last_action_alone_points_at_the_intended_object(row):
    """Where the object is found early (P7 at WB, P9 and P10 at Po) the rest agrees too."""
    hbkns = learned_hbkns(row["participant"])
    result = infer_intent_from_hbkn(hbkns, parse_action(row["sequence"][-1]))
    assert (result.hio, result.status.intent) == intended(row)


def test_c_p3_needs_the_utility_tie_break_in_find_cbkl():
    """P3's ball: TP(Po, Tch) = TP(Po, Pu) = 3/7; the link continues to Pu (U 5 > U 1)."""
    hbkns = learned_hbkns("P3")
    ball = hbkns["ball"]
    assert ball.tp("Po", "Tch") == pytest.approx(3 / 7) and ball.tp("Po", "Pu") == pytest.approx(3 / 7)
    assert find_cbkl(ball) == ("Po", "Pu")
    assert "Pu" not in find_cbkl(hbkns["car"])


# ------------------------------------------------------------------------------------------
# Experiment 1 (Section V.2.A)
# ------------------------------------------------------------------------------------------
def test_experiment_1_step_by_step():
    s = LearningSession(hio="ball")
    assert s.hbkn.utility.tolist() == [0.0] * 8  # Fig. 6(a)

    step = s.perceive("Po")  # Fig. 4(b)-(c)
    assert s.hbkn.r("Po") == 1 and s.hbkn.u("Po") == pytest.approx(1.0)  # Fig. 6(c)
    assert [s.hbkn.tp("Po", b) for b in ("Tch", "Pu", "Gr")] == pytest.approx([1 / 3] * 3)
    assert step.status.kind is StatusKind.TRIAL_BEHAVIOURS and step.status.trials == ("Tch", "Pu", "Gr")

    step = s.perceive("Pos(Tch)")  # Figs. 4(d)-(e)
    assert s.hbkn.tp("Po", "Tch") == pytest.approx(0.5)
    assert s.hbkn.tp("Po", "Pu") == pytest.approx(0.25) and s.hbkn.tp("Po", "Gr") == pytest.approx(0.25)
    assert step.transition_update.max_utility == ("Po",)
    assert step.status.kind is StatusKind.CONFUSED  # no next behaviour from Tch
    assert s.pending_trials == ("Pu", "Gr")  # Figs. 4(f)-(i) still to come

    for text in ("Neg(Pu)", "Neg(Gr)"):
        step = s.perceive(text)
        assert step.transition_update is None  # negative feedback: utilities only
        assert step.status.kind is StatusKind.CONFUSED
    assert s.hbkn.r("Tch") == 1 and s.hbkn.r("Pu") == -1 and s.hbkn.r("Gr") == -1
    assert s.hbkn.tp("Po", "Tch") == pytest.approx(0.5)
    assert s.pending_trials == ()

    # UL rises while confused; the robot asks when it exceeds U0 (Fig. 4(j))
    levels = [s.tick() for _ in range(16)]
    assert levels[12] == pytest.approx(C * 13**2) and not levels[12] > U0
    assert levels[13] == pytest.approx(C * 14**2) and levels[13] > U0
    assert levels[15] == 1.0 and s.asks_for_information

    cbkl_before = s.cbkl
    step = s.perceive("WB")  # Fig. 4(k)-(l)
    assert s.hbkn.r("WB") == 1
    assert step.cbkl == cbkl_before == ("Po", "Tch")
    assert step.status.kind is StatusKind.CONFUSED
    assert s.uncertainty_level == 1.0 and s.asks_for_information  # "UL still remained one" (4(m))

    step = s.perceive("Th")  # Fig. 4(n)-(o)
    assert s.hbkn.tp("Tch", "Gr") == pytest.approx(1.0)  # "a new transition TP(Tch, Gr) = 1"
    assert s.hbkn.tp("Gr", "Th") == pytest.approx(2 / 3) and round(s.hbkn.tp("Gr", "Th"), 2) == 0.67
    assert step.transition_update.incremented == (("Tch", "Gr"), ("Gr", "Th"))
    assert step.status.kind is StatusKind.HUMAN_INTENT and step.status.intent == "Th"
    assert not step.status.confirmed  # inferred, waiting for confirmation (Figs. 4(p)-(q))
    assert s.uncertainty_level == 0.0

    step = s.perceive("HI(Th)")  # Fig. 4(r)
    assert s.hbkn.r("Th") == 5
    assert s.done and s.intent == "Th"
    assert s.cbkl == ("Po", "Tch", "Gr", "Th")


def test_experiment_1_learns_what_participant_10_learned():
    """P10 of 1(a) repeated experiment 1 with one more Po and a Tch; same final utilities."""
    p10 = next(r for r in TABLE["a_ball"] if r["participant"] == "P10")
    assert two_decimals(replay(EXPERIMENT_1).hbkn.utility, p10["final_utility"])


# ------------------------------------------------------------------------------------------
# Experiment 2 (Section V.2.B)
# ------------------------------------------------------------------------------------------
def experiment_2_hbkns() -> dict:
    return {"ball": replay(EXPERIMENT_1).hbkn, "car": replay(CAR_FOR_EXPERIMENT_2).hbkn}


def test_experiment_2_cbkls():
    hbkns = experiment_2_hbkns()
    assert find_cbkl(hbkns["ball"]) == ("Po", "Tch", "Gr", "Th")
    assert find_cbkl(hbkns["car"]) == ("WO", "Pu")


@pytest.mark.parametrize("action,hio,intent", [("Th", "ball", "Th"), ("Pu", "car", "Pu")])
def test_experiment_2_resolves_the_confusing_situation(action, hio, intent):
    session = ObjectsSession(experiment_2_hbkns())
    assert session.status.kind is StatusKind.CONFUSED  # both IFs high: which object?
    for _ in range(14):
        session.tick()
    assert session.asks_for_information  # Fig. 9(b)
    step = session.perceive(action)
    assert step.inference.holders == (hio,)
    assert (session.hio, session.intent) == (hio, intent)
    assert session.uncertainty_level == 0.0  # UL decreased with the new information


@pytest.mark.parametrize(
    "action,hio",
    [("WB", None), ("Re", None), ("Neg(Th)", None), ("WO", "car"), ("Gr", "ball"), ("Pos(Tch)", "ball")],
)
def test_experiment_2_algorithm_5_rule(action, hio):
    """Ball CBKL {Po, Tch, Gr, Th}, car {WO, Pu}: only a behaviour in exactly one resolves."""
    result = infer_intent_from_hbkn(experiment_2_hbkns(), parse_action(action))
    assert result.hio == hio
    assert (result.status.kind is StatusKind.CONFUSED) == (hio is None)
