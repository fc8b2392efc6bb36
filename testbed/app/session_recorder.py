"""A person's session in the seat, written as it happens: `testbed run|view --record DIR`.

A session runs from the seat being taken to its hand-back (the button, the browser leaving,
a reset or a new task, the app closing). Everything goes to `DIR/sessions/<id>.jsonl`, one
JSON event a line, flushed as it happens (an interrupt loses at most the line being written):

- `start`: the task, its file, the seed, the scene (`tasks.digest.scene_digest`, 16 digits),
  the code (`batch.code_digest`, which the command line gives), the camera's rate, the
  wall-clock start, and each intention model's state when the person sat down;
- `input`: each of the holder's commands as the app carried it out: its kind and fields, the
  simulated time, the wall-clock seconds since the start, and why it was refused, if it was;
- `frame`: each camera frame's perception reading (`SceneReading.to_dict`);
- `step`: each step an intention model's tracker explained: the model, the state before and
  after (number and name), the action, who took it (the human, or the arm), and the
  simulator's ground truth (held, areas, stack, contents) at the previous step and now, for
  scoring; never read by any model;
- `suggestion`: each suggestion shown, when it changes (text, correction, source);
- `end`: why it ended, the latency of the session (`app/latency.py`: p50/p95 of input to
  motion and of frame to suggestion), and what became a demonstration.

A session is also a demonstration of each model whose demonstrated task it carried out from
its start state to its goal, as perception saw it (its readings tracked again from the start,
exactly as `task compile` will): one line in `task record`'s format (trial, seed, rate_hz,
scene, actions, readings, code, and `stop_at_home`: a person's stop is the hand back home,
not a pause to think (intent/state_tracker.py); `actions` are the tracked ones, a person's
true actions being unknown) appended to `DIR/demonstrations/<model>/<demonstration>.jsonl`, which
`testbed task compile --include-sessions DIR` mixes with the simulated recordings.
"""

from __future__ import annotations

import dataclasses
import json
import os
import time
from datetime import datetime, timezone
from pathlib import Path

from testbed.app.loop import Agent
from testbed.app.readings import reading_from, reading_from_truth
from testbed.intent.recorded import RecordedTrial, sessions_file, track
from testbed.intent.scene_reading import SceneReading
from testbed.tasks.digest import scene_digest
from testbed.viewer.state import Command, HandBack, TakeSeat

FORMAT = "testbed-session/1"
SCENE_STAMP = 16  # as a recording's `scene` (intent/compiled.py)


def kept(reading: SceneReading, keep: tuple[str, ...]) -> SceneReading:
    """A reading with only the positions a model keeps (and the held prop's), as recorded."""
    return dataclasses.replace(reading, positions={k: v for k, v in reading.positions.items()
                                                   if k in keep or k == reading.held})


def _truth(world) -> dict:
    d = reading_from_truth(world).to_dict()
    return {"held": d["h"], "areas": d["a"], "stack": d["s"], "contents": d["c"]}


def _fields(command: Command) -> dict:
    out = {}
    for f in dataclasses.fields(command):
        if f.name in ("client_id", "received"):
            continue
        value = getattr(command, f.name)
        out[f.name] = [round(float(x), 5) for x in value] if isinstance(value, (tuple, list)) else value
    return out


class _Open:
    """The session being written."""

    def __init__(self, path: Path, world, intent) -> None:
        self.path, self.world = path, world
        self.out = path.open("a")
        self.wall0 = time.perf_counter()
        self.readings: list[SceneReading] = []
        self.step_counts = {id(w): len(w.tracker.steps) for w in (intent.watches if intent else ())}
        self.truth = _truth(world)
        self.suggestion: tuple | None = None

    def write(self, event: str, **fields) -> None:
        self.out.write(json.dumps({"event": event, **fields}, separators=(",", ":"), default=str) + "\n")
        self.out.flush()

    def wall(self) -> float:
        return round(time.perf_counter() - self.wall0, 4)


