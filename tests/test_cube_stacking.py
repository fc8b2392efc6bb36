"""Cube stacking in the real scene (IRL paper, section 4.2): the ground-truth stack follows
the simulated human's physical placing and removing."""

from __future__ import annotations

import numpy as np


def _run(world, actions):
    for name in actions:
        world.perform(name)
    return world.task_state()


def test_place_blue_green_red_then_remove_red(build_world):
    world = build_world("cube_stacking", seed=1)
    state = _run(world, ["place blue", "place green", "place red"])
    assert state.stack == ("cube_blue", "cube_green", "cube_red")
    assert all(state.areas[c] == "inside" for c in state.stack)
    state = _run(world, ["remove red"])
    assert state.stack == ("cube_blue", "cube_green")
    assert state.areas["cube_red"] == "outside"
    home = np.array(world.homes["cube_red"].position[:2])
    assert np.linalg.norm(np.array(world.props["cube_red"].pose().position[:2]) - home) < 0.02
    assert state.off_table == ()


def test_the_wrong_step_of_fig_10_and_its_correction(build_world):
    world = build_world("cube_stacking", seed=2)
    assert _run(world, ["place blue", "place red"]).stack == ("cube_blue", "cube_red")
    assert _run(world, ["remove red", "place green", "place red", "stop"]).stack == (
        "cube_blue", "cube_green", "cube_red")
    assert world.task_state().off_table == ()


def test_motion_level_actions_of_table_4_appear_in_order(build_world):
    world = build_world("cube_stacking", seed=0)
    world.human.start("place blue")
    seen = []
    while world.human.busy:
        world.step()
        motion = world.task_state().motions["hand_right"]
        if not seen or seen[-1] != motion:
            seen.append(motion)
    assert seen[:5] == ["transport empty", "grasp", "transport loaded", "release", "transport empty"]


def test_impossible_steps_are_refused_clearly(build_world):
    """An unknown action is the world's to refuse; one the task forbids (red is not on top of
    the stack) is the intention model's, with the condition of its `when:` that fails."""
    from testbed.app.rules import with_rules
    from testbed.errors import BadInput

    world = with_rules(build_world("cube_stacking"))
    for action, fragment in (("remove red", "stack: {top: cube_red}"), ("fly away", "an action of task")):
        try:
            world.perform(action)
        except BadInput as err:
            assert fragment in err.message
        else:  # pragma: no cover - the test fails
            raise AssertionError(f"{action} was accepted")
    assert not world.human.busy and world.task_state().areas["cube_red"] == "outside"
