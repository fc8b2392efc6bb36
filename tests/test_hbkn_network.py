"""The HBKN itself (Definition 1, eq. 2), Algorithm 1's cases, eq. 3, actions, and the store."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from testbed.errors import BadInput
from testbed.hbkn import store as store_module
from testbed.hbkn.constants import BEHAVIOURS, CLASSES, ETA, INITIAL_EDGES, U0, C
from testbed.hbkn.network import HBKN
from testbed.hbkn.reading import (
    ActionKind,
    LearningSession,
    StatusKind,
    Uncertainty,
    parse_action,
    parse_sequence,
    search_hbkn,
    uncertainty_level,
    update_transition_probability,
)
from testbed.hbkn.store import HBKNStore, read_hbkn


# ------------------------------------------------------------------------------------------
# Definition 1 and the initial HBKN (Fig. 2(b))
# ------------------------------------------------------------------------------------------
def test_initial_hbkn_has_exactly_the_nine_edges():
    net = HBKN.initial()
    edges = {(a, b) for a in BEHAVIOURS for b in BEHAVIOURS if net.tf(a, b)}
    assert edges == set(INITIAL_EDGES)
    assert all(net.tf(a, b) == 1 for a, b in INITIAL_EDGES)
    assert np.all(net.utility == 0) and np.all(net.reward == 0)
    assert CLASSES[1] == ("WB", "WO", "Po") and CLASSES[2] == ("Tch", "Pu", "Gr") and CLASSES[3] == ("Re", "Th")


def test_transition_probability_is_tf_over_row_sum():
    net = HBKN.initial()
    assert net.tp("Po", "Tch") == pytest.approx(1 / 3)
    assert net.tp("WB", "Pu") == pytest.approx(1 / 2)
    assert net.tp("Th", "Gr") == 0.0  # no edge out of Th
    net.increment("Po", "Tch")
    assert (net.tp("Po", "Tch"), net.tp("Po", "Pu"), net.tp("Po", "Gr")) == pytest.approx((0.5, 0.25, 0.25))
    tp = net.transition_probability
    sums = tp.sum(axis=1)
    has_out = net.transition_frequency.sum(axis=1) > 0
    assert np.allclose(sums[has_out], 1.0) and np.all(sums[~has_out] == 0)
    assert net.edges()["Po"] == pytest.approx({"Tch": 0.5, "Pu": 0.25, "Gr": 0.25})
    assert "Th" not in net.edges()


def test_eq2_utilities_are_the_bellman_fixed_point():
    net = HBKN.initial()
    net.set_reward("Pu", 5.0)
    net.set_reward("Th", 1.0)
    net.update_utilities()
    assert net.u("Gr") == pytest.approx(ETA * 0.5 * 1.0)  # 0.45 by hand
    assert net.u("WB") == pytest.approx(ETA * (0.5 * 5.0 + 0.5 * 0.45))  # 2.4525
    assert net.u("Po") == pytest.approx(ETA * (5.0 / 3 + net.u("Gr") / 3))
    residual = net.utility - (net.reward + ETA * net.transition_probability @ net.utility)
    assert np.abs(residual).max() < 1e-12


# ------------------------------------------------------------------------------------------
# Algorithm 1's cases
# ------------------------------------------------------------------------------------------
def test_alg1_class_1_changes_nothing():
    net = HBKN.initial()
    update = update_transition_probability(net, "WO")
    assert update.incremented == ()
    assert np.array_equal(net.transition_frequency, HBKN.initial().transition_frequency)


def test_alg1_tied_maxub_increments_the_max_tf_ones():
    net = HBKN.initial()  # all of Class 1 tie at U = 0
    assert update_transition_probability(net, "Tch").incremented == (("Po", "Tch"),)  # only Po has TF to Tch
    net = HBKN.initial()
    assert set(update_transition_probability(net, "Gr").incremented) == {("WB", "Gr"), ("WO", "Gr"), ("Po", "Gr")}


def test_alg1_chain_through_the_only_predecessor_when_maxub_is_a_dead_end():
    net = HBKN.initial()
    net.set_reward("Tch", 1.0)
    net.update_utilities()  # Tch is Class 2's unique maximum, and has no edge out
    update = update_transition_probability(net, "Th")
    assert update.incremented == (("Tch", "Gr"), ("Gr", "Th"))
    assert net.tp("Tch", "Gr") == 1.0 and net.tp("Gr", "Th") == pytest.approx(2 / 3)


def test_alg1_direct_edge_when_maxub_already_branches():
    net = HBKN.initial()
    net.set_reward("WB", 1.0)
    net.update_utilities()  # WB is Class 1's unique maximum; it already leads to Pu and Gr
    update = update_transition_probability(net, "Tch")  # Tch's only predecessor is Po
    assert update.incremented == (("WB", "Tch"),)
    assert net.tf("WB", "Po") == 0 and net.tf("Po", "Tch") == 1


def test_alg1_direct_when_several_predecessors():
    net = HBKN.initial()
    net.set_reward("Po", 1.0)
    net.update_utilities()
    assert update_transition_probability(net, "Pu").incremented == (("Po", "Pu"),)


# ------------------------------------------------------------------------------------------
# Algorithm 3 detail: negative feedback strikes a trial out
# ------------------------------------------------------------------------------------------
def test_negative_feedback_narrows_the_trial_list_then_confuses():
    session = LearningSession()
    assert session.perceive("WB").status.trials == ("Pu", "Gr")
    assert session.perceive("Neg(Pu)").status.trials == ("Gr",)
    assert session.perceive("Neg(Gr)").status.kind is StatusKind.CONFUSED


def test_unique_next_behaviour_walks_on_instead_of_stopping():
    """Algorithm 3's recursion, read as walking on to the single NB (not a second CBKL check)."""
    net = HBKN.initial()
    net.increment("Tch", "Gr")  # Tch -> Gr, TP 1
    net.set_reward("Th", 5.0)  # a throw was confirmed before
    net.update_utilities()
    result = search_hbkn(net, (), parse_action("Tch"))
    assert result.walked == ("Tch", "Gr", "Th")  # Gr: U*TP is 0 for Re, 0.5 * 5 for Th
    assert result.status.kind is StatusKind.HUMAN_INTENT and result.status.intent == "Th"
    assert not result.status.confirmed
    # a positive answer to a trial of Tch walks the same way: the end node is new, so inferred
    assert search_hbkn(net, (), parse_action("Pos(Tch)")).status.intent == "Th"
    # but positive feedback on a dead end leaves the robot confused
    assert search_hbkn(net, (), parse_action("Pos(Th)")).status.kind is StatusKind.CONFUSED
    assert search_hbkn(net, (), parse_action("Th")).status.intent == "Th"