class SessionRecorder(Agent):
    """Writes each seat session to `folder` (see the module's docstring). Put it after the
    perception and intention agents: it reads what they made of each frame."""

    name = "session-recorder"

    def __init__(self, folder: Path, perception, intent=None, latency=None, code: str | None = None):
        self.folder = Path(folder)
        self.code = code  # the digest of the code recording (`batch.code_digest`, given by the command line)
        self.perception, self.intent, self.latency = perception, intent, latency
        self.world = None
        self.session: _Open | None = None
        self.written: list[Path] = []  # every session file, in order
        self._logged = None

    # ------------------------------------------------------------------ lifecycle

    def reset(self, world) -> None:
        self._end("the scene was reset")
        self.world = world
        self._logged = None
        if world.human.seated:
            self._start()  # the person keeps the seat in the new scene: a new session

    def on_input(self, command: Command, world, refused: str | None) -> None:
        if isinstance(command, TakeSeat) and refused is None and self.session is None:
            self._start()
        if self.session is not None:
            self.session.write("input", t=round(world.time, 4), wall=self.session.wall(),
                               input=type(command).__name__, fields=_fields(command), refused=refused)
        if isinstance(command, HandBack) and refused is None:
            self._end("handed back")

    def close(self) -> None:
        self._end("the app closed")

    # ------------------------------------------------------------------ each frame

    def on_frame(self, frame) -> None:
        s, observation = self.session, self.perception.latest
        if s is None or observation is None or observation is self._logged:
            return
        self._logged = observation
        reading = reading_from(observation)
        s.readings.append(reading)
        s.write("frame", reading=reading.to_dict())
        for watch in self.intent.watches if self.intent is not None else ():
            self._steps(s, watch, reading.time)
        view = self.intent.suggestion() if self.intent is not None else None
        key = None if view is None else (view.text, view.correction)
        if key is not None and key != s.suggestion:
            s.write("suggestion", t=round(reading.time, 4), text=view.text, correction=view.correction,
                    source=view.source)
        s.suggestion = key

    def _steps(self, s: _Open, watch, t: float) -> None:
        steps = watch.tracker.steps
        seen = s.step_counts.get(id(watch), 0)
        if len(steps) <= seen:
            return
        task = watch.fitted.demonstration.task
        by = watch.session.last_by or "human"
        for step in steps[seen:]:
            truth = _truth(self.world)
            s.write("step", t=round(t, 4), model=watch.fitted.model.name,
                    demonstration=watch.fitted.demonstration.name,
                    before=_state(task, step.state), action=task.actions[step.action].name,
                    after=_state(task, step.next_state), by=by, truth_before=s.truth, truth_after=truth)
            s.truth = truth
        s.step_counts[id(watch)] = len(steps)

    # ------------------------------------------------------------------ start and end

    def _start(self) -> None:
        world = self.world
        folder = self.folder / "sessions"
        folder.mkdir(parents=True, exist_ok=True)
        stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%SZ")
        path = folder / f"{world.task.name}-{stamp}-{os.getpid()}.jsonl"
        n = 1
        while path.exists():
            n += 1
            path = folder / f"{world.task.name}-{stamp}-{os.getpid()}-{n}.jsonl"
        self.session = s = _Open(path, world, self.intent)
        models = {}
        for watch in self.intent.watches if self.intent is not None else ():
            task, state = watch.fitted.demonstration.task, watch.tracker.state
            models[watch.fitted.model.name] = {"demonstration": watch.fitted.demonstration.name,
                                               "state": None if state is None else _state(task, state)}
        s.write("start", format=FORMAT, session=path.stem, task=world.task.name, task_file=str(world.task.path),
                seed=world.seed, scene=scene_digest(world.task)[:SCENE_STAMP], code=self.code,
                camera_hz=world.task.camera.rate_hz, started=datetime.now(timezone.utc).isoformat(),
                t=round(world.time, 4), models=models)
        self.written.append(path)

    def _end(self, reason: str) -> None:
        s = self.session
        if s is None:
            return
        self.session = None
        demonstrations = [self._demonstration(s, watch) for watch in
                          (self.intent.watches if self.intent is not None else ())]
        latency = self.latency.summary(since=s.wall0) if self.latency is not None else None
        s.write("end", t=round(s.world.time, 4), wall=s.wall(), reason=reason, frames=len(s.readings),
                latency=latency, demonstrations=demonstrations)
        s.out.close()

    def _demonstration(self, s: _Open, watch) -> dict:
        """The session as a demonstration of the watch's model: written where its readings,
        tracked again from the start, go from the demonstrated task's start to its goal."""
        model, demo = watch.fitted.model, watch.fitted.demonstration
        task = demo.task
        about = {"model": model.name, "demonstration": demo.name}
        readings = tuple(kept(r, model.keep) for r in s.readings)
        session = RecordedTrial(0, s.world.seed, (), readings, stop_at_home=True)  # a person's: stops at home
        steps, tracker = track(model.encoder(demo.name), session)
        if not steps:
            return {**about, "written": False, "why": "no step was seen"}
        if steps[0].state != task.start:
            return {**about, "written": False,
                    "why": f"it began in state {task.states[steps[0].state].number}, not the start "
                           f"({task.states[task.start].number})"}
        if not any(step.next_state in task.goal for step in steps):
            return {**about, "written": False, "why": f"it ended in state {task.states[tracker.state].number}, "
                                                      "short of the goal"}
        path = sessions_file(self.folder, model.name, demo.name)
        path.parent.mkdir(parents=True, exist_ok=True)
        trial = sum(1 for line in path.open() if line.strip()) if path.exists() else 0
        line = {"trial": trial, "seed": s.world.seed, "rate_hz": s.world.task.camera.rate_hz,
                "scene": scene_digest(s.world.task)[:SCENE_STAMP],
                "actions": [task.actions[step.action].name for step in steps],
                "readings": [r.to_dict() for r in readings], "stop_at_home": True, "code": self.code,
                "session": s.path.stem}
        with path.open("a") as out:
            out.write(json.dumps(line, separators=(",", ":")) + "\n")
        return {**about, "written": True, "file": str(path), "trial": trial, "steps": len(steps)}


def _state(task, index: int) -> dict:
    st = task.states[index]
    return {"number": st.number, "name": st.name}
