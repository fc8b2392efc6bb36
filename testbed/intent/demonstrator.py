"""A seeded symbolic demonstrator: demonstration episodes with a human's imperfections.

It stands in for the simulator + perception until they produce episodes: it follows the
task's demonstrated plan (an action sequence from the start) and, at seeded rates, does what
a human does now and then (section 4.1): repeats an action that changes nothing (a second
spoonful at state 8), takes a detour and comes back (grasps the pot at state 3 and puts it
back), or goes another way and finishes differently (pours water into the empty cup). A
perception error can be injected too: each observed state is misread, at `misread_rate`,
as a uniformly drawn other state.

Imperfections at the same state are alternatives (at most one per arrival); each happens at
the first arrival at its state in a trial, with its rate counted over the trials that
arrive there. Sampling:
- "exact" (default): every imperfection happens in round(rate x arrivals) trials, the largest-
  remainder way (a seeded tie-break decides which), so the demonstration statistics are the
  documented ones whatever the seed;
- "bernoulli": each arrival draws its alternative independently (a seeded categorical draw).
Same seed, same episodes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from testbed.errors import BadInput, Problem
from testbed.intent.constants import N_DEMONSTRATIONS
from testbed.intent.episodes import Step
from testbed.intent.symbolic import SymbolicTask

SAMPLING = ("exact", "bernoulli")


@dataclass(frozen=True)
class Imperfection:
    """At the first arrival at `state`, in a fraction `rate` of the trials that get there, the
    human does `actions` (names) before going on with the plan; a sequence that ends with the
    task's stop action ends the trial."""

    name: str
    state: int
    actions: tuple[str, ...]
    rate: float


@dataclass(frozen=True)
class DemonstrationScript:
    """What the human demonstrates for one task: the plan and the imperfections."""

    task: SymbolicTask
    plan: tuple[str, ...]
    imperfections: tuple[Imperfection, ...] = ()

    def __post_init__(self) -> None:
        task = self.task
        problems: list[Problem] = []
        try:
            steps = task.run(self.plan)
        except KeyError as err:
            raise BadInput(f"script {task.name}", Problem("plan", "actions possible in turn from the start", str(err)))
        if not steps or steps[-1].action != task.stop:
            problems.append(Problem("plan", "a sequence that ends with the stop action", str(self.plan)))
        states = [st.state for st in steps]
        if len(set(states)) != len(states):
            problems.append(Problem("plan", "a plan that visits each state once", str(states)))
        on_plan = set(states)
        per_state: dict[int, float] = {}
        for i, imp in enumerate(self.imperfections):
            if not 0.0 <= imp.rate <= 1.0:
                problems.append(Problem(f"imperfections[{i}].rate", "a rate in [0, 1]", str(imp.rate)))
            per_state[imp.state] = per_state.get(imp.state, 0.0) + imp.rate
            try:
                detour = task.run(imp.actions, start=imp.state)
            except KeyError as err:
                problems.append(Problem(f"imperfections[{i}].actions", "actions possible in turn", str(err)))
                continue
            end = detour[-1].next_state if detour else imp.state
            if not (detour and detour[-1].action == task.stop) and end not in on_plan:
                problems.append(Problem(f"imperfections[{i}].actions", "a detour that ends on the plan or with stop",
                                        f"ends in state {task.states[end].number}"))
        for s, total in per_state.items():
            if total > 1.0 + 1e-12:
                problems.append(Problem(f"imperfections at state {task.states[s].number}",
                                        "rates of alternatives summing to at most 1", f"{total:g}"))
        if problems:
            raise BadInput(f"script {task.name}", problems)

    def plan_policy(self) -> dict[int, int]:
        """State index -> the plan's action there."""
        return {st.state: st.action for st in self.task.run(self.plan)}


class _Chooser:
    """Which alternative (None or an imperfection) an arrival at one state takes."""

    def __init__(self, options: list[Imperfection], sampling: str, rng: np.random.Generator):
        self.options = options
        rates = np.array([o.rate for o in options])
        self.rates = np.append(rates, max(0.0, 1.0 - rates.sum()))  # last: no imperfection
        self.sampling = sampling
        self.rng = rng
        self.applied = np.zeros(len(self.rates))
        self.arrivals = 0
        self.tiebreak = rng.permutation(len(self.rates)) * 1e-9

    def choose(self) -> Imperfection | None:
        self.arrivals += 1
        if self.sampling == "bernoulli":
            i = int(self.rng.choice(len(self.rates), p=self.rates / self.rates.sum()))
        else:  # largest remainder: the option furthest behind its quota
            deficit = self.arrivals * self.rates - self.applied + self.tiebreak
            i = int(np.argmax(deficit))
        self.applied[i] += 1
        return self.options[i] if i < len(self.options) else None


def demonstrate(script: DemonstrationScript, n_trials: int = N_DEMONSTRATIONS, seed: int = 0,
                sampling: str = "exact", misread_rate: float = 0.0) -> list[list[Step]]:
    """`n_trials` demonstration episodes of `script`, as perception would report them."""
    if sampling not in SAMPLING:
        raise BadInput("demonstrate", Problem("sampling", f"one of {', '.join(SAMPLING)}", sampling))
    if not 0.0 <= misread_rate <= 1.0:
        raise BadInput("demonstrate", Problem("misread_rate", "a rate in [0, 1]", str(misread_rate)))
    task = script.task
    choose_seed, misread_seed = np.random.SeedSequence(seed).spawn(2)
    choose_rng = np.random.default_rng(choose_seed)
    misread_rng = np.random.default_rng(misread_seed)
    by_state: dict[int, list[Imperfection]] = {}
    for imp in script.imperfections:
        by_state.setdefault(imp.state, []).append(imp)
    choosers = {s: _Chooser(opts, sampling, choose_rng) for s, opts in sorted(by_state.items())}
    plan = script.plan_policy()
    episodes = []
    for _ in range(n_trials):
        truth = _one_trial(task, plan, choosers)
        episodes.append(_misread(truth, task.n_states, misread_rate, misread_rng))
    return episodes


def _one_trial(task: SymbolicTask, plan: dict[int, int], choosers: dict[int, _Chooser]) -> list[Step]:
    steps: list[Step] = []
    s = task.start
    arrived: set[int] = set()
    for _ in range(10 * task.n_states + 100):
        if s not in arrived:
            arrived.add(s)
            chooser = choosers.get(s)
            imp = chooser.choose() if chooser else None
            if imp is not None:
                steps.extend(task.run(imp.actions, start=s))
                if steps[-1].action == task.stop:
                    return steps
                s = steps[-1].next_state
                if s not in arrived:
                    continue
        a = plan[s]
        s2 = task.step(s, a)
        steps.append(Step(s, a, s2))
        if a == task.stop:
            return steps
        s = s2
    raise RuntimeError(f"task {task.name}: a demonstration did not end")  # pragma: no cover


def _misread(steps: Sequence[Step], n_states: int, rate: float, rng: np.random.Generator) -> list[Step]:
    """Each observed state (a frame between two actions) misread at `rate` as another state."""
    if rate <= 0.0 or not steps:
        return list(steps)
    frames = [steps[0].state] + [st.next_state for st in steps]
    seen = []
    for s in frames:
        if rng.random() < rate and n_states > 1:
            other = int(rng.integers(n_states - 1))
            seen.append(other if other < s else other + 1)
        else:
            seen.append(s)
    return [Step(seen[t], st.action, seen[t + 1]) for t, st in enumerate(steps)]
