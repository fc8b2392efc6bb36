"""Bear scenarios: the HBKN paper's experiments as scripts for the real scene.

`tasks/bear_play/scenarios/<name>.yaml`:

    task: bear_play                    # the task whose scene it plays in (its props are the objects)
    name: experiment2_ball             # optional, defaults to the file's stem
    description: Experiment 2, case 1 (Fig. 9 c-e): the human throws, the bear throws the ball.
    participant: demo                  # whose HBKNs the bear loads and saves
    seed: 3                            # every trial's world is built with seed + its index
    learned:                           # optional: HBKNs the bear learned before this scenario,
      ball: "Po, Pos(Tch), Neg(Pu), Neg(Gr), WB, Th, HI(Th)"   # as the actions that taught them
      toy_car: "WO, Pos(Pu), Neg(Gr), HI(Pu)"                  # (replayed on the initial HBKN)
    trials:                            # one after another; the bear keeps what it learned
      - objects: [ball, toy_car]       # what is on the table in front of the bear
        steps: ["Th ball"]             # the human's behaviours ("Th ball", or "Th" with one
                                       # object) and feedback ("Pos(Tch)", "Neg(Pu)", "HI(Th)")
        expect:                        # checked by `testbed hbkn scenario` (all optional)
          recognised: [Th]             # the behaviours the bear's DTW recognised, in order
          object: ball                 # the object the bear inferred (HIO)
          intention: Th                # the behaviour it inferred and finally performed
          confirmed: false             # whether HI(...) confirmed it
          bear: [ask, Th]              # behaviours the bear performed, in this order (others may
                                       # come between them)

Validated on load like a task file: every problem (an unknown behaviour or object, a malformed
action, an object not in the trial) is reported at once, naming the file, the field and its
line. A scenario folder tells a bear scenario from an intention scenario by its `trials:`
(`testbed.tasks.scenario.scenario_kind`); `task:` is resolved as an intention scenario's is
(`task_of`: the task folder the file lies in first). The schema sits in the HBKN layer, above
the task files, because a step is one of HBKN's human actions (`hbkn.actions`).
"""

from __future__ import annotations

from dataclasses import dataclass as plain_dataclass
from pathlib import Path

import yaml
from pydantic import ConfigDict, Field, TypeAdapter, ValidationError
from pydantic.dataclasses import dataclass

from testbed.errors import BadInput, Problem
from testbed.hbkn.actions import ActionKind, HumanAction, parse_action, parse_sequence
from testbed.hbkn.constants import BEHAVIOURS
from testbed.hbkn.store import check_name
from testbed.tasks.lines import locate
from testbed.tasks.problems import problem_of
from testbed.tasks.scenario import task_of
from testbed.tasks.spec import Task

_STRICT = ConfigDict(extra="forbid", frozen=True)


@dataclass(config=_STRICT)
class ExpectFile:
    recognised: list[str] | None = None
    object: str | None = None
    intention: str | None = None
    confirmed: bool | None = None
    bear: list[str] | None = None


@dataclass(config=_STRICT)
class TrialFile:
    objects: list[str]
    steps: list[str] = Field(default_factory=list)
    expect: ExpectFile = Field(default_factory=ExpectFile)
    name: str = ""


@dataclass(config=_STRICT)
class BearScenarioFile:
    task: str
    trials: list[TrialFile]
    participant: str = "default"
    seed: int = 0
    name: str = ""
    description: str = ""
    learned: dict[str, str] = Field(default_factory=dict)


@plain_dataclass(frozen=True)
class HumanStep:
    """One step of the human: a behaviour performed on an object, or feedback to the bear."""

    action: HumanAction
    target: str | None = None  # the object a behaviour is performed on

    @property
    def is_behaviour(self) -> bool:
        return self.action.kind is ActionKind.BEHAVIOUR

    @property
    def scene_action(self) -> str:
        """The task action the simulated human performs ("Pu toy_car")."""
        return f"{self.action.behaviour} {self.target}"

    def __str__(self) -> str:
        return self.scene_action if self.is_behaviour else str(self.action)


@plain_dataclass(frozen=True)
class Expectation:
    recognised: tuple[str, ...] | None = None
    object: str | None = None
    intention: str | None = None
    confirmed: bool | None = None
    bear: tuple[str, ...] | None = None


@plain_dataclass(frozen=True)
class Trial:
    name: str
    objects: tuple[str, ...]
    steps: tuple[HumanStep, ...]
    expect: Expectation


@plain_dataclass(frozen=True)
class BearScenario:
    path: str
    name: str
    description: str
    participant: str
    seed: int
    learned: dict[str, tuple[HumanAction, ...]]
    trials: tuple[Trial, ...]
    task: Task


def _read(file: Path) -> dict:
    try:
        data = yaml.safe_load(file.read_text())
    except OSError as err:
        raise BadInput(file, Problem("", "a readable bear scenario file", err.strerror or str(err))) from None
    except yaml.YAMLError as err:
        raise BadInput(file, Problem("", "valid YAML", str(getattr(err, "problem", err)))) from None
    if not isinstance(data, dict):
        raise BadInput(file, Problem("", "a mapping with task, participant, seed and trials", type(data).__name__))
    return data