def test_right_intent_is_always_human_intent():
    net = HBKN.initial()
    result = search_hbkn(net, (), parse_action("HI(Re)"))
    assert result.status.kind is StatusKind.HUMAN_INTENT and result.status.intent == "Re" and result.status.confirmed


def test_session_refuses_actions_after_the_intention_was_confirmed():
    session = LearningSession()
    session.perceive_all("Pu,HI(Pu)")
    with pytest.raises(BadInput, match="already confirmed"):
        session.perceive("Th")


# ------------------------------------------------------------------------------------------
# eq. 3
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("k2,level", [(0, 0.0), (1, 1 / 255), (13, 169 / 255), (14, 196 / 255), (15, 225 / 255), (16, 1.0), (40, 1.0)])
def test_eq3_uncertainty_level(k2, level):
    assert uncertainty_level(k2) == pytest.approx(level)
    assert uncertainty_level(k2, confused=False) == 0.0


def test_eq3_asks_first_at_k2_14():
    u = Uncertainty(confused=True)
    asked = []
    for _ in range(20):
        u.tick()
        asked.append(u.asks_for_information)
    assert asked.index(True) == 13  # the 14th tick: 14^2/255 = 0.769 > U0 = 0.7 > 13^2/255 = 0.663
    assert 13**2 * C < U0 < 14**2 * C
    u.set_confused(False)
    assert u.k2 == 0 and u.level == 0.0 and u.tick() == 0.0  # no counting while not confused


# ------------------------------------------------------------------------------------------
# human actions
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "text,kind,behaviour",
    [
        ("Pu", ActionKind.BEHAVIOUR, "Pu"),
        (" tch ", ActionKind.BEHAVIOUR, "Tch"),
        ("Pos(Gr)", ActionKind.POSITIVE, "Gr"),
        ("Neg( Pu )", ActionKind.NEGATIVE, "Pu"),
        ("HI(Th)", ActionKind.RIGHT_INTENT, "Th"),
        ("RightFeed(Re)", ActionKind.RIGHT_INTENT, "Re"),
        ("negfeed(wb)", ActionKind.NEGATIVE, "WB"),
    ],
)
def test_parse_action(text, kind, behaviour):
    action = parse_action(text)
    assert (action.kind, action.behaviour) == (kind, behaviour)
    assert parse_action(str(action)) == action


@pytest.mark.parametrize(
    "text,fragment",
    [
        ("Tch,Kick", "[1]: expected a behaviour, one of WB, WO, Po, Tch, Pu, Gr, Re, Th, got 'Kick'"),
        ("Tch,Pos(Kick)", "[1]: expected Pos(B) with B a behaviour"),
        ("Maybe(Pu)", "[0]: expected feedback written Pos(B), Neg(B) or HI(B), got 'Maybe'"),
        ("Pu,,Gr", "[1]: expected a human action"),
        ("Pu;Gr", "[0]: expected a human action"),
        ("HI(Th", "[0]: expected a human action"),
        ("", "expected at least one human action"),
    ],
)
def test_parse_sequence_errors_name_position_and_expectation(text, fragment):
    with pytest.raises(BadInput) as err:
        parse_sequence(text, source="--sequence")
    assert err.value.source == "--sequence"
    assert fragment in err.value.message


# ------------------------------------------------------------------------------------------
# the store
# ------------------------------------------------------------------------------------------
def learned() -> HBKN:
    session = LearningSession()
    session.perceive_all(["Po", "Pos(Tch)", "Neg(Pu)", "Neg(Gr)", "WB", "Th", "HI(Th)"])
    return session.hbkn


