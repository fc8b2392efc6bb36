"""A task's intention model, compiled from the `model:` section of its task file.

A task is data (DESIGN.md): its file declares the state features, the start and the goal, the
actions' preconditions and effects (`when` / `then` on each action), optional state numbers
and names, and the demonstrations (plans, imperfections, learning settings). `compile_model`
turns that into what the rest of the intent layer runs on:

    features (features.py)  ->  reachable states, successor table (state_space.py)
                            ->  SymbolicTask (symbolic.py): MDP, default policy, wording
                            ->  one DemonstrationScript per demonstrated task (demonstrator.py)
                            ->  the StateEncoder and cues the tracker reads frames with

Every fault is collected and raised as one `BadInput` naming the file and each field: a value
no feature can take, a condition on a feature the model does not have, an action whose
precondition no reachable state meets, a goal the start cannot reach (with the states it
does reach), a plan step whose precondition fails (with the step), and so on. `models_of`
compiles every model a task declares (its own and its includes').
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from testbed.errors import BadInput, Problem
from testbed.intent.constants import (
    DEMONSTRATION_THRESHOLD,
    GAMMA,
    LAMBDA,
    N_DEMONSTRATIONS,
)
from testbed.intent.demonstrator import DemonstrationScript, Imperfection
from testbed.intent.encoders import Cue, StateEncoder
from testbed.intent.features import (
    AREAS,
    FREE,
    HAND,
    HOME,
    MAX_STACK,
    Feature,
    ordered_stacks,
)
from testbed.intent.mdp import Action, State
from testbed.intent.state_space import (
    MAX_STATES,
    CompiledAction,
    StateSpace,
    enumerate_states,
    reorder,
)
from testbed.intent.symbolic import SymbolicTask
from testbed.tasks.lines import locate
from testbed.tasks.motions import MOTIONS, motion
from testbed.tasks.spec import DeclaredModel, FeatureSpec, Task, TaskAction

#: The most states a message lists by name.
LISTED = 12


@dataclass(frozen=True)
class LearningSettings:
    """gamma and lambda of eq. 1-4, the demonstrated-action rule, the update gate, and how the
    demonstrator samples its trials (`demonstrator.demonstrate`)."""

    gamma: float = GAMMA
    l1_penalty: float = LAMBDA
    rule: str = "last"
    threshold: int = DEMONSTRATION_THRESHOLD
    trials: int = N_DEMONSTRATIONS
    sampling: str = "exact"
    seed: int = 0


@dataclass(frozen=True, eq=False)
class Demonstration:
    """One demonstrated task of a model: its goal (in `task`) and its script."""

    name: str
    description: str
    task: SymbolicTask
    script: DemonstrationScript


@dataclass(frozen=True, eq=False)
class TaskModel:
    """A compiled intention model: the states, the symbolic task, the demonstrations."""

    name: str
    task_name: str  # the task whose file declares it
    file: Path
    features: tuple[Feature, ...]
    space: StateSpace
    task: SymbolicTask  # with the model's goal
    demonstrations: Mapping[str, Demonstration]
    learn_from: str
    settings: LearningSettings
    cues: tuple[Cue, ...]
    keep: tuple[str, ...]  # props whose positions the cues and places need (besides the held one)
    preconditions: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)  # action -> its when:, as written
    files: tuple[Path, ...] = ()  # the task files it was compiled from: the declaring file and its includes
    populations: Mapping[str, tuple[Imperfection, ...]] = field(default_factory=dict)  # name -> its imperfections

    @property
    def folder(self) -> Path:
        """The task folder that declares the model (its demonstrations/ and scenarios/)."""
        return self.file.parent

    def demonstration(self, name: str | None = None) -> Demonstration:
        """A demonstrated task by name (default: the one the live model learns from)."""
        key = self.learn_from if name is None else name
        if key not in self.demonstrations:
            raise BadInput(f"model {self.name}", Problem("demonstration", f"one of {', '.join(self.demonstrations)}",
                                                         repr(name)))
        return self.demonstrations[key]

    def encoder(self, demonstration: str | None = None) -> StateEncoder:
        """The state encoder of one demonstrated task (its goal; the states are the model's)."""
        return StateEncoder(self.demonstration(demonstration).task, self.features, self.space.radix,
                            self._index, self.cues)

    @cached_property
    def _index(self) -> Mapping[int, int]:
        return MappingProxyType(self.space.index())

    def population(self, name: str) -> tuple[Imperfection, ...]:
        """A declared human population's imperfections (BadInput naming the ones there are)."""
        if name not in self.populations:
            raise BadInput(f"model {self.name}", Problem("population", f"one of the model's populations "
                           f"({', '.join(self.populations) or 'none declared: see populations:'})", repr(name)))
        return self.populations[name]

    def refusal(self, state: int, action: str) -> Problem | None:
        """Why the model does not allow `action` in `state` (None where it does): the
        conditions of the action's `when:` that the state does not meet, as the file wrote them."""
        a = self.task.action_index(action)
        if self.task.successor[state, a] >= 0:
            return None
        codes = self.space.codes[state]
        by_name = {f.name: i for i, f in enumerate(self.features)}
        failed = []
        for key, condition in self.preconditions.get(action, {}).items():
            f = by_name[key]
            if not self.features[f].condition(condition, key, lambda problem: None)[codes[f]]:
                failed.append(f"{key}: {_written(condition)}")
        st = self.task.states[state]
        return Problem("when", f"{'; '.join(failed) or 'its precondition'} (what model {self.name}'s when: asks "
                       f"of {action!r})", f"state {st.number} ({st.name})")

    def values(self, state: int) -> dict[str, Any]:
        """A state's feature values by name (stacks as tuples of props)."""
        return {f.name: f.values[c] for f, c in zip(self.features, self.space.codes[state].tolist())}

    def data_path(self, demonstration: str | None = None) -> Path:
        """Where a demonstration's recorded trials are kept."""
        return self.folder / "demonstrations" / f"{self.demonstration(demonstration).name}.jsonl.gz"


def _written(condition: Any) -> str:
    """A condition as the task file writes it (`{top: cube_red}`, `[empty, powder]`)."""
    if isinstance(condition, dict):
        return "{" + ", ".join(f"{k}: {_written(v)}" for k, v in condition.items()) + "}"
    if isinstance(condition, list | tuple):
        return "[" + ", ".join(_written(v) for v in condition) + "]"
    return str(condition)


# --------------------------------------------------------------------------- compiling


def models_of(task: Task) -> tuple[TaskModel, ...]:
    """Every intention model the task declares (its own and its includes'), compiled."""
    return tuple(compile_model(task, declared) for declared in task.models)


def model_of(task: Task, name: str | None = None) -> TaskModel:
    """One model of a task by name (default: its only or first one)."""
    models = models_of(task)
    if not models:
        raise BadInput(task.path, Problem("model", "an intention model (a model: section)", "none"))
    if name is None:
        return models[0]
    for m in models:
        if m.name == name:
            return m
    raise BadInput(task.path, Problem("model", f"one of {', '.join(m.name for m in models)}", repr(name)))


def compile_model(task: Task, declared: DeclaredModel) -> TaskModel:
    """Compile one declared model; BadInput(file, every problem) if anything is wrong."""
    problems: list[Problem] = []
    report = problems.append
    spec = declared.spec
    features = tuple(f for f in (_feature(name, fs, task, f"model.features.{name}", report)
                                 for name, fs in spec.features.items()) if f is not None)
    if not spec.features:
        report(Problem("model.features", "at least one state feature"))
    by_name = {f.name: i for i, f in enumerate(features)}
    actions = list(declared.actions)
    if not actions:
        report(Problem("actions", "the model's actions (this file declares none)"))
    stops = [a for a in actions if motion(a.motion).ends_trial]
    if len(stops) != 1:
        ending = ", ".join(e.name for e in MOTIONS.values() if e.ends_trial)
        report(Problem("actions", f"exactly one action with motion {ending} (it ends a trial)",
                       f"{len(stops)}: {', '.join(a.name for a in stops) or 'none'}"))
    compiled = [_compile_action(a, features, by_name, report) for a in actions]
    _check_cues(actions, task, report)
    start = _start(spec.start, features, by_name, task, report)
    goal = _masks(spec.goal, features, by_name, "model.goal", report)
    if problems or not features:
        raise BadInput(declared.file, locate(declared.file, _unique(problems)))

    space = enumerate_states([f.size for f in features], start, compiled)
    if space.truncated:
        report(Problem("model", f"at most {MAX_STATES} reachable states", "more (the search stopped there)"))
    space, numbers, names, start_index = _numbered(space, spec, features, by_name, report)
    names_of = _state_labeller(names, numbers)
    for a, s in space.undefined[:LISTED]:
        report(Problem(f"{_label(actions[a])}.then", "an effect defined wherever the precondition holds",
                       f"none in state {names_of(s)}"))
    for a, action in enumerate(actions):
        if not (space.successor[:, a] >= 0).any():
            report(Problem(f"{_label(action)}.when", "a precondition that some reachable state meets",
                           f"none of the {space.n_states} reachable states does"))
    dead = np.nonzero((space.successor < 0).all(axis=1))[0]
    for s in dead[:LISTED]:
        report(Problem("model", "a possible action in every reachable state", f"none in state {names_of(s)}"))
    goal_states = _goal(space, goal, "model.goal", names_of, report)
    moves = (space.successor >= 0) & (space.successor != np.arange(space.n_states)[:, None])
    excused = set(goal_states.tolist()) | set(dead.tolist())
    stuck = [s for s in np.nonzero(~moves.any(axis=1))[0].tolist() if s not in excused]
    for s in stuck[:LISTED]:
        report(Problem("model", "a way on from every state but the goal (an action to another state)",
                       f"none from state {names_of(s)}"))
    if dead.size:  # no MDP to check the demonstrations against
        raise BadInput(declared.file, locate(declared.file, _unique(problems)))
    stop = actions.index(stops[0])
    symbolic = SymbolicTask(
        name=declared.name, states=tuple(State(n, name) for n, name in zip(numbers, names)),
        actions=tuple(Action(a.name) for a in actions), successor=space.successor, start=start_index,
        goal=frozenset(goal_states.tolist() or [start_index]), stop=stop,  # the start stands in for a bad goal
        wording={a.name: a.says or a.name for a in actions}, description=spec.description)
    demonstrations = _demonstrations(spec, symbolic, frozenset(goal_states.tolist()), space, features, by_name,
                                     names_of, problems)
    learn_from = spec.learn_from or (spec.demonstrations[0].name if spec.demonstrations else "")
    if not spec.demonstrations:
        report(Problem("model.demonstrations", "at least one demonstrated task"))
    elif learn_from not in {d.name for d in spec.demonstrations}:
        report(Problem("model.learn_from", f"a demonstration of the model "
                       f"({', '.join(d.name for d in spec.demonstrations)})", repr(learn_from)))
    populations = _populations(spec, demonstrations, learn_from, symbolic, space, features, by_name, names_of,
                               problems)
    _check_self_loop_cues(actions, symbolic, report)
    if problems:
        raise BadInput(declared.file, locate(declared.file, _unique(problems)))
    learning = spec.learning
    settings = LearningSettings(
        gamma=learning.gamma if learning.gamma is not None else GAMMA,
        l1_penalty=learning.l1_penalty if learning.l1_penalty is not None else LAMBDA,
        rule=learning.rule,
        threshold=learning.threshold if learning.threshold is not None else DEMONSTRATION_THRESHOLD,
        trials=learning.trials if learning.trials is not None else N_DEMONSTRATIONS,
        sampling=learning.sampling, seed=learning.seed)
    cues = tuple(Cue(a.name, a.cue.prop or a.target, a.cue.near, a.cue.radius, a.cue.rise)
                 for a in actions if a.cue is not None)
    keep = sorted({c.near for c in cues} | {f.of for f in features if f.kind == "area" and f.places})
    return TaskModel(declared.name, declared.task_name, Path(declared.file), features, space, symbolic,
                     MappingProxyType(demonstrations), learn_from, settings, cues, tuple(keep),
                     MappingProxyType({a.name: MappingProxyType(dict(a.when)) for a in actions}),
                     tuple(Path(f) for f in declared.files or (declared.file,)), MappingProxyType(populations))


# --------------------------------------------------------------------------- features


def _feature(name: str, fs: FeatureSpec, task: Task, where: str, report) -> Feature | None:
    props = {p.name: p for p in task.props}
    if fs.kind == "stack":
        members, words = _members(fs.of, where, props, report)
        if fs.values is not None:
            report(Problem(f"{where}.values", "nothing: a stack's values are the orders of its props",
                           repr(fs.values)))
        if fs.at is not None and fs.at not in task.places:
            report(Problem(f"{where}.at", f"a place of the task ({', '.join(task.places) or 'none'})", repr(fs.at)))
        if not members:
            return None
        if len(members) > MAX_STACK:
            report(Problem(f"{where}.of", f"at most {MAX_STACK} props in one stack", str(len(members))))
            return None
        return Feature(name, "stack", ordered_stacks(members), members=members, words=words, at=fs.at)
    if fs.at is not None:
        report(Problem(f"{where}.at", "nothing: only a stack stands at a place", repr(fs.at)))
    if fs.kind == "holds":
        if fs.of is not None:
            report(Problem(f"{where}.of", "nothing: the hand is the working hand", repr(fs.of)))
        values = list(fs.values or [])
        for k, v in enumerate(values):
            if v != FREE and v not in props:
                report(Problem(f"{where}.values[{k}]", f"free or a prop of the task ({', '.join(props)})", repr(v)))
        if not isinstance(fs.values, list) or not values:
            report(Problem(f"{where}.values", "a list of the props the hand may hold", repr(fs.values)))
            return None
        return Feature(name, "holds", tuple(dict.fromkeys([FREE, *values])))
    of = fs.of if fs.of is not None else name
    if not isinstance(of, str) or of not in props:
        report(Problem(f"{where}.of", f"a prop of the task ({', '.join(props)})", repr(of)))
        return None
    if fs.kind == "content":
        if props[of].content is None:
            report(Problem(f"{where}.of", "a container (a prop with a content)", repr(of)))
        reads: dict[str, str] = {}
        if isinstance(fs.values, dict):
            groups = fs.values
        elif isinstance(fs.values, list):
            groups = {v: [v] for v in fs.values}
        else:
            report(Problem(f"{where}.values", "the contents, or a mapping of a value to the contents it stands for",
                           repr(fs.values)))
            return None
        for value, contents in groups.items():
            for k, c in enumerate(contents):
                if c not in task.substances.contents:
                    report(Problem(f"{where}.values.{value}[{k}]" if isinstance(fs.values, dict) else f"{where}.values",
                                   f"a content perception can read (empty or a substance the task declares: "
                                   f"{', '.join(task.substances.contents)})", repr(c)))
                elif c in reads:
                    report(Problem(f"{where}.values.{value}", "contents in one value only",
                                   f"{c!r} is also in {reads[c]!r}"))
                else:
                    reads[c] = value
        return Feature(name, "content", tuple(groups), of=of, reads=MappingProxyType(reads))
    # area
    if not isinstance(fs.values, list) or not fs.values:
        report(Problem(f"{where}.values", f"a list of areas ({', '.join((*AREAS, HAND, HOME))} or a place)",
                       repr(fs.values)))
        return None
    places: dict[str, tuple[float, float]] = {}
    for k, v in enumerate(fs.values):
        if v in (*AREAS, HAND):
            continue
        if v == HOME:
            places[v] = tuple(props[of].position)
        elif v in task.places:
            places[v] = tuple(task.places[v])
        else:
            report(Problem(f"{where}.values[{k}]", f"an area perception can read ({', '.join((*AREAS, HAND, HOME))}"
                           f" or a place: {', '.join(task.places) or 'none defined'})", repr(v)))
    return Feature(name, "area", tuple(dict.fromkeys(fs.values)), of=of, places=MappingProxyType(places),
                   radius=fs.radius)


def _members(of, where: str, props, report) -> tuple[tuple[str, ...], dict[str, str]]:
    if isinstance(of, dict):
        pairs = [(prop, word) for word, prop in of.items()]
    elif isinstance(of, list):
        pairs = [(prop, prop) for prop in of]
    else:
        report(Problem(f"{where}.of", "the stackable props, as a list or a mapping of word to prop", repr(of)))
        return (), {}
    members, words = [], {}
    for prop, word in pairs:
        if prop not in props:
            report(Problem(f"{where}.of", f"a prop of the task ({', '.join(props)})", repr(prop)))
        elif not props[prop].stackable:
            report(Problem(f"{where}.of", "a stackable prop (stackable: true)", repr(prop)))
        elif prop in words:
            report(Problem(f"{where}.of", "each prop once", repr(prop)))
        else:
            members.append(prop)
            words[prop] = word
    return tuple(members), words


# --------------------------------------------------------------------------- conditions


def _label(action: TaskAction) -> str:
    """The action's entry in the file, and the concrete action if it was templated."""
    return f"{action.where} as {action.name!r}" if action.word is not None else action.where


def _masks(conditions: dict, features, by_name, where: str, report) -> list[np.ndarray | None]:
    """One allowed-values mask per feature (None where the conditions say nothing)."""
    masks: list[np.ndarray | None] = [None] * len(features)
    for key, condition in conditions.items():
        if key not in by_name:
            report(Problem(f"{where}.{key}", f"a feature of the model ({', '.join(by_name) or 'none'})", repr(key)))
            continue
        f = by_name[key]
        masks[f] = features[f].condition(condition, f"{where}.{key}", report)
    return masks


def _compile_action(action: TaskAction, features, by_name, report) -> CompiledAction:
    label = _label(action)
    masks = _masks(action.when, features, by_name, f"{label}.when", report)
    allowed = tuple(np.ones(f.size, bool) if m is None else m for f, m in zip(features, masks))
    effect = [np.arange(f.size) for f in features]
    for key, value in action.then.items():
        if key not in by_name:
            report(Problem(f"{label}.then.{key}", f"a feature of the model ({', '.join(by_name)})", repr(key)))
            continue
        f = by_name[key]
        effect[f] = features[f].effect(value, f"{label}.then.{key}", report)
    if motion(action.motion).ends_trial and action.then:
        report(Problem(f"{label}.then", f"no effect: {action.motion} ends the trial where it is", repr(action.then)))
    return CompiledAction(action.name, allowed, tuple(effect))


def _start(given: dict, features, by_name, task: Task, report) -> list[int]:
    """The start's value codes: what the file says, else what the scene has."""
    for key in given:
        if key not in by_name:
            report(Problem(f"model.start.{key}", f"a feature of the model ({', '.join(by_name)})", repr(key)))
    codes = []
    for f in features:
        where = f"model.start.{f.name}"
        if f.name in given:
            value = given[f.name]
            value = tuple(value) if f.kind == "stack" and isinstance(value, list) else value
            if value == "empty" and f.kind == "stack":
                value = ()
            code = f.code(value) if isinstance(value, str | tuple) else None
            if code is None:
                report(Problem(where, f"one value of feature {f.name}", repr(given[f.name])))
                code = 0
            codes.append(code)
            continue
        value, how = _scene_start(f, task)
        code = f.code(value)
        if code is None:
            report(Problem(where, f"a start value (the scene has {how}, which is no value of feature {f.name})",
                           "none given"))
            code = 0
        codes.append(code)
    return codes


def _scene_start(f: Feature, task: Task) -> tuple[Any, str]:
    if f.kind == "holds":
        return FREE, "a free hand"
    if f.kind == "stack":
        return (), "no stack"
    prop = task.prop(f.of)
    if f.kind == "content":
        return f.reads.get(prop.content or ""), f"{f.of} {prop.content}"
    x, y = prop.position
    for value, (px, py) in f.places.items():
        if np.hypot(x - px, y - py) <= f.radius:
            return value, f"{f.of} at {value}"
    area = "inside" if task.areas.inside.contains(x, y) else "outside"
    return area, f"{f.of} {area}"


# --------------------------------------------------------------------------- states


def _numbered(space: StateSpace, spec, features, by_name, report) -> tuple[StateSpace, list[int], list[str], int]:
    """The explicitly numbered states first, in number order; the rest after, breadth first."""
    numbers = np.zeros(space.n_states, dtype=np.int64)
    names: dict[int, str] = {}
    used: dict[int, str] = {}
    for k, st in enumerate(spec.states):
        where = f"model.states[{k}]"
        masks = _masks(st.when, features, by_name, f"{where}.when", report)
        match = space.matching(masks)
        if len(match) != 1:
            report(Problem(f"{where}.when", "features that pick out one reachable state",
                           f"{len(match)} states match"))
            continue
        s = int(match[0])
        if st.number in used:
            report(Problem(f"{where}.number", "a number no other state has", f"{st.number}, also {used[st.number]}"))
        elif numbers[s]:
            report(Problem(f"{where}.when", "a state not numbered already", f"also number {numbers[s]}"))
        else:
            numbers[s] = st.number
            used[st.number] = where
            if st.name:
                names[s] = st.name
    rest = np.nonzero(numbers == 0)[0]
    numbers[rest] = numbers.max(initial=0) + 1 + np.arange(len(rest))
    order = np.argsort(numbers, kind="stable")
    space = reorder(space, order)
    out_names = [names.get(int(old)) or _state_name(features, space.codes[i]) for i, old in enumerate(order)]
    start = int(np.nonzero(order == 0)[0][0])  # the search began at the start
    return space, numbers[order].tolist(), out_names, start


def _state_name(features, codes) -> str:
    """A state's name from its features ("plate at setting, cup in hand"); a prop's area `hand`
    is left to the hand feature, which says it already."""
    hand_feature = any(f.kind == "holds" for f in features)
    parts = [f.describe(int(c), len(features) == 1) for f, c in zip(features, codes)
             if not (hand_feature and f.kind == "area" and f.values[c] == HAND)]
    return ", ".join(parts)


def _state_labeller(names: list[str], numbers: list[int]):
    return lambda s: f"{numbers[s]} ({names[s]})"


def _goal(space: StateSpace, masks, where: str, names_of, report) -> np.ndarray:
    goal = space.matching(masks)
    if not goal.size:
        listed = ", ".join(names_of(s) for s in range(min(space.n_states, LISTED)))
        more = f" and {space.n_states - LISTED} more" if space.n_states > LISTED else ""
        report(Problem(where, "a goal that the start can reach",
                       f"no reachable state meets it; the start reaches {space.n_states}: {listed}{more}"))
    return goal


def _state_ref(ref, task: SymbolicTask, space, features, by_name, where: str, report) -> int | None:
    """A state named by its number, its name or its features."""
    if isinstance(ref, bool):
        ref = None
    if isinstance(ref, int):
        found = [i for i, st in enumerate(task.states) if st.number == ref]
    elif isinstance(ref, str):
        found = [i for i, st in enumerate(task.states) if st.name == ref]
    elif isinstance(ref, dict):
        found = space.matching(_masks(ref, features, by_name, where, report)).tolist()
    else:
        found = []
    if len(found) != 1:
        report(Problem(where, "one reachable state (its number, its name, or features that pick it out)",
                       f"{ref!r} ({len(found)} states)"))
        return None
    return int(found[0])


# --------------------------------------------------------------------------- demonstrations


def _demonstrations(spec, task: SymbolicTask, model_goal: frozenset[int], space, features, by_name, names_of,
                    problems: list[Problem]) -> dict[str, Demonstration]:
    """Each demonstrated task, its plan and imperfections checked step by step."""
    out: dict[str, Demonstration] = {}
    report = problems.append
    names = {a.name: i for i, a in enumerate(task.actions)}
    for i, demo in enumerate(spec.demonstrations):
        where = f"model.demonstrations[{i}] ({demo.name})"
        if demo.name in out:
            report(Problem(f"{where}.name", "a name no other demonstration has", repr(demo.name)))
            continue
        n_before = len(problems)
        goal = model_goal if demo.goal is None else frozenset(
            _goal(space, _masks(demo.goal, features, by_name, f"{where}.goal", report), f"{where}.goal",
                  names_of, report).tolist())
        states = _walk(demo.plan, task, names, task.start, f"{where}.plan", names_of, report)
        if states is not None:
            if not demo.plan or demo.plan[-1] not in names or names[demo.plan[-1]] != task.stop:
                report(Problem(f"{where}.plan", f"a plan that ends with {task.actions[task.stop].name}",
                               repr(demo.plan[-1] if demo.plan else "an empty plan")))
            elif goal and states[-1] not in goal:
                report(Problem(f"{where}.plan", "a plan that ends in the goal",
                               f"it ends in state {names_of(states[-1])}"))
            visited = states[:-1]
            if len(set(visited)) != len(visited):
                twice = next(s for s in visited if visited.count(s) > 1)
                report(Problem(f"{where}.plan", "a plan that visits each state once (repetitions are imperfections)",
                               f"state {names_of(twice)} twice"))
        imperfections = _imperfections(demo.imperfections, where, states, task, space, features, by_name, names,
                                       names_of, report)
        if len(problems) > n_before or states is None or not goal:
            continue
        demo_task = task.with_goal(goal, name=f"{task.name} {demo.name}", description=demo.description)
        script = DemonstrationScript(demo_task, tuple(demo.plan), imperfections)
        out[demo.name] = Demonstration(demo.name, demo.description, demo_task, script)
    return out


def _imperfections(specs, where: str, states: list[int] | None, task: SymbolicTask, space, features, by_name,
                   names: dict[str, int], names_of, report) -> tuple[Imperfection, ...]:
    """A plan's imperfections, each checked: its state, its detour step by step (ending on the
    plan, whose `states` are given, or with stop), reached by the plan or a detour, the rates
    at one state summing to at most 1."""
    found = []
    reached = set(states or [])
    for k, imp in enumerate(specs):
        iw = f"{where}.imperfections[{k}] ({imp.name})"
        s = _state_ref(imp.at, task, space, features, by_name, f"{iw}.at", report)
        if s is None:
            continue
        detour = _walk(imp.do, task, names, s, f"{iw}.do", names_of, report)
        if detour is None:
            continue
        ends_with_stop = bool(imp.do) and names.get(imp.do[-1]) == task.stop
        if not ends_with_stop and states is not None and detour[-1] not in states:
            report(Problem(f"{iw}.do", "a detour that ends on the plan or with stop",
                           f"it ends in state {names_of(detour[-1])}"))
        reached |= set(detour)
        found.append((imp, s))
    for imp, s in found:
        if s not in reached:
            report(Problem(f"{where}.imperfections ({imp.name}).at", "a state the plan or a detour reaches",
                           f"state {names_of(s)}"))
    totals: dict[int, float] = {}
    for imp, s in found:
        totals[s] = totals.get(s, 0.0) + imp.rate
    for s, total in totals.items():
        if total > 1.0 + 1e-12:
            report(Problem(f"{where}.imperfections", "rates at one state summing to at most 1",
                           f"{total:g} at state {names_of(s)}"))
    return tuple(Imperfection(imp.name, s, tuple(imp.do), imp.rate) for imp, s in found)


def _populations(spec, demonstrations: Mapping[str, Demonstration], learn_from: str, task: SymbolicTask, space,
                 features, by_name, names_of, problems: list[Problem]) -> dict[str, tuple[Imperfection, ...]]:
    """Each declared human population: its imperfections, checked against the plan of the
    demonstration the scene learns from (they replace that demonstration's)."""
    out: dict[str, tuple[Imperfection, ...]] = {}
    demo = demonstrations.get(learn_from)
    if demo is None:
        return out
    names = {a.name: i for i, a in enumerate(task.actions)}
    states = [st.state for st in task.run(demo.script.plan)] + [task.run(demo.script.plan)[-1].next_state]
    for i, population in enumerate(spec.populations):
        where = f"model.populations[{i}] ({population.name})"
        if population.name in out:
            problems.append(Problem(f"{where}.name", "a name no other population has", repr(population.name)))
            continue
        out[population.name] = _imperfections(population.imperfections, where, states, task, space, features,
                                              by_name, names, names_of, problems.append)
    return out


def _walk(plan: list[str], task: SymbolicTask, names: dict[str, int], start: int, where: str, names_of,
          report) -> list[int] | None:
    """The states a sequence of actions passes through (None, with the step reported, if one fails)."""
    s, states = start, [start]
    for k, name in enumerate(plan):
        if name not in names:
            report(Problem(f"{where}[{k}]", f"an action of the model ({', '.join(names)})", repr(name)))
            return None
        s2 = int(task.successor[s, names[name]])
        if s2 < 0:
            report(Problem(f"{where}[{k}] ({name})", f"an action possible in state {names_of(s)}, where the "
                           "sequence has got to", "its precondition does not hold there"))
            return None
        s = s2
        states.append(s)
    return states


# --------------------------------------------------------------------------- cues


def _check_cues(actions, task: Task, report) -> None:
    props = set(task.prop_names)
    for a in actions:
        if a.cue is None:
            continue
        prop = a.cue.prop or a.target
        if prop not in props:
            report(Problem(f"{_label(a)}.cue.prop", f"a prop of the task ({', '.join(sorted(props))})", repr(prop)))
        if a.cue.near not in props:
            report(Problem(f"{_label(a)}.cue.near", f"a prop of the task ({', '.join(sorted(props))})",
                           repr(a.cue.near)))


def _check_self_loop_cues(actions, task: SymbolicTask, report) -> None:
    loops = (task.successor == np.arange(task.n_states)[:, None])
    for a, action in enumerate(actions):
        if action.cue is not None and not loops[:, a].any():
            report(Problem(f"{_label(action)}.cue", "a cue only on an action that leaves some state unchanged",
                           "it changes every state it applies to"))


def _unique(problems: list[Problem]) -> list[Problem]:
    return list(dict.fromkeys(problems))
