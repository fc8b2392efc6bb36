"""The browser seat, on the server: a person drives the human's hand with the same physics as the
scripts (a grasp only where the fingers close on a prop), the scripted human waits while they
drive, and only a browser that opened the seat's address may press anything.

The browsers here are `ViserProbe`s, headless viser clients that press buttons, trigger
hotkey commands and click the canvas over the same websocket a browser uses."""

from __future__ import annotations

import re
import subprocess
import sys
import time

import numpy as np
import pytest

from testbed.app.loop import App
from testbed.contract.snapshot import Pose
from testbed.errors import BadInput
from testbed.sim.world import World
from testbed.tasks.scenario import load_scenario
from testbed.viewer.probe import ViserProbe
from testbed.viewer.seat_controls import MOVES, STEP_Z
from testbed.viewer.server import Viewer
from testbed.viewer.state import HandBack, TakeSeat

from seat_person import Person

FIG10 = "tasks/cube_stacking/scenarios/fig10.yaml"


def settle(world: World, seconds: float = 0.1) -> None:
    while world.human.person.busy:
        world.step()
    world.step(int(seconds * 240))


def go(world: World, goal) -> None:
    world.drive_hand(goal=goal)
    settle(world)


def shape(world: World, gesture: str) -> None:
    world.shape_hand(gesture)
    settle(world)


def stack_with_the_hand(world: World, colour: str) -> None:
    """What a person does to put a cube on the stack: over the cube, down, Grip, up, over the
    stack, down until the cube sits on it, open, up."""
    cube = world.props[f"cube_{colour}"]
    over = world.human.approach(cube)
    go(world, over)
    for _ in range(7):  # the 7 cm down, a press of F at a time
        world.drive_hand(delta=(0, 0, -0.01, 0, 0, 0))
    settle(world)
    shape(world, "Grip")
    go(world, over + [0, 0, 0.08, 0, 0, 0])
    xy = world.task.places["stack"]
    z = world.support_height(xy, exclude=cube.name) + float(cube.pose().position[2] - cube.aabb()[0][2]) + 0.004
    low = world.human.hand.drive_holding(Pose((xy[0], xy[1], z), cube.pose().orientation))
    go(world, low + [0, 0, 0.08, 0, 0, 0])
    go(world, low)
    shape(world, "Empty")
    go(world, low + [0, 0, 0.1, 0, 0, 0])


def test_a_person_stacks_two_cubes_with_the_hand_alone():
    with World.build("cube_stacking", seed=0) as world:
        world.take_seat()
        stack_with_the_hand(world, "blue")
        assert world.task_state().stack == ("cube_blue",)
        stack_with_the_hand(world, "green")
        settle(world, 1.0)
        assert world.task_state().stack == ("cube_blue", "cube_green")
        events = world.human.person.events
        assert [e.split(" (")[0] for e in events] == ["took cube_blue", "let go of cube_blue", "took cube_green",
                                                     "let go of cube_green"]
        assert world.human.history == []  # no scripted action ran


def test_a_hand_closed_in_the_air_or_beside_a_cube_takes_nothing():
    with World.build("cube_stacking", seed=0) as world:
        world.take_seat()
        cube = world.props["cube_red"]
        over = world.human.approach(cube)
        go(world, over + [0, 0, 0.05, 0, 0, 0])  # 12 cm over the grasp point
        shape(world, "Grip")
        assert world.human.hand.held is None and world.human.person.events[-1] == "closed into Grip on nothing"
        shape(world, "Empty")
        beside = over + [-0.09, 0, -0.07, 0, 0, 0]  # down at the cube's side, a hand's width off
        go(world, beside)
        shape(world, "Grip")
        assert world.human.hand.held is None
        home = np.array(world.homes["cube_red"].position)
        assert np.linalg.norm(np.array(cube.pose().position) - home) < 0.01  # not shoved either


def test_the_person_moves_at_a_human_pace_within_reach():
    with World.build("cube_stacking", seed=0) as world:
        world.take_seat()
        start = world.human.hand.drive.copy()
        goal = world.drive_hand(goal=start + [0.3, 0.3, 0, 0, 0, 0])
        move = world.human.person.motion  # the palm's move
        assert move.duration == pytest.approx(np.hypot(0.3, 0.3) / 0.35)
        world.step(24)  # 0.1 s: the palm has not jumped there
        assert np.linalg.norm(world.human.hand.measured_drive()[:2] - goal[:2]) > 0.3
        far = world.drive_hand(goal=start + [0, 5.0, 0, 0, 0, 0])  # out of reach: clipped to it
        shoulder, reach = world.human.person.reach
        assert np.linalg.norm(far[:2] - shoulder) == pytest.approx(reach)
        with pytest.raises(BadInput, match="gesture"):
            world.shape_hand("Wave")
        with pytest.raises(BadInput, match="six finite"):
            world.drive_hand(goal=[0, 0, float("nan"), 0, 0, 0])


