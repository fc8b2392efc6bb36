"""The intention agent in the loop: what it proposes to the arm, what its panel shows."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from irl_paper import coffee, stacking

from testbed.app.headless import Headless
from testbed.app.intent_agent import IntentAgent
from testbed.app.perception_agent import PerceptionAgent
from testbed.sim.world import RobotAssist
from testbed.tasks.loader import load_task
from testbed.viewer.intent_diagram import RADIUS, YELLOW, draw, layout
from testbed.viewer.intent_panel import IntentPanel


def test_the_agent_proposes_the_suggested_cube_move_once_and_describes_its_model():
    perception = PerceptionAgent()
    intent = IntentAgent(perception)
    with Headless(load_task("cube_stacking"), 2, [perception, intent]) as run:
        run.advance(0.6)
        assert intent.current().action_name == "place blue"
        assert intent.proposed_assist() == RobotAssist("cube_blue", "stack")
        assert intent.proposed_assist() is None  # once per state
        run.perform("place blue")
        assert intent.proposed_assist() == RobotAssist("cube_green", "stack")
        extras = intent.extras()["intent"]
    assert extras["model"] == "cube_stacking" and extras["method"] == "irl"
    assert extras["states"][extras["state"]].endswith("blue")
    assert extras["steps"] == [[0, "place blue", 1]]
    assert len(extras["reward"]) == len(extras["policy"]) == len(extras["next"]) == 16
    text = IntentPanel.describe(extras)
    assert "place green" in text and "blue" in text


def test_the_coffee_scene_gives_no_robot_assist():
    perception = PerceptionAgent()
    intent = IntentAgent(perception)
    with Headless(load_task("coffee_making"), 0, [perception, intent]) as run:
        run.advance(0.6)
        assert intent.current().action_name == "grasp cup"
        assert intent.proposed_assist() is None


def test_layers_put_stacks_in_columns_by_height():
    model = stacking()
    assert model.task.depths().tolist() == [len(model.values(s)["stack"]) for s in range(16)]
    layers = coffee().task.depths().tolist()
    assert layers[0] == 0 and layers[1] == 1 and layers[2] == 2 and layers[3] == layers[6] == 3


def test_the_diagram_rings_the_current_state_in_yellow():
    task = stacking().task
    layers = task.depths().tolist()
    nxt = [task.effects[(s, task.stop)] for s in range(task.n_states)]
    for current in (0, 5, 15):
        img = draw([s.number for s in task.states], layers, nxt, current, list(np.linspace(-1, 1, 16)))
        x, y = layout(layers)[current]
        ring = img[y - RADIUS - 1:y + RADIUS + 2, x - RADIUS - 1:x + RADIUS + 2].reshape(-1, 3)
        assert (np.abs(ring.astype(int) - YELLOW).sum(axis=1) < 30).sum() > 20
        others = [layout(layers)[s] for s in range(16) if s != current]
        for ox, oy in others:
            patch = img[oy - RADIUS:oy + RADIUS + 1, ox - RADIUS:ox + RADIUS + 1].reshape(-1, 3)
            assert (np.abs(patch.astype(int) - YELLOW).sum(axis=1) < 30).sum() < 5


@pytest.mark.parametrize("task", ["coffee_making", "cube_stacking", "tabletop"])
def test_an_idle_start_shows_the_plans_first_action_as_a_plain_suggestion(task):
    """Nobody acts for 4 s (the stop needs 1.2 s at rest): the resting hand at the start is
    no step, so the suggestion is the plan's first action and no correction."""
    perception = PerceptionAgent()
    intent = IntentAgent(perception)
    with Headless(load_task(task), 1, [perception, intent]) as run:
        run.advance(4.0)
        s = intent.current()
        first = intent.active.fitted.demonstration.script.plan[0]
        assert (s.action_name, s.off_plan, s.correction) == (first, False, None)
        assert all(w.tracker.steps == [] for w in intent.watches)
        assert intent.suggestion().correction is False


TEAM_SCENARIOS = Path(__file__).parent / "team_scenarios"


def test_a_step_the_arm_takes_is_a_step_of_the_team_in_a_scenario():
    """Issue 22: after the arm carries out the suggested correction, the next suggestion is the
    plan again (it was flagged a correction, the human's rest while the arm worked read as a stop)."""
    from testbed.app.scenario_runner import run_scenario
    from testbed.tasks.scenario import load_scenario

    result = run_scenario(load_scenario(TEAM_SCENARIOS / "arm_corrects.yaml"))
    assert [(s.suggested, s.correction) for s in result.steps] == [
        ("place blue", False), ("remove green", True), ("place blue", False), ("place green", False)]
    assert result.passed, [s.message for s in result.steps if not s.ok]


def test_an_approved_assist_is_a_step_of_the_team_in_the_app():
    from testbed.app.loop import App
    from testbed.viewer.state import ApproveAssist, DoHumanAction

    perception = PerceptionAgent()
    intent = IntentAgent(perception)
    app = App("cube_stacking", seed=5, agents=[perception, intent])
    try:
        def settle(seconds=1.0):
            app._advance(0.05)
            while not app.world.idle:
                app._advance(0.05)
            app._advance(seconds)

        app._advance(0.6)
        app.apply(DoHumanAction("place green"))
        settle(0.4)  # approved before the hand has rested long enough for a stop
        s = intent.current()
        assert (s.action_name, s.off_plan) == ("remove green", True)
        assert app.assist == RobotAssist("cube_green", "home")
        app.apply(ApproveAssist())
        settle(2.0)  # longer than a stop's rest: the hand waited for the arm, it did not stop
        s = intent.current()
        assert (s.action_name, s.off_plan) == ("place blue", False)
        assert [intent.active.tracker.task.actions[st.action].name for st in intent.active.tracker.steps] == [
            "place green", "remove green"]
        assert intent.active.session.last_by == "robot"
    finally:
        app.close()
