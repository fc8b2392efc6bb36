"""`testbed task record`: the demonstrations, performed in the scene and read by perception.

The IRL paper's method (section 3.2): "we implement each task 100 times ... and analyze the
transitions among them". Each trial's action sequence comes from the task file's
demonstration (its plan and imperfections, `intent.demonstrator`, seeded); the simulated human
performs it in a fresh world of its own seed (speed, amplitude and timing vary), the overhead
camera renders, and perception reads every frame. What is written is what perception saw: one
`SceneReading` per frame, with the performed actions beside it for scoring.

Files, per demonstration, in the model's task folder:
- `demonstrations/<name>.partial.jsonl`: one JSON line per trial as it finishes (in whatever
  order the workers finish): an interrupted recording resumes from it, keeping every finished
  trial;
- `demonstrations/<name>.jsonl.gz`: written once every trial is done, sorted by trial and
  gzipped without a time stamp, so the same seed gives the same file byte for byte, however
  many workers recorded it.
A trial already on file is kept if it was recorded from the same scene (`digest.scene_digest`),
seed, camera rate and actions; only the others are recorded. The trials run on a pool of
`testbed.batch` (this process, worker processes or Ray), as a sweep's jobs do: only task files
and seeds travel to the workers (each builds its own scene), never live objects, and a trial
that fails (raises, or its worker dies twice) is reported, not fatal.

Each trial's line names the code that recorded it (`code`, `testbed.batch.code_digest`;
readers of a recording take the fields they know and ignore it): an interrupted recording
resumed by other code is refused (its partial file's trials would be kept beside trials of
this code), saying how many, unless `force` records every trial again. A finished recording
is up to date when its trials match the scene (the digest of what they were made from), as
before: the code digest says which code made it, and does not make the shipped recordings
stale at every edit of the package. One recording at a time writes a demonstration: `record` holds
`<name>.partial.jsonl.lock` beside the partial file (`testbed.batch.folder_lock`) from before
it reads what is on file to the end; a second one is refused, naming the process holding it.
"""

from __future__ import annotations

import dataclasses
import functools
import gzip
import io
import json
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path

from testbed.batch import folder_lock
from testbed.batch.code_digest import code_digest, made_by
from testbed.batch.local import SerialPool
from testbed.batch.pool import Pool
from testbed.batch.scheduler import run_jobs
from testbed.errors import BadInput, Problem
from testbed.intent.demonstrator import demonstrate
from testbed.intent.task_model import TaskModel
from testbed.tasks.digest import scene_digest
from testbed.tasks.spec import Task

RATE_HZ = 5.0
"""The camera rate while recording (the live app renders at the task's 10 Hz): the tracker
needs 3 frames and 0.2 s to believe a state, which 5 Hz gives with margin."""


@dataclass(frozen=True)
class TrialJob:
    """One trial to record: everything a worker needs, as plain data."""

    task: str  # the task file; the worker loads it
    demonstration: str
    trial: int
    seed: int
    actions: tuple[str, ...]
    rate_hz: float
    keep: tuple[str, ...]
    scene: str

    def matches(self, line: dict) -> bool:
        """Whether a recorded line is this trial, recorded from the same scene."""
        return (line.get("trial") == self.trial and line.get("seed") == self.seed
                and line.get("rate_hz") == self.rate_hz and line.get("scene") == self.scene
                and tuple(line.get("actions") or ()) == self.actions)


@dataclass
class RecordResult:
    demonstration: str
    path: Path
    trials: int
    recorded: int = 0
    kept: int = 0
    failed: list[tuple[int, str]] = field(default_factory=list)
    seconds: float = 0.0
    sim_seconds: float = 0.0

    @property
    def complete(self) -> bool:
        return not self.failed

    def to_dict(self) -> dict:
        return {"demonstration": self.demonstration, "file": str(self.path), "trials": self.trials,
                "recorded": self.recorded, "kept": self.kept,
                "failed": [{"trial": t, "error": e} for t, e in self.failed],
                "seconds": round(self.seconds, 2), "sim_seconds": round(self.sim_seconds, 1)}


def plan_jobs(task: Task, model: TaskModel, demonstration: str, trials: int, seed: int,
              rate_hz: float = RATE_HZ) -> list[TrialJob]:
    """The seeded trials of one demonstration: trial k is the demonstrator's k-th episode,
    performed in a world seeded seed + k (the first k trials are the same for any count)."""
    demo = model.demonstration(demonstration)
    names = [a.name for a in demo.task.actions]
    episodes = demonstrate(demo.script, trials, seed=seed, sampling=model.settings.sampling)
    scene = scene_digest(task)[:16]
    return [TrialJob(task.path, demo.name, k, seed + k, tuple(names[s.action] for s in episode), rate_hz,
                     model.keep, scene) for k, episode in enumerate(episodes)]


def partial_path(final: Path) -> Path:
    return final.with_name(final.name.removesuffix(".jsonl.gz") + ".partial.jsonl")


def lock_path(final: Path) -> Path:
    """The lock a recording of `final` holds: beside its partial file."""
    partial = partial_path(final)
    return partial.with_name(partial.name + ".lock")


def read_lines(path: Path) -> list[dict]:
    """The trials in a recording (final or partial); a damaged last line (an interrupt) is dropped."""
    if not path.exists():
        return []
    opener = gzip.open if path.suffix == ".gz" else open
    out = []
    with opener(path, "rt") as f:
        for line in f:
            try:
                out.append(json.loads(line))
            except json.JSONDecodeError:
                continue
    return out