def test_nobody_drives_the_hand_without_the_seat_and_scripts_wait_while_a_person_does():
    scenario = load_scenario(FIG10)
    app = App("cube_stacking", scenario=scenario)
    try:
        with pytest.raises(BadInput, match="a person in the seat"):
            app.world.drive_hand(delta=(0, 0, 0.01, 0, 0, 0))
        app.apply(TakeSeat())
        for _ in range(60):
            app.tick(1 / 30)  # 2 s
        assert app.world.human.history == [], "the script ran while a person held the seat"
        assert app.world.human.person is not None
        app.apply(HandBack())
        for _ in range(15):
            app.tick(1 / 30)
        first = next(s.human for s in scenario.steps if s.human)
        assert [r.name for r in app.world.human.history] == [first]
    finally:
        app.close()


# ------------------------------------------------------------------------------ the token


@pytest.fixture
def served():
    viewer = Viewer(port=0)
    app = App("cube_stacking", viewer=viewer)
    probes: list[ViserProbe] = []

    def probe(path: str = "") -> ViserProbe:
        made = ViserProbe(viewer.url, path)
        probes.append(made)
        return made

    yield app, viewer, probe
    for made in probes:
        made.close()
    app.close()
    viewer.close()


def _tick(app, seconds: float) -> None:
    for _ in range(int(seconds * 30)):
        app.tick(1 / 30)
        time.sleep(1 / 30)


def test_only_the_invited_browser_may_press_anything(served):
    app, viewer, probe = served
    watcher, wrong, guest = probe(), probe("/seat/not-the-token"), probe(viewer.seat.path)
    _tick(app, 0.3)
    for label in ("Pause", "Take the seat", "Approve assist", "Grip (1)"):
        watcher.click(label)
        wrong.click(label)
    watcher.trigger("Hand: up")
    _tick(app, 0.6)
    assert app.playing and not app.seated and app.world.human.person is None
    for refused in (watcher, wrong):
        assert refused.wait_for(lambda r: sum(t == "Watching only" for t, _ in r.notices) >= 4, timeout=5), \
            refused.snapshot().notices
    assert any("seat:" in body for _, body in watcher.snapshot().notices)
    guest.click("Take the seat")
    _tick(app, 0.3)
    assert app.seated and app.world.human.person is not None
    z = app.world.human.person.goal()[2]
    guest.trigger("Hand: up")
    guest.trigger("Hand: up")
    watcher.trigger("Hand: down")  # refused: the goal rises by two steps, not one
    _tick(app, 0.5)
    assert app.world.human.person.goal()[2] == pytest.approx(z + 2 * STEP_Z)
    guest.click("Pause")
    _tick(app, 0.2)
    assert not app.playing


def test_one_holder_at_a_time_and_a_browser_that_leaves_hands_back(served):
    app, viewer, probe = served
    first, second = probe(viewer.seat.path), probe(viewer.seat.path)
    _tick(app, 0.3)
    first.click("Take the seat")
    _tick(app, 0.3)
    second.click("Take the seat")
    second.trigger("Hand: forward")
    _tick(app, 0.3)
    assert second.wait_for(lambda r: any(t == "Seat taken" for t, _ in r.notices), timeout=5)
    assert second.wait_for(lambda r: any(t == "Take the seat first" for t, _ in r.notices), timeout=5)
    assert app.seated
    first.close()
    deadline = time.perf_counter() + 10
    while app.seated and time.perf_counter() < deadline:
        _tick(app, 0.1)
    assert not app.seated and app.world.human.person is None
    second.click("Take the seat")
    _tick(app, 0.3)
    assert app.seated


def seated(app, viewer, probe) -> ViserProbe:
    """A browser on the seat's address that has taken the seat."""
    guest = probe(viewer.seat.path)
    _tick(app, 0.3)
    guest.click("Take the seat")
    _tick(app, 0.3)
    return guest


