"""The teddy bear's own arm behaviours on the real ball and toy car: touching reaches the
object, pushing moves the car towards the human, throwing sends the ball to the human,
grasping holds only what the paw is on; and its arm kinematics agree with PyBullet's."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from testbed.sim.world import BearBehaviour


def _do(world, behaviour, target, settle: float = 2.0):
    """Run one bear behaviour; return the object's track and whether the paw touched it."""
    obj = world.props[target] if target else None
    world.submit(BearBehaviour(behaviour, target))
    world.step()
    track, touched = [], False
    while world.bear.busy:
        world.step()
        if obj is not None:
            track.append(obj.pose().position)
            touched |= bool(p.getContactPoints(world.bear.body.uid, obj.uid, physicsClientId=world.client))
    for _ in range(int(settle * 240)):
        world.step()
        if obj is not None:
            track.append(obj.pose().position)
    return np.array(track), touched


def test_arm_kinematics_match_pybullet(build_world):
    world = build_world("bear_play")
    bear = world.bear
    rng = np.random.default_rng(0)
    for side in ("left", "right"):
        arm = bear.arms[side]
        names = [f"{side}_shoulder_pitch", f"{side}_shoulder_roll", f"{side}_elbow"]
        for _ in range(5):
            q = rng.uniform(arm.lower, arm.upper)
            for n, v in zip(names, q):
                p.resetJointState(bear.body.uid, bear.body.joint_index(n), v, physicsClientId=world.client)
            assert np.allclose(arm.fk(q), bear.body.link_pose(f"{side}_paw").position, atol=1e-6)
        goal = arm.fk([0.5, 0.2, 1.0])
        q, err = arm.ik(goal, [0.0, 0.3, 1.9])
        assert err < 1e-4 and np.allclose(arm.fk(q), goal, atol=1e-4)
    assert bear.can_reach(world.props["ball"].pose().position, clearance=0.06)
    assert not bear.can_reach([0.0, -0.3, 0.8])  # across the table, by the human


@pytest.mark.parametrize("target", ["ball", "toy_car"])
def test_touch_reaches_the_object_without_moving_it(build_world, target):
    world = build_world("bear_play", seed=1)
    start = np.array(world.props[target].pose().position)
    track, touched = _do(world, "Tch", target)
    assert touched and world.bear.outcome.touched and world.bear.outcome.reached
    assert np.linalg.norm(track[-1] - start) < 0.01


def test_push_rolls_the_car_towards_the_human(build_world):
    world = build_world("bear_play", seed=1)
    start = np.array(world.props["toy_car"].pose().position)
    track, touched = _do(world, "Pu", "toy_car")
    assert touched
    assert start[1] - track[-1, 1] > 0.08  # the human sits at -y
    assert abs(track[-1, 2] - start[2]) < 0.01  # still on its wheels on the table


def test_throw_sends_the_ball_through_the_air_to_the_human(build_world):
    world = build_world("bear_play", seed=1)
    start = np.array(world.props["ball"].pose().position)
    track, _ = _do(world, "Th", "ball", settle=3.0)
    outcome = world.bear.outcome
    assert outcome.grasped and outcome.released and world.bear.held is None
    assert track[:, 2].max() > start[2] + 0.15  # it flew
    assert start[1] - track[:, 1].min() > 0.3  # across the table, towards the human


def test_grasp_holds_and_release_sets_down(build_world):
    world = build_world("bear_play", seed=1)
    start = np.array(world.props["ball"].pose().position)
    track, _ = _do(world, "Gr", "ball", settle=0.5)
    assert world.bear.held == "ball" and track[-1, 2] > start[2] + 0.05
    track, _ = _do(world, "Re", "ball", settle=1.0)
    assert world.bear.held is None and abs(track[-1, 2] - start[2]) < 0.005
    assert np.linalg.norm(track[-1, :2] - start[:2]) < 0.06


def test_a_grasp_out_of_reach_holds_nothing(build_world):
    world = build_world("bear_play", seed=1)
    _do(world, "Pu", "ball")  # the ball rolls away, out of the bear's reach
    assert not world.bear.can_reach(world.props["ball"].pose().position, clearance=0.06)
    _do(world, "Gr", "ball", settle=0.2)
    assert world.bear.held is None and world.bear.outcome.refused


def test_ask_gesture_raises_both_paws(build_world):
    world = build_world("bear_play")
    rest = {s: world.bear.body.link_pose(f"{s}_paw").position[2] for s in ("left", "right")}
    world.submit(BearBehaviour("ask"))
    world.step()
    highest = {s: 0.0 for s in rest}
    flagged = False
    while world.bear.busy:
        world.step()
        flagged |= world.bear.asking
        for s in rest:
            highest[s] = max(highest[s], world.bear.body.link_pose(f"{s}_paw").position[2])
    assert flagged and not world.bear.asking
    assert all(highest[s] > rest[s] + 0.03 for s in rest)
