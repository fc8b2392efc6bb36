"""`testbed task validate`: everything wrong with a task, at once, in three stages.

1. **The file**: its schema, names, model files and placement (`tasks.loader`).
2. **The model, symbolically** (`intent.task_model` checks all of it as it compiles): the goal
   is reachable from the start, every action is possible in some reachable state, every state
   but the goal has a way on (an action to another state), each demonstration's plan and
   imperfections are valid step by step; and each scenario beside the task loads (its file
   and line for every fault). Notes (not faults): states from which a demonstrated goal
   cannot be reached, demonstrations not recorded yet.
3. **In the scene** (`--physical`): each demonstration's plan is performed `trials` times
   (seeded) by the simulated human; after every step the state perception reads back must be
   the state the model predicts. The first step where they differ is reported with the frame
   saved as PNG, and with the state the simulator really is in (read through the same
   predicates), which says whether the motion or the eye was wrong. The trials are jobs of
   `testbed.batch` (`workers` of them side by side in worker processes); one that raises, or
   whose worker dies twice, is reported with its error.

A scenario file is one of two kinds, told apart by its top-level keys (`scenario_kind`): an
intention scenario has `steps:` (`tasks.scenario`), a bear scenario has `trials:` (the HBKN
experiments, `hbkn.bear_scenario`); each is read with its own schema.

Stages 1 and 2 make a faulty file bad input (exit 2); a stage 3 mismatch or failed trial is a
failed check (exit 1). A stage runs only if the ones before it passed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from testbed.batch.backends import make_pool
from testbed.batch.scheduler import run_jobs
from testbed.errors import EXIT_BAD_INPUT, EXIT_CHECK_FAILED, EXIT_OK, BadInput, Problem
from testbed.intent.task_model import TaskModel, models_of
from testbed.tasks.loader import load_task, task_path
from testbed.tasks.spec import Task

STAGES = ("the file", "the model", "the scene")


@dataclass(frozen=True)
class Finding:
    """A problem in a file (a stage 1 or 2 fault)."""

    file: str
    problem: Problem

    def __str__(self) -> str:
        p = self.problem
        where = f"{self.file}:{p.line}" if p.line is not None else self.file
        return f"{where}: {p.field + ': ' if p.field else ''}expected {p.expected}" + (
            f", got {p.got}" if p.got is not None else "")

    def to_dict(self) -> dict:
        return {"file": self.file} | self.problem.to_dict()


@dataclass(frozen=True)
class Mismatch:
    """Stage 3: the first step of a trial where perception did not read the predicted state."""

    model: str
    demonstration: str
    trial: int
    seed: int
    step: int
    action: str
    predicted: str
    perceived: str
    actual: str
    frame: str | None

    def __str__(self) -> str:
        verdict = ("the scene is in the predicted state: perception misread it" if self.actual == self.predicted
                   else "the scene itself is not in the predicted state")
        return (f"{self.model}/{self.demonstration} trial {self.trial} (seed {self.seed}), step {self.step} "
                f"({self.action}): predicted {self.predicted}, perception read {self.perceived}, the simulator "
                f"has {self.actual} ({verdict})" + (f"; frame {self.frame}" if self.frame else ""))

    def to_dict(self) -> dict:
        return dict(self.__dict__)


@dataclass
class ValidationStage:
    number: int
    ran: bool = False
    findings: list[Finding] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def name(self) -> str:
        return STAGES[self.number - 1]

    def to_dict(self) -> dict:
        return {"stage": self.number, "name": self.name, "ran": self.ran,
                "problems": [f.to_dict() for f in self.findings], "notes": list(self.notes)}


@dataclass
class Report:
    path: str
    task: str | None
    stages: list[ValidationStage]
    mismatches: list[Mismatch] = field(default_factory=list)
    trials: int = 0
    steps_checked: int = 0
    failed: list[str] = field(default_factory=list)  # stage 3 trials that raised (or whose worker died)

    @property
    def exit_code(self) -> int:
        if any(s.findings for s in self.stages[:2]):
            return EXIT_BAD_INPUT
        return EXIT_CHECK_FAILED if self.mismatches or self.failed else EXIT_OK

    def to_dict(self) -> dict:
        return {"file": self.path, "task": self.task, "ok": self.exit_code == EXIT_OK,
                "stages": [s.to_dict() for s in self.stages],
                "physical": {"trials": self.trials, "steps": self.steps_checked,
                             "mismatches": [m.to_dict() for m in self.mismatches], "failed": list(self.failed)}}

    def lines(self) -> list[str]:
        out = [f"validate {self.path}" + (f" (task {self.task})" if self.task else "")]
        for s in self.stages:
            if not s.ran:
                out.append(f"stage {s.number}, {s.name}: not run" + (" (the stages before it failed)"
                                                                     if s.number < 3 or self.exit_code else
                                                                     " (--physical runs it)"))
                continue
            bad = len(s.findings) + (len(self.mismatches) + len(self.failed) if s.number == 3 else 0)
            extra = f" ({self.trials} trials, {self.steps_checked} steps)" if s.number == 3 else ""
            out.append(f"stage {s.number}, {s.name}: " + (f"{bad} problem(s)" if bad else "ok") + extra)
            out += [f"  - {f}" for f in s.findings]
            if s.number == 3:
                out += [f"  - {m}" for m in self.mismatches]
                out += [f"  - {f}" for f in self.failed]
            out += [f"  note: {n}" for n in s.notes]
        return out


def validate(path: str | Path, physical: bool = False, trials: int = 1, seed: int = 0, out: Path | None = None,
             workers: int = 1, demonstrations: tuple[str, ...] | None = None) -> Report:
    file = str(task_path(path))
    stages = [ValidationStage(1), ValidationStage(2), ValidationStage(3)]
    report = Report(file, None, stages)
    stages[0].ran = True
    try:
        task = load_task(file)
    except BadInput as err:
        stages[0].findings += [Finding(err.source, p) for p in err.problems]
        return report
    report.task = task.name
    stages[1].ran = True
    try:
        models = models_of(task)
    except BadInput as err:
        stages[1].findings += [Finding(err.source, p) for p in err.problems]
        models = ()
    if not task.models:
        stages[1].notes.append("the task declares no intention model (a model: section)")
    for model in models:
        _check_model(model, stages[1])
    _check_scenarios(task, stages[1])
    if stages[1].findings or not physical:
        return report
    stages[2].ran = True
    out = out or Path(file).parent / "validate"
    known = [name for model in models for name in model.demonstrations]
    unknown = [d for d in demonstrations or () if d not in known]
    if unknown:
        raise BadInput("demonstrations", Problem("", f"a demonstration of the task ({', '.join(known)})",
                                                 ", ".join(unknown)))
    if workers < 1:
        raise BadInput("workers", Problem("", "a whole number of at least 1", str(workers)))
    jobs = [(task.path, model.name, name, k, seed + k, str(out))
            for model in models for name in model.demonstrations
            if demonstrations is None or name in demonstrations for k in range(trials)]
    pool = make_pool("processes" if workers > 1 and len(jobs) > 1 else "serial", min(workers, len(jobs) or 1))
    for outcome in run_jobs(pool, check_trial, jobs):
        report.trials += 1
        if not outcome.ok:
            _, model_name, demo_name, trial, trial_seed, _ = outcome.job
            report.failed.append(f"{model_name}/{demo_name} trial {trial} (seed {trial_seed}) could not be "
                                 f"performed: {outcome.error}")
            continue
        trial_steps, mismatch = outcome.value
        report.steps_checked += trial_steps
        if mismatch is not None:
            report.mismatches.append(mismatch)
    return report


def _check_model(model: TaskModel, stage: ValidationStage) -> None:
    """What is worth knowing of a sound model: states from which a demonstrated task's goal
    cannot be reached (the default policy stops there), demonstrations not recorded yet."""
    task = model.task
    for name, demo in model.demonstrations.items():
        cannot = np.nonzero(~np.isfinite(demo.task.distances(demo.task.goal)))[0]
        if cannot.size:
            listed = ", ".join(str(task.states[s].number) for s in cannot[:12])
            stage.notes.append(f"{model.name}/{name}: the goal cannot be reached from {cannot.size} state(s) "
                               f"({listed}); the default policy stops there")
        if not model.data_path(name).exists():
            stage.notes.append(f"{model.name}/{name}: not recorded yet (testbed task record)")


def _check_scenarios(task: Task, stage: ValidationStage) -> None:
    """Each scenario beside the task, read with its kind's schema (intention or bear); an
    intention scenario's steps also walked through the task's models (a step a model forbids
    where the steps before it lead is a fault, with the model's message)."""
    from testbed.hbkn.bear_scenario import load_bear_scenario
    from testbed.intent.scenario_steps import check_scenario
    from testbed.tasks.scenario import load_scenario, scenario_kind

    folder = Path(task.path).parent / "scenarios"
    for path in sorted(folder.glob("*.yaml")) if folder.is_dir() else ():
        bear = scenario_kind(path) == "bear"
        try:
            if bear:
                load_bear_scenario(path)
            else:
                check_scenario(load_scenario(path))
        except BadInput as err:
            if err.source == str(path):
                stage.findings += [Finding(str(path), p) for p in err.problems]
            else:
                stage.findings.append(Finding(str(path), Problem("", "a scenario that loads", err.message)))


# ------------------------------------------------------------------------------ stage 3


def check_trial(job: tuple) -> tuple[int, Mismatch | None]:
    """Perform one demonstration's plan in a fresh world; the steps checked and the first
    mismatch between the predicted state and the one perception read (with the frame)."""
    from testbed.app.headless import Headless
    from testbed.app.loop import Agent
    from testbed.app.perception_agent import PerceptionAgent
    from testbed.app.readings import reading_from, reading_from_truth
    from testbed.authoring.record import _reader
    from testbed.contract.png import write_png
    from testbed.intent.state_tracker import StateTracker
    from testbed.intent.task_model import model_of

    task_file, model_name, demo_name, trial, seed, out = job
    task = load_task(task_file)
    model = model_of(task, model_name)
    demo = model.demonstration(demo_name)
    encoder = model.encoder(demo_name)
    tracker = StateTracker(encoder)
    perception = PerceptionAgent(_reader())

    class Reader(Agent):
        def on_frame(self, frame) -> None:
            if perception.latest is not None:
                tracker.feed(reading_from(perception.latest))

    states = demo.task.states
    label = lambda s: "nothing it can read" if s is None else f"{states[s].number} ({states[s].name})"  # noqa: E731
    predicted = demo.task.run(demo.script.plan)
    steps = [("the start", demo.task.start)] + [(a, st.next_state) for a, st in zip(demo.script.plan, predicted)]
    with Headless(task, seed, [perception, Reader()]) as run:
        checked = 0
        for k, (action, expected) in enumerate(steps):
            refused = None
            try:
                run.perform(action) if k else run.advance(0.6)
            except BadInput as err:
                refused = err.message
            checked += 1
            if refused is None and tracker.state == expected:
                continue
            actual = encoder.encode(reading_from_truth(run.world))
            frame = Path(out) / f"{model_name}_{demo_name}_trial{trial}_step{k}.png"
            frame.parent.mkdir(parents=True, exist_ok=True)
            write_png(frame, run.world.render().rgb)
            perceived = label(tracker.state) if refused is None else f"nothing: the world refused it ({refused})"
            return checked, Mismatch(model_name, demo_name, trial, seed, k, action, label(expected),
                                     perceived, label(actual), str(frame))
    return checked, None
