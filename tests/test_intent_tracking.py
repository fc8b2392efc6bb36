"""From per-frame readings to MDP states and steps: the encoders and the state tracker.

Synthetic readings stand in for perception here (the real scene is in
tests/test_intent_scenarios.py): each state of a known action sequence is read for a second
at 10 Hz, and the tracker must give back exactly the steps that were performed, also when
frames are misread at a seeded rate (the paper: the model must tolerate noise).
"""

from __future__ import annotations

import numpy as np
import pytest
from irl_paper import coffee, stacking

from testbed.intent.compiled import learned_policy
from testbed.intent.episodes import Step
from testbed.intent.scene_reading import SceneReading
from testbed.intent.state_tracker import StateTracker
from testbed.intent.suggest import suggest

COLOURS = ("blue", "green", "red")
CUBES = {c: f"cube_{c}" for c in COLOURS}
STACKS = [tuple(p.removeprefix("cube_") for p in stacking().values(s)["stack"]) for s in range(16)]
STACKING = stacking().task
COFFEE = coffee().task
HZ = 10.0


def coffee_encoder():
    return coffee().encoder("task_3")


def stacking_encoder():
    return stacking().encoder()


def coffee_reading(number: int, t: float = 0.0, **extra) -> SceneReading:
    """A reading of coffee state `number` (Fig. 7): the cup's area and content, the hand."""
    table = {1: ("outside", "empty", None), 2: ("held", "empty", "cup"), 3: ("inside", "empty", None),
             4: ("inside", "empty", "pot"), 5: ("inside", "water", "pot"), 6: ("inside", "water", None),
             7: ("inside", "empty", "spoon"), 8: ("inside", "coffee_powder", "spoon"),
             9: ("inside", "coffee_powder", None), 10: ("inside", "coffee_powder", "pot")}
    area, content, held = table[number]
    return SceneReading(t, extra.pop("gesture", "Empty" if held is None else "Grip"), held, {"cup": area}, (),
                        {"cup": content}, extra.pop("positions", {}), extra.pop("hand", None))


def stack_reading(stack: tuple[str, ...], t: float = 0.0) -> SceneReading:
    return SceneReading(t, "Empty", None, {}, tuple(CUBES[c] for c in stack))


def test_coffee_encoder_reads_the_ten_states_and_nothing_else():
    enc = coffee_encoder()
    for number in range(1, 11):
        assert COFFEE.states[enc.encode(coffee_reading(number))].number == number
    # water with coffee is "with liquid" too (the ten states do not tell them apart)
    assert enc.encode(SceneReading(0, None, None, {"cup": "inside"}, (), {"cup": "water_coffee"})) == 5
    assert enc.encode(SceneReading(0, None, "pot", {"cup": "outside"}, (), {"cup": "empty"})) is None
    assert enc.encode(SceneReading(0, None, "spoon", {"cup": "inside"}, (), {"cup": "water"})) is None
    assert enc.encode(SceneReading(0, None, None, {"cup": "inside"}, (), {})) is None
    assert enc.encode(SceneReading(0, None, "cube_red", {"cup": "inside"}, (), {"cup": "empty"})) is None


def test_stacking_encoder_reads_ordered_stacks():
    enc = stacking_encoder()
    for i, stack in enumerate(STACKS):
        assert enc.encode(stack_reading(stack)) == i
    assert enc.encode(SceneReading(0, stack=("cube_blue", "cube_blue"))) is None
    assert enc.encode(SceneReading(0, stack=("cup",))) is None


def _stream(states, make, seconds=1.0, start=0.0):
    """Readings of each state in turn, `seconds` each at HZ."""
    t, out = start, []
    for s in states:
        for _ in range(int(seconds * HZ)):
            out.append(make(s, t))
            t += 1.0 / HZ
    return out


def _misread(readings, rate, seed, make_random):
    rng = np.random.default_rng(seed)
    return [make_random(rng, r.time) if rng.random() < rate else r for r in readings]


FIG10 = [(), ("blue",), ("blue", "red"), ("blue",), ("blue", "green"), ("blue", "green", "red")]