def test_save_load_round_trip(tmp_path):
    store = HBKNStore(tmp_path)
    net = learned()
    path = store.save(net, "P1", "ball")
    assert path == tmp_path / "P1" / "ball.json"
    back = store.load("P1", "ball")
    assert np.array_equal(back.transition_frequency, net.transition_frequency)
    assert np.array_equal(back.reward, net.reward)
    assert np.allclose(back.utility, net.utility, atol=1e-12)
    doc = json.loads(path.read_text())
    assert doc["participant"] == "P1" and doc["object"] == "ball"
    assert doc["transition_frequency"]["Tch"] == {"Gr": 1}
    assert [p.name for p in path.parent.iterdir()] == ["ball.json"]  # no temporary left behind


def test_load_or_initial_and_session_start(tmp_path):
    store = HBKNStore(tmp_path)
    net, loaded = store.load_or_initial("P2", "car")
    assert not loaded and np.array_equal(net.transition_frequency, HBKN.initial().transition_frequency)
    store.save(learned(), "P2", "car")
    session = LearningSession.start(store, "P2", "car")
    assert session.loaded and session.hbkn.tf("Tch", "Gr") == 1
    session.perceive("Th")
    session.save(store, "P2")
    again = store.load("P2", "car")  # the new Th was learned onto the loaded HBKN and saved
    assert again.tf("Tch", "Th") == 1 and learned().tf("Tch", "Th") == 0
    assert again.r("Th") == 1.0


def test_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    store = HBKNStore(tmp_path)
    path = store.save(HBKN.initial(), "P1", "ball")
    before = path.read_bytes()

    def broken_replace(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(store_module.os, "replace", broken_replace)
    with pytest.raises(BadInput, match="disk full"):
        store.save(learned(), "P1", "ball")
    assert path.read_bytes() == before
    assert sorted(p.name for p in path.parent.iterdir()) == ["ball.json"]


@pytest.mark.parametrize(
    "mutate,field",
    [
        (lambda d: d["transition_frequency"]["Po"].__setitem__("Tch", -1), "transition_frequency.Po.Tch"),
        (lambda d: d["transition_frequency"]["Po"].__setitem__("Kick", 1), "transition_frequency.Po.Kick"),
        (lambda d: d["transition_frequency"].__setitem__("Gr", [1, 2]), "transition_frequency.Gr"),
        (lambda d: d["reward"].pop("WB"), "reward.WB"),
        (lambda d: d["reward"].__setitem__("Th", "five"), "reward.Th"),
        (lambda d: d["utility"].__setitem__("WB", 9.0), "utility.WB"),
        (lambda d: d.__setitem__("behaviours", ["WB"]), "behaviours"),
        (lambda d: d.__setitem__("version", 7), "version"),
        (lambda d: d.__setitem__("object", "car"), "object"),
    ],
)
def test_malformed_file_is_a_clear_error(tmp_path, mutate, field):
    store = HBKNStore(tmp_path)
    path = store.save(learned(), "P1", "ball")
    doc = json.loads(path.read_text())
    mutate(doc)
    path.write_text(json.dumps(doc))
    with pytest.raises(BadInput) as err:
        store.load("P1", "ball")
    assert err.value.source == str(path)
    assert any(p.field == field for p in err.value.problems), err.value.message


def test_corrupt_file_is_an_error_and_never_overwritten_silently(tmp_path):
    store = HBKNStore(tmp_path)
    path = store.save(learned(), "P1", "ball")
    path.write_text(path.read_text()[:40])  # a crash elsewhere truncated it
    corrupt = path.read_bytes()
    with pytest.raises(BadInput) as err:
        store.load("P1", "ball")
    assert str(path) in err.value.message and "valid JSON" in err.value.message
    with pytest.raises(BadInput, match="replace_corrupt"):
        store.save(HBKN.initial(), "P1", "ball")
    assert path.read_bytes() == corrupt
    with pytest.raises(BadInput):
        LearningSession.start(store, "P1", "ball")  # no silent fresh start either
    store.save(HBKN.initial(), "P1", "ball", replace_corrupt=True)
    assert (path.parent / "ball.json.corrupt").read_bytes() == corrupt
    assert np.array_equal(read_hbkn(path).transition_frequency, HBKN.initial().transition_frequency)


@pytest.mark.parametrize("name", ["../escape", "a/b", "", ".hidden", "x" * 65])
def test_names_must_be_one_safe_path_component(tmp_path, name):
    with pytest.raises(BadInput, match="participant"):
        HBKNStore(tmp_path).path(name, "ball")


def test_unreadable_path_is_a_clear_error(tmp_path):
    with pytest.raises(BadInput, match="no such file"):
        read_hbkn(tmp_path / "missing.json")
    folder = tmp_path / "P1" / "ball.json"
    folder.mkdir(parents=True)
    with pytest.raises(BadInput):
        HBKNStore(tmp_path).load("P1", "ball")
    assert os.path.isdir(folder)
