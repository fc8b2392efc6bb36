"""The object layer over whole scripted runs: it reads the stack order and the cup's content
from the overhead frames (with the gesture from the close-ups), scored against ground truth."""

from __future__ import annotations

import numpy as np
import pytest

STACKING = ["place blue", "place red", "remove red", "place green", "place red", "stop"]
COFFEE = ["grasp cup", "place cup", "grasp spoon", "spoon up coffee", "place spoon", "grasp pot",
          "pour water", "place pot", "stop"]


def _run(task: str, actions: list[str], every: int = 2):
    from testbed.app.perception_agent import PerceptionAgent
    from testbed.sim.world import World

    with World.build(task, seed=3) as world:
        agent = PerceptionAgent()
        agent.reset(world)
        rows, frame_no = [], 0
        for name in actions:
            world.human.start(name)
            while world.human.busy:
                world.step()
                if world.camera.due(world.time):
                    frame_no += 1
                    if frame_no % every:
                        continue
                    agent.on_frame(world.render())
                    truth = world.task_state()
                    rows.append((agent.latest, truth))
        return rows


@pytest.fixture(scope="module")
def stacking():
    return _run("cube_stacking", STACKING)


@pytest.fixture(scope="module")
def coffee():
    return _run("coffee_making", COFFEE)


def _share(rows, ok) -> float:
    return float(np.mean([ok(o, t) for o, t in rows]))


def test_stack_order_through_a_run_with_a_wrong_step(stacking):
    assert _share(stacking, lambda o, t: o.objects.stack == t.stack) >= 0.97
    final, truth = stacking[-1]
    assert final.objects.stack == truth.stack == ("cube_blue", "cube_green", "cube_red")
    seen = {o.objects.stack for o, _ in stacking}
    assert ("cube_blue", "cube_red") in seen  # the wrong red was read, then its removal


def test_cup_content_and_the_held_prop_through_coffee_making(coffee):
    assert _share(coffee, lambda o, t: o.objects.contents.get("cup") == t.contents["cup"]) >= 0.97
    assert _share(coffee, lambda o, t: o.objects.held == t.held["hand_right"]) >= 0.9
    contents = [o.objects.contents.get("cup") for o, _ in coffee]
    first = {c: contents.index(c) for c in ("empty", "coffee_powder", "water_coffee")}
    assert first["empty"] < first["coffee_powder"] < first["water_coffee"]
    held = {o.objects.held for o, _ in coffee}
    assert {"cup", "spoon", "pot"} <= held


def test_props_positions_and_areas(coffee):
    final, truth = coffee[-1]
    assert final.objects.areas["cup"] == truth.areas["cup"] == "inside"
    assert final.objects.areas["pot"] == "outside"


def test_gestures_in_the_runs(stacking, coffee):
    rows = stacking + coffee
    assert _share(rows, lambda o, t: o.gesture == t.gestures["hand_right"]) >= 0.9
