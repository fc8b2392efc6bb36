"""`testbed scenario run`: a scripted scenario in the real scene, headless, checked step by step.

For each step the simulated human (or the arm) performs the step's action, the camera
renders, perception and the intention model read the scene, and the suggestion is compared
with the step's `expect` (and, where the step says, whether it is shown as a correction).
Nothing here reads the simulator's ground truth to make the suggestion: it is what the
intention agent says from the camera frames. Each step's result also says which state
perception read and which the simulator is in (the model's predicates on its ground truth),
so that a failed step tells a misread from a model that suggests the wrong thing, and how long
the suggestion lagged the scene (`suggestion_log.py`).
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from xml.etree import ElementTree as ET

from testbed.app.headless import SETTLE_SECONDS, Headless
from testbed.app.intent_agent import IntentAgent
from testbed.app.perception_agent import PerceptionAgent
from testbed.app.readings import reading_from_truth
from testbed.app.suggestion_log import SuggestionLog
from testbed.errors import BadInput
from testbed.intent.reading_noise import ReadingNoise
from testbed.intent.scenario_steps import check_scenario
from testbed.perception.faults import ImageFaults, fault_label
from testbed.sim.world import RobotAssist
from testbed.tasks.scenario import Scenario


@dataclass(frozen=True)
class StepResult:
    index: int
    human: str | None
    robot: str | None
    expected: str | None
    suggested: str | None
    text: str | None
    correction: bool
    expected_correction: bool | None
    ok: bool
    message: str = ""
    state: str | None = None  # the state perception read (the model's), after the step
    true_state: str | None = None  # the simulator's, read through the same predicates (for scoring)
    lag_s: float | None = None  # simulated s from the scene's change until the suggestion settled
    latency_ms: float | None = None  # median wall ms per frame from the frame to its suggestion (this machine)


@dataclass(frozen=True)
class ScenarioResult:
    name: str
    path: str
    task: str
    seed: int
    method: str  # the predictor that suggested (irl, frequency, markov, FILE.py:Class ...)
    noise: float
    steps: tuple[StepResult, ...]
    seconds: float
    frames: int = 0  # camera frames the intention model read
    corrupted: int = 0  # of which perception noise replaced this many readings
    simulated_s: float = 0.0  # the scene's clock at the end (for real-time factors; not in to_dict)
    faults: str = ""  # the image faults, `light=0.5+sensor=0.2` ('' for none)
    frame_faults: dict[str, int] = field(default_factory=dict)  # frames dropped and late, where faulty

    @property
    def passed(self) -> bool:
        return all(s.ok for s in self.steps)

    def to_dict(self) -> dict:
        return {"scenario": self.name, "file": self.path, "task": self.task, "seed": self.seed,
                "method": self.method, "noise": self.noise, "faults": self.faults, "passed": self.passed,
                "seconds": round(self.seconds, 2), "frames": self.frames, "corrupted": self.corrupted,
                "steps": [asdict(s) for s in self.steps]}

    def junit(self) -> ET.Element:
        suite = ET.Element("testsuite", name=f"scenario {self.name}", tests=str(len(self.steps)),
                           failures=str(sum(not s.ok for s in self.steps)), time=f"{self.seconds:.2f}")
        for s in self.steps:
            what = s.human or (f"robot {s.robot}" if s.robot else "start")
            case = ET.SubElement(suite, "testcase", classname=f"scenario.{self.name}",
                                 name=f"step {s.index}: {what}")
            if not s.ok:
                ET.SubElement(case, "failure", message=s.message or "mismatch").text = (
                    f"expected {s.expected!r}, suggested {s.suggested!r}")
        return suite


def _states(intent: IntentAgent, world) -> tuple[str | None, str | None]:
    """The active model's state as perception read it, and the simulator's, both named."""
    watch = intent.active
    if watch is None:
        return None, None
    states = watch.tracker.task.states
    truth = watch.tracker.encoder.encode(reading_from_truth(world))
    name = lambda s: None if s is None else f"{states[s].number} ({states[s].name})"  # noqa: E731
    return name(watch.tracker.state), name(truth)


def run_scenario(scenario: Scenario, predictor: str = "irl", noise: float = 0.0, noise_seed: int = 0,
                 perception: PerceptionAgent | None = None, on_step=None,
                 faults: dict[str, float] | None = None) -> ScenarioResult:
    """Run the scenario with `predictor` suggesting (testbed.predict.loading: a name, module:Class
    or file.py:Class); BadInput before anything runs if a model forbids one of its steps.
    `faults`: image faults at their levels (`perception/faults.py`, seeded by `noise_seed`)."""
    check_scenario(scenario)
    started = time.perf_counter()
    perception = perception or PerceptionAgent()
    perception.faults = ImageFaults(faults, noise_seed) if faults else None
    intent = IntentAgent(perception, predictor, ReadingNoise(noise, noise_seed) if noise > 0 else None)
    log = SuggestionLog(intent)
    results = []
    with Headless(scenario.task, scenario.seed, log.around([perception, intent])) as run:
        run.advance(0.6)
        for k, step in enumerate(scenario.steps):
            message = ""
            begin, acted = log.mark() if k else 0, run.world.time  # the first step also sees the start
            try:
                if step.human:
                    run.perform(step.human, settle=0.0)
                elif step.robot:
                    run.perform(RobotAssist.for_action(run.world.task, step.robot), settle=0.0)
                if step.human or step.robot:
                    acted = run.world.time
                    run.advance(SETTLE_SECONDS)
            except BadInput as err:
                message = f"refused: {err.message}"
            s = intent.current()
            suggested = s.action_name if s is not None else None
            correction = bool(s is not None and s.off_plan)
            ok = not message
            if ok and step.expect is not None and suggested != step.expect:
                ok, message = False, f"expected {step.expect!r}, suggested {suggested!r}"
            if ok and step.correction is not None and correction != step.correction:
                ok, message = False, f"expected {'a' if step.correction else 'no'} correction"
            state, truth = _states(intent, run.world)
            if not ok and state != truth:
                message += f" (perception read state {state}; the scene is in {truth})"
            result = StepResult(k, step.human, step.robot, step.expect, suggested, s.text if s else None,
                                correction, step.correction, ok, message, state, truth,
                                log.lag_s(begin, acted), log.latency_ms(begin))
            results.append(result)
            if on_step is not None:
                on_step(result)
        simulated = run.world.time
    return ScenarioResult(scenario.name, scenario.path, scenario.task.name, scenario.seed, predictor, noise,
                          tuple(results), time.perf_counter() - started, len(log.entries),
                          intent.noise.corrupted if intent.noise is not None else 0, simulated,
                          fault_label(faults or {}), _fault_counts(perception.faults))


def _fault_counts(faults: ImageFaults | None) -> dict[str, int]:
    return {} if faults is None or "frames" not in faults.levels else {"dropped": faults.dropped, "late": faults.late}
