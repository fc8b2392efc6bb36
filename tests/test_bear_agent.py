"""The bear agent in the app's loop and its viewer panel: feedback from buttons, the panel's
drawing of the HBKN and of IF / UL, the live tabletop scene with the bear in it, and the bear
with a person in the seat."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from testbed.app.bear_agent import BearAgent
from testbed.app.loop import App
from testbed.errors import BadInput
from testbed.hbkn.reading import LearningSession
from testbed.viewer.hbkn_panel import HBKNPanel, render_hbkn, render_plot, render_status
from testbed.viewer.state import AgentCommand


def _tick(app, seconds: float) -> None:
    for _ in range(int(seconds * 30)):
        app.tick(1 / 30)


def test_the_tabletop_bear_perceives_only_its_toys_and_attends_to_the_moving_human():
    bear = BearAgent()
    app = App("tabletop", agents=[bear])
    try:
        assert bear.objects == ["ball", "toy_car"]  # not the cubes or the cup
        _tick(app, 1.0)
        app.world.human.start("grasp cup")  # coffee making, far from the bear's toys
        _tick(app, 6.0)
        assert max(bear.mind.timeline.recent_if["human"]) == 1.0
        # eq. 1: the human stopped last, so her IF is the highest (measured 0.07 against the
        # toys' 0.001 after 6 s); the cup she moved is no object of the bear's
        assert bear.mind.focus == "human", {k: list(v)[-1] for k, v in bear.mind.timeline.recent_if.items()}
        app.world.human.start("WO ball")  # a wave in front of the bear: attention on the moving human
        for _ in range(30 * 3):
            app.tick(1 / 30)
            if bear.mind.focus == "human" and not app.world.bear.busy:
                break
        assert bear.mind.focus == "human"
        _tick(app, 0.3)  # the head turns towards the tracked hand
        yaw = app.world.bear.targets.positions["head_yaw"]
        expected = app.world.bear.head_angles(bear.mind.observer.last_seen["hand_right"])[0]
        assert abs(yaw - expected) < 0.3 and abs(yaw) > 0.2
        assert all(not r.accepted for r in bear.mind.recognised)  # nothing addressed to the bear
        assert bear.mind.session is None  # two toys, none learned: no reading until a behaviour
        extras = app.agents[0].extras()["bear"]
        assert extras["status"] == "waiting" and extras["hbkn"]["object"] in ("ball", "toy_car")
    finally:
        app.close()


def test_a_pushed_car_is_read_live_and_feedback_comes_from_the_buttons():
    bear = BearAgent()
    app = App("bear_play", agents=[bear])
    try:
        _tick(app, 1.0)
        app.world.human.start("Pu toy_car")
        for _ in range(30 * 12):
            app.tick(1 / 30)
            if bear.mind.recognised:
                break
        assert [r.behaviour for r in bear.mind.recognised] == ["Pu"] and bear.mind.recognised[0].target == "toy_car"
        _tick(app, 0.5)
        assert bear.mind.mode == "learning" and bear.mind.hio == "toy_car"
        command = HBKNPanel(agent="bear").press("HI", "Pu")
        app.apply(command)  # what the viewer's queue hands the loop
        _tick(app, 0.5)
        assert bear.mind.session.done and bear.mind.session.intent == "Pu"
        assert bear.store.exists("default", "toy_car")  # HI ended the reading: HBKN(toy car) saved
        extras = bear.extras()["bear"]
        assert extras["intent"] == "Pu" and extras["confirmed"]
        assert extras["hbkn"]["utility"]["Pu"] == pytest.approx(5.0)
    finally:
        app.close()


def test_bad_button_payloads_are_refused():
    bear = BearAgent()
    with pytest.raises(BadInput, match="feedback"):
        bear.handle({"feedback": "Maybe", "behaviour": "Tch"})
    with pytest.raises(BadInput, match="behaviour"):
        bear.handle({"feedback": "Pos", "behaviour": "Kick"})
    with pytest.raises(BadInput):
        bear.handle({"action": "Pos(Tch"})


def test_two_learned_toys_start_confused_and_ask(learned_toys):
    store = learned_toys
    bear = BearAgent("p1", store)
    app = App("bear_play", agents=[bear])
    try:
        _tick(app, 4.0)
        assert bear.mind.mode == "objects" and bear.mind.confused
        assert bear.mind.timeline.recent_ul[-1] == 1.0 and bear.mind.asking  # c k2^2 passed U0 after 14 steps
        assert [a.behaviour for a in bear.mind.acts] == ["ask"]
        cbkl = bear.extras()["bear"]["cbkl"]
        assert cbkl == {"ball": ["Po", "Tch", "Gr", "Th"], "toy_car": ["WO", "Pu"]}
    finally:
        app.close()


def test_the_panel_draws_nodes_by_class_edges_by_tp_and_the_plots():
    s = LearningSession()
    s.perceive_all("Po,Pos(Tch),Neg(Pu),Neg(Gr),WB,Th,HI(Th)")
    net = {"object": "ball", "utility": dict(zip(s.hbkn.utilities(), s.hbkn.utility)), "edges": s.hbkn.edges(),
           "cbkl": list(s.cbkl)}
    svg = render_hbkn(net, net["cbkl"])
    for b in ("WB", "WO", "Po", "Tch", "Pu", "Gr", "Re", "Th"):
        assert f"data-node='{b}'" in svg
    assert "data-from='Tch' data-to='Gr'" in svg and "1.00" in svg and "2.80" in svg  # TP(Tch, Gr), U(Tch)
    assert svg.count("stroke='#dd6b20'") == 4  # the CBKL Po, Tch, Gr, Th outlined
    wide = svg.split("data-from='Tch' data-to='Gr'")[1].split("stroke-width='")[1]
    thin = svg.split("data-from='Gr' data-to='Re'")[1].split("stroke-width='")[1]
    assert float(wide.split("'")[0]) > float(thin.split("'")[0])  # TP 1.00 drawn wider than 0.33
    plot = render_plot([0.2, 0.4, 0.6], {"human": [1, 0.8, 0.6], "ball": [0.8, 0.6, 0.5]}, "IF")
    assert plot.count("<polyline") == 2 and "data-name='human'" in plot
    ul = render_plot([0.2, 0.4], {"UL": [0.0, 0.9]}, "UL", threshold=0.7)
    assert "U0" in ul
    asking = render_status({"status": "confused", "status_text": "confused", "asking": True, "ul": 1.0, "u0": 0.7})
    calm = render_status({"status": "intent", "status_text": "intent: Th the ball", "asking": False})
    assert "bubble" in asking and "bubble" not in calm


def test_the_panel_sends_feedback_commands_for_the_bear():
    sent = []

    class FakeViewer:
        def send(self, command):
            sent.append(command)

    panel = HBKNPanel(FakeViewer())
    command = panel.press("Neg", "Gr", client_id=3)
    assert sent == [command] and isinstance(command, AgentCommand)
    assert command.agent == "bear" and dict(command.payload) == {"feedback": "Neg", "behaviour": "Gr"}


def test_the_panel_updates_only_what_changed():
    class Handle:
        def __init__(self):
            self.content, self.sets = None, 0

        def __setattr__(self, key, value):
            object.__setattr__(self, key, value)
            if key == "content" and value is not None:
                object.__setattr__(self, "sets", self.sets + 1)

    class FakeGui:
        def add_html(self, content):
            return Handle()

        def add_dropdown(self, *a, **k):
            return type("D", (), {"value": "Tch"})()

        def add_button(self, label):
            return type("B", (), {"on_click": lambda self, f: None})()

    class State:
        extras = {"bear": {"status": "confused", "status_text": "confused", "history": {"t": [0.2], "if": {}, "ul": [0.1]},
                           "hbkn": None}}

    panel = HBKNPanel()
    panel.build(FakeGui())
    panel.update(State())
    first = panel._status.sets
    panel.update(State())
    assert first == 1 and panel._status.sets == 1  # unchanged: nothing sent again
    assert np.isfinite(panel._plot_period)


def test_the_if_plot_draws_each_object_in_its_colour_from_the_scene_description():
    """The panel has no colours of its own for the toys: it reads them from the scene the viewer
    shows (each body's largest visual), and keeps one colour for the human's line."""
    from testbed.contract.scene import (
        BodyDescription,
        LinkDescription,
        SceneDescription,
        VisualShape,
    )
    from testbed.contract.snapshot import Pose
    from testbed.viewer.hbkn_panel import HUMAN_COLOUR

    at = Pose((0, 0, 0), (0, 0, 0, 1))
    ball = BodyDescription("ball", (LinkDescription("ball", (VisualShape("sphere", (0.035,), (0.0, 0.6, 0.2, 1), at),)),))
    car = BodyDescription("toy_car", (
        LinkDescription("chassis", (VisualShape("box", (0.12, 0.055, 0.022), (0.2, 0.1, 0.8, 1), at),)),
        LinkDescription("wheel", (VisualShape("cylinder", (0.017, 0.012), (0.05, 0.05, 0.05, 1), at),), "chassis")))
    panel = HBKNPanel()
    panel.show_scene(SceneDescription("handmade", (ball, car)))
    assert panel.colours == {"ball": "#009933", "toy_car": "#331acc"}  # the car's chassis, not its wheels
    plot = render_plot([0.2, 0.4], {"human": [1, 0.8], "ball": [0.8, 0.6], "toy_car": [0.1, 0.2]}, "IF",
                       colours=panel.colours)
    for name, colour in (("human", HUMAN_COLOUR), ("ball", "#009933"), ("toy_car", "#331acc")):
        assert f"data-name='{name}' points=" in plot and f"fill='{colour}'>{name}<" in plot


def test_a_person_who_points_then_sends_the_palm_home_gets_one_behaviour_read():
    """tools/try_bear_person.py in the scene: a person in the seat holds a point in front of the
    ball, then P sends the palm home. The point is read as Po and the bear tries a behaviour on
    the ball; the way home is no behaviour (it was read as Th, and the bear threw the ball)."""
    root = Path(__file__).resolve().parent.parent
    done = subprocess.run([sys.executable, "tools/try_bear_person.py", "--seed", "11"], capture_output=True,
                          text=True, cwd=root, timeout=600)
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout[done.stdout.index("{"):])
    assert [r["behaviour"] for r in out["recognised"]] == ["Po"]
    assert out["recognised"][0]["object"] == "ball" and out["recognised"][0]["accepted"]
    assert out["bear"] and all(act["behaviour"] != "Th" for act in out["bear"])
