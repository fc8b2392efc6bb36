"""What makes the scene cheap to step, checked as behaviour (its speed is bench_sim's job):
still bodies sleep and cost the solver nothing, a command wakes the body it drives, and
the hand's posed fingers are where their gesture puts them."""

from __future__ import annotations

import numpy as np
import pybullet as p

from testbed.sim.gestures import HAND_JOINTS
from testbed.sim.hand import REST_BEFORE_SLEEP
from testbed.sim.world import PHYSICS_HZ


def _awake_islands(world) -> list[dict]:
    """The solver's islands in one step (PyBullet reports only the islands it solved)."""
    p.setPhysicsEngineParameter(reportSolverAnalytics=1, physicsClientId=world.client)
    try:
        return list(p.stepSimulation(physicsClientId=world.client) or ())
    finally:
        p.setPhysicsEngineParameter(reportSolverAnalytics=0, physicsClientId=world.client)


def test_a_still_scene_sleeps_and_a_command_wakes_only_what_it_moves(build_world):
    world = build_world("tabletop")
    assert _awake_islands(world), "everything is solved while the props settle"
    world.step(REST_BEFORE_SLEEP + PHYSICS_HZ)  # the engine's 2 s timeout and the hands', with margin
    assert _awake_islands(world) == []
    hand = world.human.hands["right"]
    palm = np.array(hand.palm().position)
    world.human.start("place blue")
    world.step(PHYSICS_HZ // 2)
    assert np.linalg.norm(np.array(hand.palm().position) - palm) > 0.01  # it woke and moved
    islands = _awake_islands(world)
    hand_links = len(hand.body.links) - 1  # PyBullet counts a fixed base's links
    assert [i["numBodies"] for i in islands] == [hand_links]  # the arm, the bear, the props sleep on
    world.run_until_idle()
    assert world.task_state().stack == ("cube_blue",)


def test_the_same_command_again_leaves_a_sleeping_arm_asleep(build_world):
    world = build_world("cube_stacking")
    world.step(REST_BEFORE_SLEEP + PHYSICS_HZ)
    assert _awake_islands(world) == []
    robot = world.robot
    robot.tick(world.time)  # its unchanged set-points, sent again
    assert _awake_islands(world) == []
    moved = dict(robot.targets.positions, panda_joint1=robot.targets.positions["panda_joint1"] + 0.2)
    robot.targets.set(tuple(moved), tuple(moved.values()))
    robot.tick(world.time)
    world.step()  # woken now, it is solved from the step after
    assert len(_awake_islands(world)) == 1


def test_posed_fingers_show_their_gesture_through_a_grasp(build_world):
    world = build_world("cube_stacking", seed=2)
    hand = world.human.hand
    world.human.start("place green")
    worst, shapes = 0.0, set()
    while world.human.busy:
        world.step()
        worst = max(worst, float(np.abs(hand.body.joint_positions(list(HAND_JOINTS)) - hand.fingers).max()))
        shapes.add(hand.gesture)
    assert worst < 1e-9  # every frame and snapshot sees the set-points
    assert {"Empty", "Grip"} <= shapes
    assert world.task_state().stack == ("cube_green",)
