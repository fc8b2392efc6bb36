"""Coffee making in the real scene (IRL paper, section 4.1): the cup's content changes only
when the pot really pours over it or the spoon really drops powder in it; the hand forms the
gestures of Table 1 on the way."""

from __future__ import annotations

import numpy as np
import pytest

TASK_3 = ["grasp cup", "place cup", "grasp spoon", "spoon up coffee", "place spoon", "grasp pot",
          "pour water", "place pot", "stop"]


@pytest.fixture(scope="module")
def task3_run():
    from testbed.sim.world import World

    with World.build("coffee_making", seed=4) as world:
        contents, gestures = [], {}
        for name in TASK_3:
            world.human.start(name)
            seen = set()
            while world.human.busy:
                world.step()
                seen.add(world.task_state().gestures["hand_right"])
            gestures[name] = seen
            contents.append(world.task_state().contents["cup"])
        yield world, contents, gestures


def test_content_goes_from_empty_to_coffee_with_water(task3_run):
    world, contents, _ = task3_run
    assert contents == ["empty", "empty", "empty", "coffee_powder", "coffee_powder", "coffee_powder",
                        "water_coffee", "water_coffee", "water_coffee"]
    kinds = [e.message for e in world.events if e.kind == "content"]
    assert kinds == ["coffee_powder into cup from spoon", "water into cup from pot"]


def test_no_prop_leaves_the_table_and_tools_go_home(task3_run):
    world, _, _ = task3_run
    state = world.task_state()
    assert state.off_table == ()
    assert state.areas["cup"] == "inside"
    for tool in ("pot", "spoon"):
        now = np.array(world.props[tool].pose().position[:2])
        assert np.linalg.norm(now - np.array(world.homes[tool].position[:2])) < 0.03, tool
    assert state.held == {"hand_right": None, "hand_left": None}


def test_gestures_of_table_1(task3_run):
    _, _, gestures = task3_run
    assert "Hold" in gestures["grasp cup"]
    assert "Grip" in gestures["place cup"]
    assert "GripTrans" in gestures["grasp pot"] and "GripTrans" in gestures["pour water"]
    assert "Spoon" in gestures["spoon up coffee"]
    assert gestures["stop"] == {"Empty"}


def test_the_cup_shows_its_content_from_above(task3_run):
    world, _, _ = task3_run
    frame = world.render()
    mouth = np.array(world.props["cup"].link_pose("content").position)
    col, row = np.round(frame.intrinsics.project(mouth)[0]).astype(int)
    r, g, b = frame.rgb[row, col].astype(int)
    assert r > b + 30 and g < r  # brown: coffee with water, not the white of an empty cup


def test_water_only_task_1(build_world):
    world = build_world("coffee_making", seed=5)
    for name in ["grasp cup", "place cup", "grasp pot", "pour water", "place pot"]:
        world.perform(name)
    state = world.task_state()
    assert state.contents["cup"] == "water" and state.off_table == ()


def test_pouring_needs_the_pot_in_hand(build_world):
    from testbed.errors import BadInput

    world = build_world("coffee_making")
    with pytest.raises(BadInput, match="pot in hand"):
        world.human.start("pour water")
    world.perform("grasp spoon")
    with pytest.raises(BadInput, match="a free hand"):
        world.human.start("grasp cup")