def test_a_click_on_the_canvas_sends_the_palm_over_what_it_hits(served):
    app, viewer, probe = served
    guest = seated(app, viewer, probe)
    cube = app.world.props["cube_green"]
    top = np.array(cube.pose().position) + [0, 0, 0.1]
    guest.click_scene(top + [0, 0, 1.0], (0, 0, -1))  # straight down onto the cube
    _tick(app, 0.3)
    assert np.allclose(app.world.human.person.goal(), app.world.human.approach(cube), atol=1e-3)
    guest.click_scene((0.0, -0.3, 2.0), (0, 0, -1))  # onto the table
    _tick(app, 0.3)
    goal = app.world.human.person.goal()
    assert goal[:2] == pytest.approx([0.0, -0.3], abs=1e-3)
    assert goal[2] >= app.world.task.table.height + 0.12 - 1e-6


def test_the_rest_key_and_button_send_the_palm_home(served):
    """P (and the Rest button): the palm back where the hand rests between actions, the task's
    rest, palm down (kept still there, open and empty, it is the stop)."""
    app, viewer, probe = served
    guest = seated(app, viewer, probe)
    home = app.world.human.rest_drive()
    guest.trigger("Hand: forward")
    _tick(app, 0.3)
    assert not np.allclose(app.world.human.person.goal(), home, atol=1e-3)
    guest.trigger("Hand: rest")
    _tick(app, 0.3)
    assert np.allclose(app.world.human.person.goal(), home, atol=1e-6)
    guest.trigger("Hand: forward")
    _tick(app, 0.3)
    guest.click("Rest (P)")
    _tick(app, 0.3)
    assert np.allclose(app.world.human.person.goal(), home, atol=1e-6)


def test_the_status_panel_shows_the_latency_of_the_persons_inputs(served):
    app, viewer, probe = served
    guest = seated(app, viewer, probe)
    assert not any("input→motion" in t for t in guest.snapshot().texts.values())  # nothing measured yet
    guest.trigger("Hand: up")
    _tick(app, 0.5)
    assert app.latency.summary()["input_to_motion"]["n"] == 1
    assert guest.wait_for(lambda r: any("latency p50/p95: input→motion" in t for t in r.texts.values()), timeout=5), \
        guest.snapshot().texts


def test_every_start_prints_a_new_seat_address_and_read_only_none():
    def first_lines(*args) -> list[str]:
        proc = subprocess.Popen([sys.executable, "-m", "testbed.cli", "view", "--task", "cube_stacking", "--port", "0",
                                 *args], stderr=subprocess.PIPE, text=True)
        lines = []
        try:
            for line in proc.stderr:
                lines.append(line.strip())
                if line.startswith("seat:") or ("serving" in line and "--read-only" in args):
                    break
        finally:
            proc.terminate()
            proc.wait(timeout=30)
        return lines

    a, b = first_lines(), first_lines()
    seats = [next(line for line in lines if line.startswith("seat:")) for lines in (a, b)]
    tokens = [re.search(r"/seat/([\w-]+)$", s).group(1) for s in seats]
    assert tokens[0] != tokens[1] and all(len(t) >= 20 for t in tokens)
    assert not any(line.startswith("seat:") for line in first_lines("--read-only"))


def test_the_keys_leave_the_cameras_keys_alone():
    camera = set("WASDQE")
    assert not camera & set(MOVES), "a hand key would also move the browser's camera"


def test_a_persons_steps_reach_the_suggestions_through_the_camera_as_in_fig10():
    """Fig. 10's first two steps, done by a person: blue on the empty area, then red instead of
    green. Perception reads the stack from the camera's frames, the tracker explains each step
    and the suggestion follows: place green, then remove red in the warning colour."""
    from testbed.app.intent_agent import IntentAgent
    from testbed.app.perception_agent import PerceptionAgent

    perception = PerceptionAgent()
    intent = IntentAgent(perception, "irl")
    app = App("cube_stacking", seed=3, agents=[perception, intent])
    world = app.world
    try:
        person = Person(app)
        person.sit()
        seen = []
        for colour in ("blue", "red"):
            person.stack(colour, rest=0.5)  # not 1.2 s: a hand at rest that long after work is a stop
            s = intent.suggestion()
            seen.append((s.text, s.correction, tuple(perception.latest.objects.stack)))
        assert world.human.history == []  # no scripted action ran: every step was the person's
        assert [stack for *_, stack in seen] == [("cube_blue",), ("cube_blue", "cube_red")]
        seen = [(text, correction) for text, correction, _ in seen]
        assert seen == [("place the green cube", False), ("remove the red cube", True)], seen
    finally:
        app.close()
