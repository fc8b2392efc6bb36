"""The viewer, server side: a node for every body, poses within a millimetre of the world's,
many clients joining and leaving, bad commands refused while the loop keeps running."""

from __future__ import annotations

import socket
import subprocess
import sys
import time

import numpy as np
import pytest

from testbed.app.loop import App
from testbed.sim.world import HumanCommand
from testbed.viewer.probe import ViserProbe
from testbed.viewer.server import Viewer
from testbed.viewer.state import ChooseTask, Reset


@pytest.fixture
def served():
    """A viewer on a free port with an app on `task`; everything closed afterwards."""
    made = []

    def serve(task: str, read_only: bool = False):
        viewer = Viewer(port=0, read_only=read_only)
        app = App(task, viewer=viewer)
        made.append((app, viewer))
        return app, viewer

    yield serve
    for app, viewer in made:
        app.close()
        viewer.close()


def _tick(app, seconds: float, realtime: bool = True) -> None:
    for _ in range(int(seconds * 30)):
        app.tick(1 / 30)
        if realtime:
            time.sleep(1 / 30)


def _visual_bodies(app) -> set[str]:
    return {b.name for b in app.world.describe().bodies if b.links}


def test_the_scene_tree_holds_a_node_for_every_body(served):
    app, viewer = served("tabletop")
    probe = ViserProbe(viewer.url)
    try:
        expected = {f"/scene/{name}" for name in _visual_bodies(app)}
        assert {"/scene/robot", "/scene/bear", "/scene/hand_left", "/scene/cup"} <= expected
        assert probe.wait_for(lambda r: expected <= r.nodes, timeout=20), expected - probe.snapshot().nodes
        assert any(n.startswith("/scene/robot/panda_link") for n in probe.snapshot().nodes)
    finally:
        probe.close()


def test_mirrored_pose_matches_the_world_within_a_millimetre(served):
    app, viewer = served("cube_stacking")
    probe = ViserProbe(viewer.url)
    try:
        app.world.submit(HumanCommand("place blue"))
        while not app.world.idle:
            app.tick(1 / 30)
        _tick(app, 0.5)
        true = np.array(app.world.snapshot().bodies["cube_blue"].links["cube"].position)
        node = "/scene/cube_blue/cube"
        assert probe.wait_for(lambda r: node in r.positions and np.linalg.norm(
            np.array(r.positions[node]) - true) < 1e-3, timeout=5)
        assert np.linalg.norm(true[:2] - np.array(app.world.task.places["stack"])) < 0.02  # it did move
    finally:
        probe.close()


def test_clients_join_late_and_leave(served):
    app, viewer = served("cube_stacking")
    first, second = ViserProbe(viewer.url), ViserProbe(viewer.url)
    try:
        app.world.submit(HumanCommand("place red"))
        _tick(app, 1.0)
        assert first.snapshot().pose_updates > 0 and second.snapshot().pose_updates > 0
        first.close()
        before = second.snapshot().pose_updates
        _tick(app, 1.0)
        assert second.snapshot().pose_updates > before  # the other client keeps receiving
        late = ViserProbe(viewer.url)
        try:
            _tick(app, 0.5)
            expected = {f"/scene/{name}" for name in _visual_bodies(app)}
            assert late.wait_for(lambda r: expected <= r.nodes, timeout=10)
            hand = "/scene/hand_right/palm"
            truth = np.array(app.world.snapshot().bodies["hand_right"].links["palm"].position)
            assert late.wait_for(lambda r: hand in r.positions and np.linalg.norm(
                np.array(r.positions[hand]) - truth) < 0.05, timeout=5)
        finally:
            late.close()
    finally:
        second.close()