def write_final(path: Path, lines: Iterable[dict]) -> None:
    """The finished recording: sorted by trial, gzipped with no time stamp (byte-identical)."""
    buffer = io.BytesIO()
    with gzip.GzipFile(fileobj=buffer, mode="wb", mtime=0) as g:
        for line in sorted(lines, key=lambda d: d["trial"]):
            g.write((json.dumps(line, separators=(",", ":"), sort_keys=True) + "\n").encode())
    tmp = path.with_suffix(".tmp")
    tmp.write_bytes(buffer.getvalue())
    tmp.replace(path)


def record(jobs: list[TrialJob], final: Path, pool: Callable[[], Pool] = SerialPool, force: bool = False,
           progress: Callable[[int, int, int], None] | None = None) -> RecordResult:
    """Record the jobs of one demonstration into `final`, keeping the trials already there.

    `pool()` makes the pool the trials run on (`testbed.batch.backends.make_pool`; default this
    process), only when there is something to record; `progress(done, failed, total)` is
    called as trials finish. A recording with trials the jobs do not have (more of them) is
    kept unless `force`: nothing recorded is lost silently; so is one whose trials were recorded
    by other code. Holds the recording's lock (`lock_path`) throughout.
    """
    with folder_lock.hold(lock_path(final)):
        return _record(jobs, final, pool, force, progress)


def _record(jobs: list[TrialJob], final: Path, pool: Callable[[], Pool], force: bool,
            progress: Callable[[int, int, int], None] | None) -> RecordResult:
    started = time.perf_counter()
    name = jobs[0].demonstration if jobs else final.name
    result = RecordResult(name, final, len(jobs))
    partial = partial_path(final)
    code = code_digest()
    resumed = {d["trial"]: d for d in read_lines(partial)}
    existing = {d["trial"]: d for d in read_lines(final)} | resumed
    planned = {j.trial for j in jobs}
    extra = sorted(t for t in existing if t not in planned)
    if extra and not force:
        raise BadInput(final, Problem("", f"a recording of the {len(jobs)} planned trials (pass `force` to "
                                          f"replace it, or another `final` to record elsewhere)",
                                      f"{len(existing)} trials on file, {len(extra)} beyond them"))
    done = {j.trial: existing[j.trial] for j in jobs if j.trial in existing and j.matches(existing[j.trial])}
    if force:
        done = {}
    other = [line.get("code") for t, line in done.items() if t in resumed and line.get("code") != code]
    if other:
        raise BadInput(final, Problem("", f"trials recorded by this code ({code}) to keep: the recording would have "
                                          f"kept {len(other)} trial(s) recorded by other code (pass `force` to record "
                                          "every trial again, or another `final` to record elsewhere)",
                                      f"{len(other)} trial(s) with {made_by(other)}"))
    result.kept = len(done)
    todo = [j for j in jobs if j.trial not in done]
    if not todo and final.exists() and not extra and len(read_lines(final)) == len(jobs):
        result.seconds = time.perf_counter() - started
        return result  # up to date
    final.parent.mkdir(parents=True, exist_ok=True)
    if force or not partial.exists():
        partial.write_text("".join(json.dumps(done[t], separators=(",", ":")) + "\n" for t in sorted(done)))
    if progress is not None:
        progress(len(done), 0, len(jobs))
    with partial.open("a") as out:
        for outcome in run_jobs(pool(), record_trial, todo):
            job = outcome.job
            if not outcome.ok:
                result.failed.append((job.trial, outcome.error))
            else:
                line, sim_s = outcome.value
                line = {**line, "code": code}
                out.write(json.dumps(line, separators=(",", ":")) + "\n")
                out.flush()
                done[job.trial] = line
                result.recorded += 1
                result.sim_seconds += sim_s
            if progress is not None:
                progress(len(done), len(result.failed), len(jobs))
    if not result.failed:
        write_final(final, done.values())
        partial.unlink(missing_ok=True)
    result.seconds = time.perf_counter() - started
    return result


# ------------------------------------------------------------------------------ workers


def record_trial(job: TrialJob) -> tuple[dict, float]:
    """A worker's job, one trial in a fresh world of its own: (the JSON line to store,
    simulated seconds). What it raises is the trial's failure (the pool reports it)."""
    from testbed.app.headless import Headless
    from testbed.app.loop import Agent
    from testbed.app.perception_agent import PerceptionAgent
    from testbed.app.readings import reading_from
    from testbed.tasks.loader import load_task

    class ReadingLog(Agent):
        name = "reading-log"

        def __init__(self, perception: PerceptionAgent):
            self.perception, self.readings = perception, []

        def on_frame(self, frame) -> None:
            if self.perception.latest is not None:
                self.readings.append(reading_from(self.perception.latest, job.keep).to_dict())

    task = load_task(job.task)
    task = dataclasses.replace(task, camera=dataclasses.replace(task.camera, rate_hz=job.rate_hz))
    perception = PerceptionAgent(_reader())
    log = ReadingLog(perception)
    with Headless(task, job.seed, [perception, log]) as run:
        for action in job.actions:
            run.perform(action)
        sim_time = run.world.time
    line = {"trial": job.trial, "seed": job.seed, "rate_hz": job.rate_hz, "scene": job.scene,
            "actions": list(job.actions), "readings": log.readings}
    return line, sim_time


@functools.cache
def _reader():
    """The gesture reader, loaded once per process, on one thread (the workers share the cores)."""
    import torch

    from testbed.perception.pipeline import GestureReader

    torch.set_num_threads(1)
    return GestureReader.from_weights()