def _step(text: str, objects: tuple[str, ...], where: str, problems: list[Problem]) -> HumanStep | None:
    if not isinstance(text, str) or not text.strip():
        problems.append(Problem(where, "a behaviour ('Pu ball', or 'Pu' with one object) or feedback ('Pos(Tch)')",
                                repr(text)))
        return None
    words = text.split()
    target = None
    if len(words) == 2 and "(" not in text:
        text, target = words
    elif len(words) > 2:
        problems.append(Problem(where, "one behaviour and at most one object ('Pu ball')", repr(" ".join(words))))
        return None
    try:
        action = parse_action(text, where=where)
    except BadInput as err:
        problems.extend(Problem(where, p.expected, p.got) for p in err.problems)
        return None
    if action.kind is not ActionKind.BEHAVIOUR:
        if target is not None:
            problems.append(Problem(where, "feedback without an object (Pos(B), Neg(B), HI(B))", repr(" ".join(words))))
            return None
        return HumanStep(action)
    if target is None:
        if len(objects) != 1:
            problems.append(Problem(where, f"the object the behaviour is performed on ('{action.behaviour} "
                                           f"{objects[0] if objects else 'ball'}'): the trial has {len(objects)} objects",
                                    repr(" ".join(words))))
            return None
        target = objects[0]
    if target not in objects:
        problems.append(Problem(where, f"an object of this trial ({', '.join(objects)})", repr(target)))
        return None
    return HumanStep(action, target)


def load_bear_scenario(path: str | Path) -> BearScenario:
    """Read and validate a bear scenario; BadInput naming the file and every field at fault."""
    file = Path(path)
    data = _read(file)
    try:
        spec = TypeAdapter(BearScenarioFile).validate_python(data)
    except ValidationError as err:
        raise BadInput(file, locate(file, [problem_of(e) for e in err.errors()])) from None
    task = task_of(file, spec.task)
    props = task.prop_names
    problems: list[Problem] = []
    try:
        check_name("participant", spec.participant)
    except BadInput as err:
        problems.append(Problem("participant", err.problems[0].expected, err.problems[0].got))
    learned: dict[str, tuple[HumanAction, ...]] = {}
    for name, sequence in spec.learned.items():
        if name not in props:
            problems.append(Problem(f"learned.{name}", f"an object of the scene ({', '.join(props)})", repr(name)))
            continue
        try:
            learned[name] = parse_sequence(sequence, source=f"learned.{name}")
        except BadInput as err:
            problems.extend(Problem(f"learned.{name}{p.field}", p.expected, p.got) for p in err.problems)
    if not spec.trials:
        problems.append(Problem("trials", "at least one trial"))
    trials: list[Trial] = []
    for k, t in enumerate(spec.trials):
        where = f"trials[{k}]"
        objects = tuple(t.objects)
        bad = [o for o in objects if o not in props]
        if not objects:
            problems.append(Problem(f"{where}.objects", f"at least one object of the scene ({', '.join(props)})"))
        for o in bad:
            problems.append(Problem(f"{where}.objects", f"objects of the scene ({', '.join(props)})", repr(o)))
        if len(set(objects)) != len(objects):
            problems.append(Problem(f"{where}.objects", "each object once", repr(list(objects))))
        steps = []
        for i, text in enumerate(t.steps):
            step = _step(text, objects, f"{where}.steps[{i}]", problems)
            if step is not None:
                steps.append(step)
        e = t.expect
        for i, b in enumerate(e.recognised or []):
            if b not in BEHAVIOURS:
                problems.append(Problem(f"{where}.expect.recognised[{i}]", f"a behaviour ({', '.join(BEHAVIOURS)})", repr(b)))
        if e.intention is not None and e.intention not in BEHAVIOURS:
            problems.append(Problem(f"{where}.expect.intention", f"a behaviour ({', '.join(BEHAVIOURS)})", repr(e.intention)))
        if e.object is not None and e.object not in objects:
            problems.append(Problem(f"{where}.expect.object", f"an object of this trial ({', '.join(objects)})", repr(e.object)))
        allowed = BEHAVIOURS + ("ask",)
        for i, b in enumerate(e.bear or []):
            if b not in allowed:
                problems.append(Problem(f"{where}.expect.bear[{i}]", f"a bear behaviour ({', '.join(allowed)})", repr(b)))
        expect = Expectation(tuple(e.recognised) if e.recognised is not None else None, e.object, e.intention,
                             e.confirmed, tuple(e.bear) if e.bear is not None else None)
        trials.append(Trial(t.name or f"trial {k + 1}", objects, tuple(steps), expect))
    if problems:
        raise BadInput(file, locate(file, problems))
    return BearScenario(str(file), spec.name or file.stem, spec.description, spec.participant, spec.seed,
                        learned, tuple(trials), task)
