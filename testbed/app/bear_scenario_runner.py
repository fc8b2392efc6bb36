"""Bear scenarios in the scene, headless: the HBKN paper's experiments, checked trial by trial.

`run_bear_scenario` plays a bear scenario (testbed/hbkn/bear_scenario.py): one world per
trial, the simulated human showing the trial's behaviours and giving its feedback, the bear
(`BearAgent`: tracker, attention, DTW, HBKN, acting) reading and answering at the app's rate.
The human's side of it lives here: resting between behaviours so that the pauses cut them,
waiting for the bear's trials before answering them, handing back an object the bear asked
for, setting a toy back in front of the bear first. What the bear inferred is compared with
the trial's `expect`. Ground truth is read only for scoring (how far the toys moved) and for
what a person would see (a toy fallen off the table is not handed back).
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from testbed.app.bear_agent import BearAgent
from testbed.errors import BadInput
from testbed.hbkn.actions import ActionKind
from testbed.hbkn.bear_view import status_text
from testbed.hbkn.network import HBKN
from testbed.hbkn.reading import LearningSession
from testbed.hbkn.store import HBKNStore
from testbed.sim.world import World

PHYSICS_PER_TICK = 8  # physics steps between agent ticks: the app's 30 Hz at real time
REST_BETWEEN = 2.0  # s the human rests between two behaviours (segmentation needs a pause)
WAIT_LIMIT = 40.0  # s of simulated time any one wait may take
ASK_WAIT = 6.0  # s the human waits for the bear to ask before going on
RESET_DISTANCE = 0.04  # m from its spot: the human sets a toy back before showing a behaviour on it


@dataclass
class TrialResult:
    name: str
    objects: tuple[str, ...]
    steps: list[str]
    recognised: list[dict]
    bear: list[dict]
    object: str | None
    intention: str | None
    confirmed: bool
    status: str
    sessions: list[dict]
    notes: list[str]
    expect: dict
    mismatches: list[str]
    time: float
    displaced: dict = field(default_factory=dict)
    history: dict = field(default_factory=dict)  # IF and UL per time step (Fig. 7, Fig. 10)

    @property
    def ok(self) -> bool:
        return not self.mismatches

    def to_dict(self) -> dict:
        return {"name": self.name, "objects": list(self.objects), "steps": self.steps,
                "recognised": [r["behaviour"] for r in self.recognised if r["accepted"]],
                "recognition": self.recognised, "bear_actions": self.bear, "object": self.object,
                "intention": self.intention, "confirmed": self.confirmed, "status": self.status,
                "sessions": self.sessions, "notes": self.notes, "expect": self.expect,
                "mismatches": self.mismatches, "ok": self.ok, "sim_time": round(self.time, 2),
                "objects_moved": self.displaced, "history": self.history}


def scenario_task(base, objects):
    """The scenario's task with only `objects` on the table (the paper's virtual objects that
    appear in front of the robot), and only the actions on them (or on no prop). The human's
    side uses the task's own actions: the behaviours, and `grasp X` / `place X` (back home)
    to hand back a toy the bear asked for or set one back in front of it."""
    import dataclasses

    props = tuple(p for p in base.props if p.name in objects)
    actions = {name: a for name, a in base.actions.items() if a.target is None or a.target in objects}
    return dataclasses.replace(base, props=props, actions=actions)


class _Runner:
    """Steps the world, ticks the agent at the app's rate, and plays the human's side."""

    def __init__(self, world: World, agent: BearAgent, notes: list[str]):
        self.world, self.agent, self.notes = world, agent, notes
        self.last_human_end = world.time
        self._handing: list[str] = []  # the human's hand-back actions still to do
        self._answered: float | None = None  # the bear's request (its time) already answered

    def advance(self, seconds: float = PHYSICS_PER_TICK / 240.0) -> None:
        steps = max(1, int(round(seconds * 240 / PHYSICS_PER_TICK)))
        for _ in range(steps):
            self.world.step(PHYSICS_PER_TICK)
            self.agent.tick(self.world)
            self._hand_back()

    def _hand_back(self) -> None:
        """The human gives the bear an object it asked for: grasps it, puts it back home."""
        mind, world = self.agent.mind, self.world
        if world.human.busy:
            return
        if self._handing:
            action = self._handing.pop(0)
            self._start(action)
            if not self._handing:
                self.notes.append(f"{world.time:.1f}s: the human hands the {action.split()[1]} back to the bear")
            return
        if mind.wants is not None and not world.bear.busy and self._answered != mind.wants_since:
            obj = mind.wants
            self._answered = mind.wants_since
            if world.task_state().areas.get(obj) == "off_table":  # scoring-side check: nobody can
                self.notes.append(f"{world.time:.1f}s: the {obj} fell off the table; nobody hands it back")
                return
            self._handing = [f"place {obj}"]
            self._start(f"grasp {obj}")

    def _start(self, action: str) -> None:
        try:
            self.world.human.start(action)
        except BadInput as err:
            self._handing = []
            self.notes.append(f"{self.world.time:.1f}s: {err.message}")
        self.last_human_end = self.world.time

    def human_step(self, action: str) -> None:
        self._start(action)
        self.wait(lambda: not self.world.human.busy, what=f"the human to finish {action}")
        self.last_human_end = self.world.time

    def wait(self, condition, limit: float = WAIT_LIMIT, what: str = "") -> bool:
        end = self.world.time + limit
        while not condition():
            if self.world.time >= end:
                if what:
                    self.notes.append(f"{self.world.time:.1f}s: gave up waiting for {what}")
                return False
            self.advance()
        return True

    def settled(self) -> bool:
        a, w = self.agent, self.world
        if w.human.busy or self._handing:
            self.last_human_end = w.time
            return False
        return not a.busy and not a.mind.observer.human_active and w.time - self.last_human_end >= REST_BETWEEN


def _check(expect, result: dict) -> list[str]:
    bad = []
    if expect.recognised is not None and tuple(result["recognised"]) != expect.recognised:
        bad.append(f"recognised {result['recognised']}, expected {list(expect.recognised)}")
    if expect.object is not None and result["object"] != expect.object:
        bad.append(f"inferred object {result['object']}, expected {expect.object}")
    if expect.intention is not None and result["intention"] != expect.intention:
        bad.append(f"inferred intention {result['intention']}, expected {expect.intention}")
    if expect.confirmed is not None and result["confirmed"] != expect.confirmed:
        bad.append(f"confirmed {result['confirmed']}, expected {expect.confirmed}")
    if expect.bear is not None:
        done = [a["behaviour"] for a in result["bear"]]
        it = iter(done)
        if not all(any(x == want for x in it) for want in expect.bear):
            bad.append(f"bear performed {done}, expected {list(expect.bear)} in this order")
    return bad


def run_bear_scenario(scenario, store: HBKNStore | str | Path | None = None, on_trial=None) -> list[TrialResult]:
    """Play a bear scenario in the scene: the simulated human performs the behaviours and the
    feedback, the bear perceives (tracker, attention, DTW), learns and acts. One world per
    trial (seed + index); the HBKNs persist across trials in `store` (a temporary one if None)."""
    tmp = None
    if store is None:
        tmp = tempfile.TemporaryDirectory(prefix="bear-scenario-")
        store = tmp.name
    store = store if isinstance(store, HBKNStore) else HBKNStore(store)
    for obj, actions in scenario.learned.items():
        if not store.exists(scenario.participant, obj) or tmp is not None:
            s = LearningSession(HBKN.initial(), obj)
            s.perceive_all(list(actions))
            store.save(s.hbkn, scenario.participant, obj, replace_corrupt=True)
    results = []
    try:
        for k, trial in enumerate(scenario.trials):
            result = _run_trial(scenario, trial, k, store)
            results.append(result)
            if on_trial is not None:
                on_trial(result)
    finally:
        if tmp is not None:
            tmp.cleanup()
    return results


def _run_trial(scenario, trial, index: int, store: HBKNStore) -> TrialResult:
    task = scenario_task(scenario.task, trial.objects)
    notes: list[str] = []
    with World.build(task, seed=scenario.seed + index) as world:
        agent = BearAgent(scenario.participant, store, objects=list(trial.objects))
        agent.reset(world)
        mind = agent.mind
        start = {o: np.array(world.props[o].pose().position) for o in trial.objects}  # scoring only
        run = _Runner(world, agent, notes)
        run.advance(1.0)
        for step in trial.steps:
            if step.is_behaviour:
                run.wait(run.settled, what=f"the bear before {step}")
                if mind.confused and not mind.asking:  # the human answers the bear's asking
                    run.wait(lambda: mind.asking, ASK_WAIT)
                    run.wait(run.settled)
                held = world.human.hand.held
                if held is not None and not (held.name == step.target and step.action.behaviour in ("Re", "Th", "Gr")):
                    # the human first puts down what it holds, outside any behaviour (the paper's
                    # colour patches mark where behaviours start and end; this is not one)
                    mind.ignore_motion()
                    run.human_step(f"Re {held.name}")
                    notes.append(f"{world.time:.1f}s: the human put the {held.name} down before {step}")
                    run.wait(lambda: not mind.observer.human_active)
                    run.wait(run.settled)
                obj = world.props[step.target]
                home = np.array(world.homes[step.target].position)
                loose = world.human.hand.held is None and world.bear.held != step.target
                if loose and np.linalg.norm(np.array(obj.pose().position)[:2] - home[:2]) > RESET_DISTANCE:
                    # the toy lies elsewhere (pushed against the bear, rolled away): the human
                    # first sets it back in front of the bear, outside any behaviour
                    mind.ignore_motion()
                    run.human_step(f"grasp {step.target}")
                    run.human_step(f"place {step.target}")
                    notes.append(f"{world.time:.1f}s: the human set the {step.target} back before {step}")
                    run.wait(lambda: not mind.observer.human_active)
                    run.wait(run.settled)
                count = len(mind.recognised)
                run.human_step(step.scene_action)
                run.wait(lambda: len(mind.recognised) > count and not mind.observer.human_active,
                         what=f"the bear to recognise {step}")
            else:
                act = step.action
                if act.kind in (ActionKind.POSITIVE, ActionKind.NEGATIVE):
                    ok = run.wait(lambda: mind.awaiting == act.behaviour and not agent.busy,
                                  what=f"the bear's trial of {act.behaviour} before {act}")
                    if not ok:
                        notes.append(f"{act} given without a trial of {act.behaviour} to answer")
                else:
                    run.wait(run.settled, what=f"the bear before {act}")
                agent.feedback(act)
                run.advance(2 * mind.step_seconds)
        run.wait(run.settled, what="the bear to finish")
        if mind.confused and not mind.asking:
            run.wait(lambda: mind.asking, ASK_WAIT)
            run.wait(run.settled)
        run.advance(1.0)
        moved = {o: round(float(np.linalg.norm(np.array(world.props[o].pose().position)[:2] - start[o][:2])), 3)
                 for o in trial.objects}
        obj, intent, confirmed = mind.inferred
        kind, text = status_text(mind)
        recognised = [r.to_dict() for r in mind.recognised]
        bear = [a.to_dict() for a in mind.acts]
        summary = {"recognised": [r["behaviour"] for r in recognised if r["accepted"]], "object": obj,
                   "intention": intent, "confirmed": confirmed, "bear": bear}
        expect = trial.expect
        mismatches = _check(expect, summary)
        notes.extend(mind.log)
        return TrialResult(trial.name, trial.objects, [str(s) for s in trial.steps], recognised, bear, obj, intent,
                           confirmed, text, mind.sessions, notes,
                           {k: (list(v) if isinstance(v, tuple) else v)
                            for k, v in vars(expect).items() if v is not None},
                           mismatches, world.time, moved, mind.history())
