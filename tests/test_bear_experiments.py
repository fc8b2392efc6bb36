"""The HBKN paper's experiments 1 and 2 in the real scene: the simulated human shows behaviours
and feedback, the bear perceives them through the tracker (attention, DTW), learns its HBKNs,
performs trial behaviours and finally the inferred intention on the real ball and toy car."""

from __future__ import annotations

import pytest

from testbed.app.bear_scenario_runner import run_bear_scenario
from testbed.hbkn.bear_scenario import load_bear_scenario
from testbed.hbkn.constants import U0
from testbed.hbkn.reading import find_cbkl
from testbed.hbkn.store import HBKNStore
from testbed.paths import PROJECT_ROOT

SCENARIOS = PROJECT_ROOT / "tasks" / "bear_play" / "scenarios"


@pytest.fixture(scope="module")
def experiment_1(tmp_path_factory):
    store = HBKNStore(tmp_path_factory.mktemp("hbkn"))
    scenario = load_bear_scenario(SCENARIOS / "experiment1_ball.yaml")
    (result,) = run_bear_scenario(scenario, store=store)
    return scenario, result, store


def test_experiment_1_the_bear_learns_what_the_human_wants_of_the_ball(experiment_1):
    scenario, result, store = experiment_1
    assert result.ok, result.mismatches
    # it saw Po, WB and Th (by DTW on the tracked hands), and nothing else
    assert [r["behaviour"] for r in result.recognised if r["accepted"]] == ["Po", "WB", "Th"]
    acts = [(a["behaviour"], a["kind"]) for a in result.bear]
    trials = [b for b, kind in acts if kind == "trial"]
    assert trials == ["Tch", "Pu", "Gr"]  # Figs. 4(d)-(i): one trial per possible next behaviour
    touched = {a["behaviour"]: (a["outcome"] or {}).get("touched") for a in result.bear if a["kind"] == "trial"}
    assert touched["Tch"] and touched["Pu"] and touched["Gr"]  # on the real ball
    asks = [i for i, (b, kind) in enumerate(acts) if kind == "ask"]
    assert len(asks) >= 2 and asks[0] > acts.index(("Gr", "trial"))  # confused after the trials, and again after WB
    assert acts[-1] == ("Th", "intent") and result.intention == "Th" and result.confirmed
    net = store.load(scenario.participant, "ball")
    assert find_cbkl(net) == ("Po", "Tch", "Gr", "Th")  # the CBKL experiment 2 loads
    assert result.displaced["ball"] > 0.2  # it threw the ball


@pytest.mark.parametrize("name,obj,intent", [("experiment2_ball", "ball", "Th"), ("experiment2_car", "toy_car", "Pu")])
def test_experiment_2_the_bear_tells_the_object_from_one_behaviour(name, obj, intent):
    scenario = load_bear_scenario(SCENARIOS / f"{name}.yaml")
    (result,) = run_bear_scenario(scenario)
    assert result.ok, result.mismatches
    assert (result.object, result.intention) == (obj, intent)
    acts = [(a["behaviour"], a["kind"]) for a in result.bear]
    assert acts[0] == ("ask", "ask")  # both objects' IFs rose together: confused, it asked (Fig. 9(b))
    h = result.history
    assert h["if"]["ball"][:5] == h["if"]["toy_car"][:5] and h["if"]["ball"][0] > 0.8  # both newly perceived: a tie
    first_ask = result.bear[0]["time"]
    ul_then = [u for t, u in zip(h["t"], h["ul"]) if t <= first_ask + 1e-6]
    assert ul_then[-1] > U0 and all(b >= a for a, b in zip(ul_then, ul_then[1:]))  # UL rose past U0 (eq. 3)
    assert max(h["if"]["human"]) == 1.0 and h["ul"][-1] == 0.0  # the human moved; inferring ended the confusion
    assert acts[-1] == (intent, "intent")
    performed = [a for a in result.bear if a["kind"] == "intent"][-1]
    assert performed["object"] == obj and performed["outcome"]["touched"]
    other = "toy_car" if obj == "ball" else "ball"
    assert result.displaced[obj] > 0.08 and result.displaced[other] < 0.03
    assert [s["mode"] for s in result.sessions] == ["objects"]  # Fig. 3(b) on the learned HBKNs
