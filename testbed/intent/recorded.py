"""Demonstrations recorded in the scene: per-frame readings -> episodes (section 3.2).

A task's recorder writes `tasks/<task>/demonstrations/<demonstration>.jsonl.gz`: per trial
the actions the simulated human performed (for scoring only) and the `SceneReading` of every
camera frame. `episodes` runs the state tracker over each trial's readings and gives the
(state, action, next_state) episodes the model learns from: only what perception saw.
`score` compares them with the steps the model predicts for the performed actions.
"""

from __future__ import annotations

import gzip
import json
from dataclasses import dataclass
from pathlib import Path

from testbed.errors import BadInput, Problem
from testbed.intent.encoders import StateEncoder
from testbed.intent.episodes import Step
from testbed.intent.scene_reading import SceneReading
from testbed.intent.state_tracker import StateTracker
from testbed.intent.task_model import TaskModel


@dataclass(frozen=True)
class RecordedTrial:
    trial: int
    seed: int
    actions: tuple[str, ...]
    readings: tuple[SceneReading, ...]
    scene: str | None = None  # the scene it was recorded in (`tasks.digest.scene_digest`, 16 hex digits)
    stop_at_home: bool = False  # a person drove the hand: a stop is a rest at home (state_tracker.py)


def sessions_file(folder: Path, model: str, demonstration: str) -> Path:
    """Where a `--record` folder keeps the people's sessions of one model's demonstration, in
    the recorder's line format, plain JSON lines (`app/session_recorder.py`)."""
    return Path(folder) / "demonstrations" / model / f"{demonstration}.jsonl"


def load_trials(path: Path) -> list[RecordedTrial]:
    """The recorded trials in a file, gzipped (`task record`) or plain (a folder of sessions):
    BadInput naming the file and line if malformed."""
    path = Path(path)
    if not path.exists():
        raise BadInput(path, Problem("", "recorded demonstrations (testbed task record)", "no file"))
    out = []
    opener = gzip.open if path.suffix == ".gz" else open
    try:
        with opener(path, "rt") as f:
            for n, line in enumerate(f, 1):
                if not line.strip():
                    continue
                try:
                    d = json.loads(line)
                    out.append(RecordedTrial(int(d["trial"]), int(d["seed"]), tuple(d["actions"]),
                                             tuple(SceneReading.from_dict(r, f"{path}:{n}") for r in d["readings"]),
                                             d.get("scene"), bool(d.get("stop_at_home", False))))
                except (KeyError, TypeError, ValueError) as err:
                    raise BadInput(f"{path}:{n}", Problem("", "one recorded trial as JSON", repr(err))) from None
    except (OSError, EOFError, UnicodeDecodeError) as err:  # a truncated or non-gzip file
        raise BadInput(path, Problem("", "a gzip file of JSON lines" if opener is gzip.open else "a file of JSON lines",
                                     repr(err))) from None
    return sorted(out, key=lambda t: t.trial)


def track(encoder: StateEncoder, trial: RecordedTrial) -> tuple[list[Step], StateTracker]:
    """The episode perception saw in one trial; `stop` where the trial ended with one (a
    person's session: a stop only at the hand's home, as the live tracker took it)."""
    tracker = StateTracker(encoder)
    for reading in trial.readings:
        tracker.feed(reading, stop_at_home=trial.stop_at_home)
    if trial.actions and trial.actions[-1] == encoder.task.actions[encoder.task.stop].name:
        tracker.close_trial()
    return list(tracker.steps), tracker


def recorded_trials(model: TaskModel, demonstration: str | None = None) -> list[RecordedTrial]:
    return load_trials(model.data_path(demonstration))


def episodes(model: TaskModel, demonstration: str | None = None,
             trials: list[RecordedTrial] | None = None) -> list[list[Step]]:
    encoder = model.encoder(demonstration)
    trials = trials if trials is not None else recorded_trials(model, demonstration)
    return [track(encoder, t)[0] for t in trials]


def score(model: TaskModel, demonstration: str | None = None, trials: list[RecordedTrial] | None = None) -> dict:
    """How well the tracked episodes match the performed steps: exact episodes, step counts."""
    demo = model.demonstration(demonstration)
    encoder = model.encoder(demo.name)
    trials = trials if trials is not None else recorded_trials(model, demo.name)
    exact = performed = seen = unexplained = 0
    for t in trials:
        steps, tracker = track(encoder, t)
        truth = demo.task.run(t.actions)
        exact += steps == truth
        performed += len(truth)
        seen += len(steps)
        unexplained += tracker.unexplained
    return {"model": model.name, "demonstration": demo.name, "trials": len(trials), "exact_episodes": exact,
            "performed_steps": performed, "tracked_steps": seen, "unexplained_changes": unexplained}