def test_the_tracker_gives_back_the_performed_steps():
    task = STACKING
    tracker = StateTracker(stacking_encoder())
    for r in _stream(FIG10, stack_reading):
        tracker.feed(r)
    expected = task.run(["place blue", "place red", "remove red", "place green", "place red"])
    assert tracker.steps == expected
    assert tracker.unexplained == 0


@pytest.mark.parametrize("seed", range(5))
def test_fig10_suggestions_survive_misread_frames(seed):
    """Each frame misread at 15 % as a random other stack: the same steps, the same Fig. 10
    suggestions (place blue, place green, remove red (correction), place green, place red, stop)."""
    model = learned_policy(stacking(), "irl", source="symbolic")
    states = list(range(len(STACKS)))

    def wrong(rng, t):
        return stack_reading(STACKS[int(rng.choice(states))], t)

    readings = _misread(_stream(FIG10, stack_reading), 0.15, seed, wrong)
    tracker = StateTracker(stacking_encoder())
    said = []
    for k, r in enumerate(readings):
        tracker.feed(r)
        if k % int(HZ) == int(HZ) - 1:  # the end of each state's second
            s = suggest(model.task, model.policy, tracker.state, tracker.last_step)
            said.append((s.action_name, s.off_plan))
    assert said == [("place blue", False), ("place green", False), ("remove red", True),
                    ("place green", False), ("place red", False), ("stop", False)]
    assert tracker.steps == STACKING.run(["place blue", "place red", "remove red", "place green", "place red"])


def test_a_two_step_change_is_explained_by_the_shortest_path():
    tracker = StateTracker(stacking_encoder())
    for r in _stream([(), ("blue", "green")], stack_reading):
        tracker.feed(r)
    assert [STACKING.actions[s.action].name for s in tracker.steps] == ["place blue", "place green"]


def test_a_change_no_action_explains_is_adopted_without_a_step():
    tracker = StateTracker(stacking_encoder())
    for r in _stream([(), ("red", "green", "blue")], stack_reading):
        tracker.feed(r)
    assert tracker.steps == [] and tracker.unexplained == 1
    assert tracker.state == STACKS.index(("red", "green", "blue"))


def test_self_loops_are_seen_by_their_cues():
    """A second spoonful (the spoon visits the can at state 8) and a second pour (the pot
    tipped up over the cup at state 5) leave the state unchanged; their cues give the step."""
    task = COFFEE
    cup, can = (0.0, 0.0, 0.84), (-0.5, 0.1, 0.83)
    far, at_can = (-0.1, -0.2, 0.97), (-0.52, 0.05, 0.97)
    readings, t = [], 0.0

    def add(number, spoon=None, pot=None, n=10):
        nonlocal t
        for _ in range(n):
            pos = {"cup": cup, "coffee_can": can}
            if spoon is not None:
                pos["spoon"] = spoon
            if pot is not None:
                pos["pot"] = pot
            readings.append(coffee_reading(number, t, positions=pos))
            t += 0.1

    add(7, spoon=far)
    add(7, spoon=at_can, n=5)   # first spoonful: the content changes once back at the cup
    add(8, spoon=far)
    add(8, spoon=at_can, n=5)   # a second spoonful: the state stays 8
    add(8, spoon=far)
    add(9)
    add(10, pot=(0.0, -0.2, 1.03))
    add(5, pot=(0.0, -0.15, 1.25))  # pouring: tipped up over the cup, the cup fills
    add(5, pot=(0.0, -0.2, 1.03))
    add(5, pot=(0.0, -0.15, 1.25))  # more water: state 5 stays
    add(5, pot=(0.0, -0.2, 1.03))
    tracker = StateTracker(coffee_encoder())
    for r in readings:
        tracker.feed(r)
    names = [(task.states[s.state].number, task.actions[s.action].name, task.states[s.next_state].number)
             for s in tracker.steps]
    assert names == [(7, "spoon up coffee", 8), (8, "spoon up coffee", 8), (8, "place spoon", 9),
                     (9, "grasp pot", 10), (10, "pour water", 5), (5, "pour water", 5)]


