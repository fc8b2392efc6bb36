"""Demonstrations recorded in the scene: per-frame readings -> episodes (section 3.2).

`tools/record_demonstrations.py` writes `data/<model>.jsonl.gz`: per trial the actions the
simulated human performed (ground truth, for scoring only) and the `SceneReading` of every
camera frame. `episodes(model)` runs the state tracker over each trial's readings and gives
the (state, action, next_state) episodes the model learns from: only what perception saw.
`score` compares them with the performed steps.
"""

from __future__ import annotations

import gzip
import json
from dataclasses import dataclass
from pathlib import Path

from testbed.errors import BadInput, Problem
from testbed.intent.catalog import MODELS, IntentSpec
from testbed.intent.episodes import Step
from testbed.intent.scene_reading import SceneReading
from testbed.intent.state_tracker import StateTracker

DATA = Path(__file__).with_name("data")

__all__ = ["MODELS", "RecordedTrial", "data_path", "episodes", "load_trials", "score", "track"]


def data_path(model: str) -> Path:
    return DATA / f"{model}.jsonl.gz"


@dataclass(frozen=True)
class RecordedTrial:
    trial: int
    seed: int
    actions: tuple[str, ...]
    truth: tuple[Step, ...]
    readings: tuple[SceneReading, ...]


def load_trials(model: str, path: Path | None = None) -> list[RecordedTrial]:
    """The recorded trials of `model` (BadInput naming the file and line if malformed)."""
    if model not in MODELS:
        raise BadInput("model", Problem("", f"one of {', '.join(MODELS)}", repr(model)))
    path = path or data_path(model)
    if not path.exists():
        raise BadInput(path, Problem("", "recorded demonstrations (tools/record_demonstrations.py)", "no file"))
    out = []
    with gzip.open(path, "rt") as f:
        for n, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                d = json.loads(line)
                out.append(RecordedTrial(int(d["trial"]), int(d["seed"]), tuple(d["actions"]),
                                         tuple(Step(*map(int, s)) for s in d["truth"]),
                                         tuple(SceneReading.from_dict(r, f"{path}:{n}") for r in d["readings"])))
            except (KeyError, TypeError, ValueError, json.JSONDecodeError) as err:
                raise BadInput(f"{path}:{n}", Problem("", "one recorded trial as JSON", repr(err))) from None
    return sorted(out, key=lambda t: t.trial)


def track(spec: IntentSpec, trial: RecordedTrial) -> tuple[list[Step], StateTracker]:
    """The episode perception saw in one trial; `stop` where the trial ended with one."""
    tracker = StateTracker(spec.encoder())
    for reading in trial.readings:
        tracker.feed(reading)
    if trial.actions and trial.actions[-1] == "stop":
        tracker.close_trial()
    return list(tracker.steps), tracker


def episodes(model: str, trials: list[RecordedTrial] | None = None) -> list[list[Step]]:
    spec = MODELS[model]
    return [track(spec, t)[0] for t in (trials if trials is not None else load_trials(model))]


def score(model: str, trials: list[RecordedTrial] | None = None) -> dict:
    """How well the tracked episodes match the performed steps: exact episodes, step counts."""
    spec = MODELS[model]
    trials = trials if trials is not None else load_trials(model)
    exact = performed = seen = unexplained = 0
    for t in trials:
        steps, tracker = track(spec, t)
        exact += steps == list(t.truth)
        performed += len(t.truth)
        seen += len(steps)
        unexplained += tracker.unexplained
    return {"model": model, "trials": len(trials), "exact_episodes": exact,
            "performed_steps": performed, "tracked_steps": seen, "unexplained_changes": unexplained}
