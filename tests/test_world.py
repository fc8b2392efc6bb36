"""The world's contract: bodies by name, snapshots, commands, and no half-built scene."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from testbed.errors import BadInput
from testbed.sim.world import PHYSICS_HZ, HumanCommand, World

NAMES = {"robot", "table", "cup", "pot", "spoon", "coffee_can", "cube_blue", "cube_green", "cube_red",
         "hand_left", "hand_right", "bear", "ball", "toy_car"}


def test_tabletop_bodies_are_addressed_by_name(build_world):
    world = build_world("tabletop")
    assert NAMES <= set(world.bodies)
    snap = world.snapshot()
    assert NAMES <= set(snap.bodies)
    assert {"palm", "index_distal", "thumb_tip", "forearm"} <= set(snap.bodies["hand_right"].links)
    assert {"left_paw", "head"} <= set(snap.bodies["bear"].links)
    assert snap.task.contents == {"cup": "empty"} and snap.task.stack == ()


def test_the_scene_description_names_its_ground_and_every_shown_body(build_world):
    world = build_world("cube_stacking")
    scene = world.describe()
    assert scene.task == "cube_stacking" and scene.ground == "floor"
    shown = {b.name for b in scene.bodies if b.links}
    assert {"floor", "table", "robot", "hand_right", "cube_blue"} <= shown
    (box,) = [v for link in scene.body("cube_blue").links for v in link.visuals]
    assert box.kind == "box" and box.size == pytest.approx((0.05, 0.05, 0.05)) and box.rgba[2] > box.rgba[0]


def test_fixed_physics_rate_and_queued_commands(build_world):
    from testbed.app.rules import with_rules

    world = with_rules(build_world("cube_stacking"))  # the task's model decides what is allowed
    world.submit(HumanCommand("place blue"))
    with pytest.raises(BadInput, match="place nothing"):
        world.submit(HumanCommand("place nothing"))  # unknown: refused at once
    world.submit(HumanCommand("place blue"))  # known, but impossible once blue is stacked
    world.step(PHYSICS_HZ)
    assert world.time == pytest.approx(1.0)
    assert ("started", "place blue") in [(e.kind, e.message) for e in world.events]
    world.run_until_idle()
    refused = [e.message for e in world.events if e.kind == "refused"]
    assert len(refused) == 1 and "stack: {lacks: cube_blue}" in refused[0]
    assert world.task_state().stack == ("cube_blue",)


def test_a_model_that_fails_to_load_leaves_no_scene(task_copy):
    from testbed.tasks.loader import load_task

    path = task_copy("cube_stacking")
    task = load_task(path)
    broken = path.parent / "broken.urdf"
    broken.write_text("<robot name='b'><link name='a'/><joint name='j' type='bogus'>"
                      "<parent link='a'/><child link='a'/></joint></robot>")
    import dataclasses

    props = (dataclasses.replace(task.props[0], model=str(broken)),) + task.props[1:]
    with pytest.raises(BadInput, match="props\\[0\\].model"):
        World.build(dataclasses.replace(task, props=props))
    probe = p.connect(p.DIRECT)
    try:
        assert not p.isConnected(probe - 1)  # the client the failed build used is gone
    finally:
        p.disconnect(probe)


def test_models_have_the_joints_the_scene_relies_on(build_world):
    from testbed.sim.gestures import GESTURES, HAND_JOINTS

    world = build_world("tabletop")
    for side in ("left", "right"):
        hand = world.bodies[f"hand_{side}"]
        assert set(HAND_JOINTS) <= set(hand.joints)
        for joint in HAND_JOINTS:
            info = p.getJointInfo(hand.uid, hand.joints[joint], physicsClientId=world.client)
            for shape in GESTURES.values():
                assert info[8] <= shape[joint] <= info[9], (side, joint)
    bear = world.bodies["bear"]
    for joint in ("head_yaw", "left_shoulder_pitch", "left_shoulder_roll", "left_elbow",
                  "right_shoulder_pitch", "right_shoulder_roll", "right_elbow"):
        assert joint in bear.joints
    masses = {name: p.getDynamicsInfo(b.uid, -1, physicsClientId=world.client)[0]
              for name, b in world.props.items()}
    assert 0.03 < masses["cube_blue"] < 0.2 and 0.5 < masses["pot"] < 1.5


def test_the_hand_forms_each_gesture(build_world):
    from testbed.sim.gestures import CNN_GESTURES, HAND_JOINTS, gesture_vector

    world = build_world("coffee_making")
    hand = world.human.hand
    for gesture in CNN_GESTURES:
        motion = hand.shape(gesture, 0.3)
        motion.begin(world.time)
        while not motion.tick(world.time):
            world.step()
        world.step(int(0.3 * PHYSICS_HZ))
        measured = hand.body.joint_positions(list(HAND_JOINTS))
        assert np.abs(measured - gesture_vector(gesture)).max() < 0.05, gesture
