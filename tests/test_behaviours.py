"""The eight arm behaviours of the HBKN paper, performed by the simulated human, each move
the hand the way its name says, on the real ball and toy car."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest


def _perform(world, action):
    """Run an action; return palm trajectories per hand, object positions and contact flags."""
    obj = world.props[action.split()[1]]
    hands = world.human.hands
    palms = {side: [] for side in hands}
    positions, touching = [], []
    world.human.start(action)
    while world.human.busy:
        world.step()
        for side, hand in hands.items():
            palms[side].append(hand.palm().position)
        positions.append(obj.pose().position)
        touching.append(bool(p.getContactPoints(hands["right"].body.uid, obj.uid, physicsClientId=world.client)))
    return {s: np.array(v) for s, v in palms.items()}, np.array(positions), np.array(touching)


def _swings(x: np.ndarray) -> int:
    """Direction changes of a coordinate's motion (an oscillation shows several)."""
    v = np.diff(x)
    v = v[np.abs(v) > 2e-4]
    return int(np.sum(np.diff(np.sign(v)) != 0))


@pytest.mark.parametrize("target", ["ball", "toy_car"])
def test_wave_both_hands(build_world, target):
    world = build_world("bear_play", seed=1)
    palms, positions, _ = _perform(world, f"WB {target}")
    for side in ("right", "left"):
        assert palms[side][:, 2].max() > world.task.human.rest[side][2] + 0.15
        assert _swings(palms[side][:, 0]) >= 4, side
    assert np.abs(positions - positions[0]).max() < 1e-3


def test_wave_one_hand_leaves_the_other_still(build_world):
    world = build_world("bear_play", seed=1)
    palms, _, _ = _perform(world, "WO ball")
    assert _swings(palms["right"][:, 0]) >= 4
    assert np.abs(palms["left"] - palms["left"][0]).max() < 0.01


def test_point_stops_short_with_the_index_out(build_world):
    world = build_world("bear_play", seed=1)
    obj = np.array(world.props["ball"].pose().position)
    world.human.start("Po ball")
    closest, gestures, touched = np.inf, set(), False
    while world.human.busy:
        world.step()
        palm = np.array(world.human.hand.palm().position)
        closest = min(closest, np.linalg.norm(palm - obj))
        gestures.add(world.human.hand.gesture)
        touched |= bool(p.getContactPoints(world.human.hand.body.uid, world.props["ball"].uid,
                                           physicsClientId=world.client))
    assert "Point" in gestures and not touched
    assert 0.1 < closest < 0.35


def test_touch_meets_the_object_without_moving_it(build_world):
    world = build_world("bear_play", seed=1)
    _, positions, touching = _perform(world, "Tch toy_car")
    assert touching.any()
    assert np.linalg.norm(positions[-1] - positions[0]) < 0.015


@pytest.mark.parametrize("target", ["toy_car", "ball"])
def test_push_moves_the_object_away_from_the_human(build_world, target):
    world = build_world("bear_play", seed=1)
    _, positions, touching = _perform(world, f"Pu {target}")
    assert touching.any()
    assert positions[:, 1].max() - positions[0, 1] > 0.02
    assert abs(positions[-1, 2] - positions[0, 2]) < 0.01  # still on the table


def test_grasp_then_release(build_world):
    world = build_world("bear_play", seed=1)
    start = np.array(world.props["ball"].pose().position)
    _, positions, _ = _perform(world, "Gr ball")
    assert world.human.hand.held is world.props["ball"]
    assert positions[-1, 2] > start[2] + 0.05
    _, positions, _ = _perform(world, "Re ball")
    world.step(120)
    end = np.array(world.props["ball"].pose().position)
    assert world.human.hand.held is None
    assert abs(end[2] - start[2]) < 0.01 and np.linalg.norm(end[:2] - start[:2]) < 0.05


def test_throw_sends_the_ball_away_from_the_human(build_world):
    world = build_world("bear_play", seed=1)
    ball = world.props["ball"]
    start = np.array(ball.pose().position)
    world.human.start("Th ball")
    released_at, flight, was_held = None, [], False
    while world.human.busy:
        world.step()
        was_held |= world.human.hand.held is ball
        if released_at is None and was_held and world.human.hand.held is None:
            released_at = world.time
        if released_at is not None and world.time - released_at < 0.5:
            flight.append(ball.pose().position)
    flight = np.array(flight)
    assert released_at is not None
    assert flight[:, 1].max() - start[1] > 0.08  # flew towards the bear, away from the human
    assert flight[:, 2].max() > start[2] + 0.05  # through the air


def test_behaviours_vary_per_run_by_seed(build_world):
    durations = []
    for seed in (1, 2):
        world = build_world("bear_play", seed=seed)
        world.perform("WO ball")
        record = world.human.history[-1]
        durations.append(record.end - record.start)
    assert durations[0] != durations[1]
