"""The robot arm picks a named prop with IK and its gripper and puts it at a place, without
knocking anything else."""

from __future__ import annotations

import numpy as np

from testbed.sim.world import RobotAssist


def test_robot_puts_a_cube_on_the_stack_and_nothing_else_moves(build_world):
    world = build_world("cube_stacking", seed=0)
    world.perform("place blue")
    before = {n: np.array(b.pose().position) for n, b in world.props.items()}
    world.submit(RobotAssist("cube_green", "stack"))
    world.run_until_idle(40)
    state = world.task_state()
    assert state.stack == ("cube_blue", "cube_green")
    for name in ("cube_blue", "cube_red"):
        assert np.linalg.norm(np.array(world.props[name].pose().position) - before[name]) < 0.005, name
    assert state.off_table == ()
    assert not [e for e in world.events if e.kind == "refused"]


def test_robot_refuses_what_it_cannot_do(build_world):
    world = build_world("coffee_making", seed=0)
    world.submit(RobotAssist("cup", "cup_spot"))  # 8 cm: wider than the gripper opens
    world.submit(RobotAssist("spoon", "nowhere"))
    world.step(2)
    refused = [e.message for e in world.events if e.kind == "refused"]
    assert any("narrower than the gripper" in m for m in refused)
    assert any("'nowhere'" in m for m in refused)
    assert not world.robot.busy