def test_stop_is_the_open_hand_at_rest_after_work_once_per_pause():
    """Stop (Table 1: the Empty gesture) is the open hand at rest once the human has worked:
    after placing the cup (2 -> 3) a rest of 1.2 s is a stop; a second rest with nothing done
    in between is the same pause; after another step it is a stop again."""
    task = COFFEE
    tracker = StateTracker(coffee_encoder())
    t = 0.0

    def rest(number, seconds, x=150.0):
        nonlocal t
        for _ in range(int(seconds * HZ)):
            tracker.feed(coffee_reading(number, t, hand=(x, 190.0)))
            t += 0.1

    def move(number, frames=5, x0=150.0):
        nonlocal t
        for k in range(frames):
            tracker.feed(coffee_reading(number, t, hand=(x0 - 10 * k, 190.0)))
            t += 0.1

    move(2)  # the cup in hand
    rest(3, 4.0)  # placed, and the hand rests for 4 s
    place, stop = Step(1, task.action_index("place cup"), 2), Step(2, task.stop, 2)
    assert tracker.steps == [place, stop]  # once, not once a frame
    move(3)
    rest(3, 2.0, x=110.0)  # it moves and rests again, nothing done: the same pause
    assert tracker.steps == [place, stop]
    move(4, 10)  # grasps the pot ...
    move(3, 10)  # ... and puts it back
    rest(3, 2.0, x=110.0)
    assert [task.actions[s.action].name for s in tracker.steps] == ["place cup", "stop", "grasp pot", "place pot",
                                                                     "stop"]
    assert tracker.close_trial() is None  # the rest at the end was seen


@pytest.mark.parametrize("number", [1, 3, 6])
def test_an_idle_start_is_no_step(number):
    """A human who has done nothing yet has taken no step, however long the hand rests there
    (issue: the resting hand at the start was read as a stop and flagged as a wrong step)."""
    tracker = StateTracker(coffee_encoder())
    for k in range(100):  # 10 s at rest
        tracker.feed(coffee_reading(number, k / HZ, hand=(150.0, 190.0)))
    assert tracker.state == COFFEE.state_index(number) and tracker.steps == []


def test_a_grasp_misread_for_two_frames_is_not_a_step():
    tracker = StateTracker(stacking_encoder())
    stream = _stream([("blue",)], stack_reading) + [stack_reading((), 1.0), stack_reading((), 1.1)] + \
        _stream([("blue",)], stack_reading, start=1.2)
    for r in stream:
        tracker.feed(r)
    assert tracker.steps == []


def test_a_new_state_is_believed_through_a_misread_frame_without_waiting_longer():
    """Evidence over time (3 of the last 5 frames): a frame read wrong in the middle of a
    change neither starts the count again nor makes a state of its own. Blue is placed at
    t = 1.0; its second frame is misread as the empty table; blue is believed on its fourth
    frame (t = 1.3), where counting frames in a row would wait for the fifth."""
    tracker = StateTracker(stacking_encoder())
    stream = _stream([()], stack_reading) + _stream([("blue",)], stack_reading, start=1.0)
    stream[11] = stack_reading(("green",), stream[11].time)
    for r in stream:
        tracker.feed(r)
    assert tracker.steps == STACKING.run(["place blue"])
    assert tracker.step_times == [pytest.approx(1.3)]


