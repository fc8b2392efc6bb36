"""A person's session in the seat, recorded (`--record DIR`): every input, each frame's reading,
the tracked steps with the state before and after, the suggestions, the latency; a session
that carries out the demonstrated plan becomes a demonstration that `task compile` learns from."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from testbed.app.intent_agent import IntentAgent
from testbed.app.latency import LatencyMeter
from testbed.app.loop import App
from testbed.app.perception_agent import PerceptionAgent
from testbed.app.session_recorder import SessionRecorder
from testbed.batch.code_digest import code_digest
from testbed.errors import BadInput
from testbed.intent.compiled import compile_demonstration, current, inputs_digest, read_compiled, compiled_path
from testbed.intent.recorded import load_trials, sessions_file, track
from testbed.intent.task_model import models_of
from testbed.tasks.loader import load_task
from testbed.viewer.state import HandBack

from seat_person import Person

PLAN = ["place blue", "place green", "place red", "stop"]


def events(path):
    return [json.loads(line) for line in path.read_text().splitlines()]


def recording_app(folder):
    perception = PerceptionAgent()
    intent = IntentAgent(perception, "irl")
    meter = LatencyMeter()
    recorder = SessionRecorder(folder, perception, intent, meter, code_digest())
    app = App("cube_stacking", seed=3, agents=[perception, intent, recorder], latency=meter)
    return app, recorder


@pytest.fixture(scope="module")
def plan_session(tmp_path_factory):
    """A person stacks blue, green, red and rests (the stop), then hands back: recorded. Over
    the green cube they think for 2 s with the open hand still: a pause away from the hand's
    home, which is no stop (the scripts' rule would take it for one)."""
    folder = tmp_path_factory.mktemp("sessions")
    app, recorder = recording_app(folder)
    try:
        person = Person(app)
        person.sit()
        for colour in ("blue", "green", "red"):
            person.stack(colour, rest=0.5, think=2.0 if colour == "green" else 0.0)
        person.wait(2.0)  # an open, empty hand still for 1.2 s after the work: the stop
        app.apply(HandBack())
        truth = list(app.world.task_state().stack)
    finally:
        app.close()
    return folder, recorder.written, truth


def test_a_session_records_inputs_readings_steps_suggestions_and_latency(plan_session):
    folder, written, truth = plan_session
    assert truth == ["cube_blue", "cube_green", "cube_red"]
    assert len(written) == 1
    log = events(written[0])
    kinds = [e["event"] for e in log]
    assert kinds[0] == "start" and kinds[-1] == "end"
    start, end = log[0], log[-1]
    assert start["task"] == "cube_stacking" and start["seed"] == 3 and len(start["scene"]) == 16
    assert start["code"] == code_digest()
    inputs = [e for e in log if e["event"] == "input"]
    assert inputs[0]["input"] == "TakeSeat" and inputs[-1]["input"] == "HandBack"
    moves = [e for e in inputs if e["input"] == "MoveHand"]
    rests = [e for e in inputs if e["input"] == "RestHand"]  # the rest key, after each cube
    assert len(moves) == 3 * 12 and len(rests) == 3 and all(e["refused"] is None for e in inputs)
    assert [e["fields"]["gesture"] for e in inputs if e["input"] == "ShapeHand"] == ["Grip", "Empty"] * 3
    times = [e["t"] for e in inputs]
    assert times == sorted(times) and times[-1] > times[0] + 10  # simulated seconds, in order
    frames = [e["reading"] for e in log if e["event"] == "frame"]
    assert end["frames"] == len(frames) > start["camera_hz"] * (times[-1] - times[0]) * 0.9  # every frame
    assert frames[-1]["s"] == ["cube_blue", "cube_green", "cube_red"]  # what perception saw
    steps = [e for e in log if e["event"] == "step"]
    assert [s["action"] for s in steps] == PLAN
    model = models_of(load_task("cube_stacking"))[0]
    task = model.demonstration("blue_green_red").task
    expected = task.run(PLAN)
    assert [(s["before"]["number"], s["after"]["number"]) for s in steps] == \
        [(task.states[e.state].number, task.states[e.next_state].number) for e in expected]
    assert [s["truth_after"]["stack"] for s in steps[:3]] == [["cube_blue"], ["cube_blue", "cube_green"], truth]
    assert all(s["by"] == "human" for s in steps)
    shown = [(e["text"], e["correction"]) for e in log if e["event"] == "suggestion"]
    assert ("place the green cube", False) in shown and ("place the red cube", False) in shown
    assert not any(correction for _, correction in shown)  # the plan, followed: nothing to correct
    motion = end["latency"]["input_to_motion"]
    assert motion["n"] == len(moves) + len(rests) + 6 and 0 < motion["p50_ms"] <= motion["p95_ms"]
    assert end["latency"]["frame_to_suggestion"]["n"] > 0
    assert end["reason"] == "handed back"
    assert end["demonstrations"] == [{"model": model.name, "demonstration": "blue_green_red", "written": True,
                                      "file": str(sessions_file(folder, model.name, "blue_green_red")),
                                      "trial": 0, "steps": 4}]


def test_the_session_compiles_with_the_recordings_into_a_model_with_the_same_states(plan_session):
    folder, *_ = plan_session
    model = models_of(load_task("cube_stacking"))[0]
    path = sessions_file(folder, model.name, "blue_green_red")
    [trial] = load_trials(path)  # task record's line format, read by the recordings' reader
    assert trial.stop_at_home  # a person's: the pause over green is no stop when compiled either
    demo = model.demonstration("blue_green_red")
    steps, _ = track(model.encoder(demo.name), trial)
    assert steps == demo.task.run(PLAN) and list(trial.actions) == PLAN
    shipped = read_compiled(compiled_path(model, demo.name))
    result, doc = compile_demonstration(model, demo.name, write=False, sessions=path)
    assert result.sessions == 1 and result.trials == shipped["trials"] + 1
    assert doc["sessions"] == {"file": str(path.resolve()), "trials": 1}
    assert [(s["number"], s["name"]) for s in doc["states"]] == [(s["number"], s["name"]) for s in shipped["states"]]
    assert doc["inputs"] != shipped["inputs"]  # what it was made from: the sessions too
    before = inputs_digest(model, demo.name, "recorded", path.resolve())
    copy = folder / "copy.jsonl"
    copy.write_text(path.read_text() + path.read_text())
    assert inputs_digest(model, demo.name, "recorded", copy.resolve()) != before
    assert current(model, demo.name) is not None  # the shipped model is untouched


def test_sessions_from_another_scene_are_refused_naming_the_file_and_the_remedy(plan_session, tmp_path):
    folder, *_ = plan_session
    model = models_of(load_task("cube_stacking"))[0]
    line = json.loads(sessions_file(folder, model.name, "blue_green_red").read_text())
    other = sessions_file(tmp_path, model.name, "blue_green_red")
    other.parent.mkdir(parents=True)
    other.write_text(json.dumps({**line, "scene": "0" * 16}) + "\n")
    with pytest.raises(BadInput) as err:
        compile_demonstration(model, "blue_green_red", write=False, sessions=other)
    assert str(other) in err.value.message and "--record" in err.value.message


def test_a_session_that_does_not_carry_out_the_plan_is_not_a_demonstration(tmp_path):
    app, recorder = recording_app(tmp_path)
    try:
        person = Person(app)
        person.sit()
        person.wait(0.5)
        app.apply(HandBack())
    finally:
        app.close()
    [path] = recorder.written
    end = events(path)[-1]
    assert end["reason"] == "handed back"
    assert [d["written"] for d in end["demonstrations"]] == [False]
    assert not (tmp_path / "demonstrations").exists()


def test_compile_include_sessions_refuses_a_folder_with_none(tmp_path):
    out = subprocess.run([sys.executable, "-m", "testbed.cli", "task", "compile", "cube_stacking",
                          "--include-sessions", str(tmp_path)], capture_output=True, text=True)
    assert out.returncode == 2, out.stderr
    assert str(tmp_path) in out.stderr and "--include-sessions" in out.stderr


def test_a_record_folder_that_cannot_be_written_is_refused_before_serving(tmp_path):
    taken = tmp_path / "a-file"
    taken.write_text("not a folder")
    out = subprocess.run([sys.executable, "-m", "testbed.cli", "view", "--task", "cube_stacking", "--port", "0",
                          "--steps", "10", "--record", str(taken)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 2, out.stderr
    assert str(taken) in out.stderr and "--record" in out.stderr and "serving" not in out.stderr


def test_the_latency_meter_times_hand_inputs_to_the_next_step_and_frames_to_their_publication():
    from testbed.viewer.state import MoveHand, Play

    meter = LatencyMeter()
    move = MoveHand(delta=(0.02, 0, 0, 0, 0, 0), received=0.0)
    meter.command(move, step_count=10, refused=None)
    meter.command(MoveHand(delta=(1, 0, 0, 0, 0, 0), received=0.0), step_count=10, refused="out of reach")
    meter.command(Play(received=0.0), step_count=10, refused=None)  # not a hand input
    meter.stepped(10)  # the step the command came in: not yet moved
    assert meter.summary()["input_to_motion"] == {"n": 0}
    meter.stepped(11)
    motion = meter.summary()["input_to_motion"]
    assert motion["n"] == 1 and motion["p50_ms"] > 0  # measured from `received`, on perf_counter's clock
    meter.published()
    assert meter.summary()["frame_to_suggestion"] == {"n": 0}  # no frame since
    import time

    meter.frame(time.perf_counter() - 0.05)
    meter.published()
    frame = meter.summary()["frame_to_suggestion"]
    assert frame["n"] == 1 and frame["p50_ms"] >= 50
    assert "input→motion" in meter.line() and "frame→suggestion" in meter.line()