def test_malformed_commands_are_refused_and_the_loop_keeps_running(served):
    app, viewer = served("cube_stacking")
    probe = ViserProbe(viewer.url)
    try:
        _tick(app, 0.2)
        assert not viewer.request_action("fly to the moon")
        assert not viewer.request_speed(99.0)
        assert not viewer.request_speed("fast")
        assert viewer.request_action("remove red")  # known, but impossible: the world refuses it
        assert viewer.request_speed(2.0)
        steps = app.world.step_count
        _tick(app, 0.5)
        assert app.world.step_count > steps and app.speed == 2.0
        assert probe.wait_for(lambda r: r.types.get("NotificationShowMessage", 0) >= 4, timeout=5), probe.snapshot().types
        assert any(e.kind == "refused" and "remove red" in e.message for e in app.world.events)
    finally:
        probe.close()


def test_reset_and_task_change_leave_no_stale_nodes(served):
    app, viewer = served("cube_stacking")
    probe = ViserProbe(viewer.url)
    try:
        _tick(app, 0.3, realtime=False)
        count = len(probe.snapshot().nodes) if probe.wait_for(lambda r: "/scene/cube_red" in r.nodes) else 0
        viewer.commands.put(Reset())
        _tick(app, 0.3)
        assert probe.wait_for(lambda r: len(r.nodes) == count and "/scene/cube_red" in r.nodes, timeout=10)
        viewer.commands.put(ChooseTask("bear_play"))
        _tick(app, 0.3)
        assert probe.wait_for(lambda r: "/scene/bear" in r.nodes and "/scene/cube_red" not in r.nodes, timeout=20)
        assert app.world.task.name == "bear_play"
    finally:
        probe.close()


def test_read_only_hides_the_controls(served):
    _, viewer = served("cube_stacking", read_only=True)
    probe = ViserProbe(viewer.url)
    try:
        assert probe.wait_for(lambda r: r.types.get("GuiHtmlMessage", 0) >= 1, timeout=10)
        # the controls (seven buttons) come in the same first batch as the panels when they are
        # built; a second more gives any late one time to show
        assert not probe.wait_for(lambda r: r.types.get("GuiButtonMessage", 0) > 0, timeout=1.0), probe.snapshot().types
    finally:
        probe.close()


def test_a_busy_port_is_a_clear_error_with_exit_2():
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        result = subprocess.run([sys.executable, "-m", "testbed.cli", "view", "--task", "cube_stacking",
                                 "--port", str(port)], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert f"{port}" in result.stderr and "a free port" in result.stderr


def test_serves_this_machine_only_unless_told():
    viewer = Viewer(port=0)
    try:
        assert viewer.url.startswith("http://127.0.0.1:")
    finally:
        viewer.close()
    result = subprocess.run([sys.executable, "-m", "testbed.cli", "view", "--task", "cube_stacking",
                             "--host", "0.0.0.0", "--port", "0", "--steps", "30", "--json"],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "any machine that can reach this one" in result.stderr


def test_a_finished_script_replays_in_a_fresh_world_and_the_loop_goes_on():
    """`testbed run` plays its scenario again REPLAY_PAUSE after it ends: a new world, the
    script from its first step, and the loop stepping on (it once stepped the closed world
    within the same tick, and the main job died at its first replay)."""
    from testbed.tasks.scenario import load_scenario

    scenario = load_scenario("tests/sweep_scenarios/place_blue.yaml")
    app = App(scenario.task.path, seed=scenario.seed, scenario=scenario, replay=True)
    try:
        first = app.world
        while app.world is first:
            assert first.time < 60.0, "the script never finished and replayed"
            app.tick(0.25)  # a slow tick: many physics steps, the reload falls inside one
        assert first.client is None  # the old world was closed
        started = app.world.step_count
        for _ in range(20):
            app.tick(0.25)
        assert app.world.step_count > started + 20 * 0.25 * 240 * 0.9
        assert [e.message for e in app.world.events if e.kind == "started"][:1] == ["place blue"]
        assert app.world.time < 20 * 0.25 + 1.0  # the new world's own clock, from 0
    finally:
        app.close()