def test_a_rest_survives_a_few_misread_frames_and_a_moving_hand_is_no_rest():
    """The open hand rests after placing the cup, and now and then a frame says otherwise (a
    hand read as holding the pot, no hand found, the CNN reading Grip for three frames): the
    rest's time counts on, and the stop comes 1.2 s after the rest began. A hand that rests
    1 s and then moves away is no stop, however the frames around it read."""
    task = COFFEE
    tracker = StateTracker(coffee_encoder())
    t = 0.0
    for k in range(5):  # the cup in hand, moving
        tracker.feed(coffee_reading(2, t, hand=(150.0 - 10 * k, 190.0)))
        t += 0.1
    rest_began = t
    for k in range(20):  # placed, and at rest for 2 s
        kind = k % 6
        if kind == 2:
            r = coffee_reading(4, t, hand=(110.0, 190.0))  # "holding the pot"
        elif kind == 3:
            r = coffee_reading(3, t)  # no hand found
        elif k in (13, 14, 15):
            r = coffee_reading(3, t, hand=(110.0, 190.0), gesture="Grip")
        else:
            r = coffee_reading(3, t, hand=(110.0, 190.0))
        tracker.feed(r)
        t += 0.1
    place, stop = Step(1, task.action_index("place cup"), 2), Step(2, task.stop, 2)
    assert tracker.steps == [place, stop]
    assert tracker.step_times[1] - rest_began == pytest.approx(1.2, abs=0.25)

    moving = StateTracker(coffee_encoder())
    t = 0.0
    for k in range(5):
        moving.feed(coffee_reading(2, t, hand=(150.0 - 10 * k, 190.0)))
        t += 0.1
    for k in range(10):  # rests 1 s ...
        moving.feed(coffee_reading(3, t, hand=(110.0, 190.0)))
        t += 0.1
    for k in range(20):  # ... and moves on, one frame in four misread as holding nothing but still
        moving.feed(coffee_reading(3, t, hand=(110.0 + (0 if k % 4 == 3 else 8 * k), 190.0)))
        t += 0.1
    assert moving.steps == [place]


def test_a_moving_hand_with_repeated_frames_is_no_rest():
    """A camera that delivers one frame in three twice (late frames) makes a moving hand look
    still for a frame each time; the hand is going somewhere, so it is no rest and no stop."""
    task = COFFEE
    tracker = StateTracker(coffee_encoder())
    t, x = 0.0, 150.0
    for k in range(5):
        tracker.feed(coffee_reading(2, t, hand=(x, 190.0)))
        t, x = t + 0.1, x - 10
    for k in range(40):  # 4 s moving 3 px a frame, every third frame the previous one again
        if k % 3 != 2:
            x -= 3.0
        tracker.feed(coffee_reading(3, t, hand=(x, 190.0)))
        t += 0.1
    assert tracker.steps == [Step(1, task.action_index("place cup"), 2)]


def _person_session(stop_at_home: bool) -> StateTracker:
    """The hand rests at home (150, 190) at the start, takes the cup and places it (1 -> 2 -> 3),
    pauses 2 s with the open hand over the table at (110, 150), thinking, then goes back home
    and rests 2 s there."""
    tracker = StateTracker(coffee_encoder())
    t = 0.0

    def frames(number, n, hand):
        nonlocal t
        for k in range(n):
            tracker.feed(coffee_reading(number, t, hand=hand(k)), stop_at_home=stop_at_home)
            t += 0.1

    frames(1, 10, lambda k: (150.0, 190.0))  # at home, before any work
    frames(2, 8, lambda k: (150.0 - 5 * k, 190.0 - 5 * k))  # the cup taken, carried
    frames(3, 20, lambda k: (110.0, 150.0))  # placed: the open hand still over the table, 2 s
    frames(3, 8, lambda k: (110.0 + 5 * k, 150.0 + 5 * k))  # back home ...
    frames(3, 20, lambda k: (150.0, 190.0))  # ... and still there, 2 s
    return tracker


def test_a_persons_pause_away_from_home_is_no_stop_and_the_hand_back_home_is():
    """A person in the seat stops to think with the open hand over the table: with
    `stop_at_home` that pause is no stop, and the hand brought back home and kept still is
    (issue 21's session: a pause over the red cube was read as a stop between two steps). The
    scripts' rule (any rest) takes the pause as the stop, and the rest at home as the same pause."""
    task = COFFEE
    work = task.run(["grasp cup", "place cup"])
    stop = Step(2, task.stop, 2)
    person = _person_session(stop_at_home=True)
    assert person.home == pytest.approx((150.0, 190.0))
    assert person.steps == [*work, stop]
    assert person.step_times[2] >= 0.1 * (10 + 8 + 20 + 8) + 1.2 - 1e-9  # at home, not during the pause
    scripted = _person_session(stop_at_home=False)
    assert scripted.steps == [*work, stop]
    assert scripted.step_times[2] < 0.1 * (10 + 8 + 20)  # during the pause
