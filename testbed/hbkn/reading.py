"""Interactive intention reading: the main loops of Fig. 3, one human action at a time.

`LearningSession` is Fig. 3(a), one perceived object: its HBKN is loaded or created, then
each human action (HA) is learned (Algorithm 1 for a behaviour or positive feedback, then
Algorithm 2) and searched (Algorithms 3 and 4) until the human confirms the intention with
HI(B). `ObjectsSession` is Fig. 3(b), several objects with learned HBKNs: each HA goes to
Algorithm 5 until one object's CBKL alone holds it.

Both are driven by a robot step by step: `perceive(action)` after each recognised behaviour
or feedback, `tick()` once per time step (the k2 counter of eq. 3 advances while confused),
`asks_for_information` when UL exceeds U0. Nothing here sleeps, renders or moves a robot.

This module also re-exports the parts a caller needs (actions, status, the algorithms, eq. 3).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from testbed.errors import BadInput, Problem
from testbed.hbkn.actions import (
    ActionKind,
    HumanAction,
    behaviour,
    parse_action,
    parse_sequence,
)
from testbed.hbkn.algorithms import (
    ObjectInference,
    SearchResult,
    Status,
    StatusKind,
    TransitionUpdate,
    find_cbkl,
    infer_intent_from_hbkn,
    max_utility_nodes,
    next_behaviours,
    search_hbkn,
    update_behaviornode_utility,
    update_transition_probability,
)
from testbed.hbkn.network import HBKN
from testbed.hbkn.store import HBKNStore
from testbed.hbkn.uncertainty import Uncertainty, uncertainty_level

__all__ = [
    "ActionKind",
    "HumanAction",
    "LearningSession",
    "ObjectInference",
    "ObjectsSession",
    "ObjectsStep",
    "ReadingStep",
    "SearchResult",
    "Status",
    "StatusKind",
    "TransitionUpdate",
    "Uncertainty",
    "behaviour",
    "find_cbkl",
    "infer_intent_from_hbkn",
    "max_utility_nodes",
    "next_behaviours",
    "parse_action",
    "parse_sequence",
    "search_hbkn",
    "uncertainty_level",
    "update_behaviornode_utility",
    "update_transition_probability",
]


class _Uncertain:
    """What both sessions show of their uncertainty level (eq. 3); `self.uncertainty` is theirs."""

    def tick(self) -> float:
        """One time step of eq. 3: k2 += 1 while confused. Returns UL."""
        return self.uncertainty.tick()

    @property
    def uncertainty_level(self) -> float:
        return self.uncertainty.level

    @property
    def asks_for_information(self) -> bool:
        return self.uncertainty.asks_for_information


@dataclass(frozen=True)
class ReadingStep:
    """What one HA did in Fig. 3(a): Algorithm 1's update (if any), the CBKL and the status."""

    action: HumanAction
    transition_update: TransitionUpdate | None
    cbkl: tuple[str, ...]
    status: Status
    utility: tuple[float, ...]

    def to_dict(self) -> dict:
        return {
            "action": str(self.action),
            "status": self.status.kind.value,
            "intent": self.status.intent,
            "intent_confirmed": self.status.confirmed,
            "trial_behaviours": list(self.status.trials),
            "cbkl": list(self.cbkl),
            "incremented": [list(e) for e in self.transition_update.incremented] if self.transition_update else [],
        }


class LearningSession(_Uncertain):
    """Fig. 3(a): simultaneous HBKN learning and intention reading for one object (the HIO).

    `status` is None until the first HA. `pending_trials` are the trial behaviours the robot
    still awaits feedback on (a positive answer to one can change the status, as Pos(Tch)
    does in exp. 1, while the others are still to be tried). `done` once HI(B) confirmed B.
    """

    def __init__(self, hbkn: HBKN | None = None, hio: str = "object"):
        self.hio = hio
        self.hbkn = hbkn if hbkn is not None else HBKN.initial()
        self.cbkl: tuple[str, ...] = find_cbkl(self.hbkn)
        self.status: Status | None = None
        self.pending_trials: tuple[str, ...] = ()
        self.steps: list[ReadingStep] = []
        self.uncertainty = Uncertainty()
        self.loaded = False

    @classmethod
    def start(cls, store: HBKNStore, participant: str, hio: str) -> LearningSession:
        """Fig. 3(a)'s start: load HBKN(HIO) if it was learned before, else the initial one."""
        hbkn, loaded = store.load_or_initial(participant, hio)
        session = cls(hbkn, hio)
        session.loaded = loaded
        return session

    @property
    def done(self) -> bool:
        return self.status is not None and self.status.kind is StatusKind.HUMAN_INTENT and self.status.confirmed

    @property
    def intent(self) -> str | None:
        """The inferred intention: confirmed once done, else the robot's current inference."""
        if self.status is not None and self.status.kind is StatusKind.HUMAN_INTENT:
            return self.status.intent
        return None

    def perceive(self, action: HumanAction | str) -> ReadingStep:
        """One pass of Fig. 3(a)'s loop for one HA."""
        action = parse_action(action)
        if self.done:
            raise BadInput(
                "human action",
                Problem(
                    str(action),
                    f"no further action: HI({self.status.intent}) already confirmed the intention "
                    "and ended this reading (start a new session on the learned HBKN)",
                ),
            )
        update = None
        if action.updates_transitions:
            update = update_transition_probability(self.hbkn, action.behaviour)
        update_behaviornode_utility(self.hbkn, action)
        result = search_hbkn(self.hbkn, self.cbkl, action, self.status)
        self.cbkl = result.cbkl
        self.status = result.status
        self._update_pending(action, result.status)
        self.uncertainty.set_confused(result.status.is_confused)
        step = ReadingStep(action, update, result.cbkl, result.status, tuple(float(u) for u in self.hbkn.utility))
        self.steps.append(step)
        return step

    def perceive_all(self, actions: str | Sequence[HumanAction | str]) -> list[ReadingStep]:
        return [self.perceive(a) for a in parse_sequence(actions)]

    def _update_pending(self, action: HumanAction, status: Status) -> None:
        if status.kind is StatusKind.TRIAL_BEHAVIOURS and action.kind is not ActionKind.NEGATIVE:
            self.pending_trials = status.trials
        elif action.kind in (ActionKind.POSITIVE, ActionKind.NEGATIVE):
            self.pending_trials = tuple(t for t in self.pending_trials if t != action.behaviour)
        else:  # the human showed a behaviour or confirmed the intention: earlier trials are moot
            self.pending_trials = ()

    def save(self, store: HBKNStore, participant: str, *, replace_corrupt: bool = False):
        return store.save(self.hbkn, participant, self.hio, replace_corrupt=replace_corrupt)


@dataclass(frozen=True)
class ObjectsStep:
    """What one HA did in Fig. 3(b)."""

    action: HumanAction
    inference: ObjectInference

    @property
    def status(self) -> Status:
        return self.inference.status


class ObjectsSession(_Uncertain):
    """Fig. 3(b): intention reading with the learned HBKNs of several perceived objects.

    The robot starts Confused: it does not know which object the human means (exp. 2: "the
    robot was confused regarding which object it should pay attention to"), so `tick()`
    raises UL from the start. Each HA runs Algorithm 5; the session is `done` once it names
    the HIO, and `hio` / `intent` then hold the object and the behaviour of maximum utility in
    its HBKN. The HBKNs are not changed.
    """

    def __init__(self, hbkns: Mapping[str, HBKN]):
        if not hbkns:
            raise BadInput("objects", Problem("", "at least one perceived object with a learned HBKN"))
        self.hbkns = dict(hbkns)
        self.status = Status.confused()
        self.hio: str | None = None
        self.steps: list[ObjectsStep] = []
        self.uncertainty = Uncertainty(confused=True)

    @classmethod
    def start(cls, store: HBKNStore, participant: str, objects: Sequence[str]) -> ObjectsSession:
        """Fig. 3(b)'s start: load every perceived object's learned HBKN (missing: BadInput)."""
        return cls({name: store.load(participant, name) for name in objects})

    @property
    def cbkls(self) -> dict[str, tuple[str, ...]]:
        return {name: find_cbkl(net) for name, net in self.hbkns.items()}

    @property
    def done(self) -> bool:
        return self.hio is not None

    @property
    def intent(self) -> str | None:
        return self.status.intent if self.done else None

    def perceive(self, action: HumanAction | str) -> ObjectsStep:
        action = parse_action(action)
        if self.done:
            raise BadInput(
                "human action",
                Problem(str(action), f"no further action: the intention ({self.hio}, {self.intent}) was already read"),
            )
        inference = infer_intent_from_hbkn(self.hbkns, action)
        self.status = inference.status
        self.hio = inference.hio
        self.uncertainty.set_confused(inference.status.is_confused)
        step = ObjectsStep(action, inference)
        self.steps.append(step)
        return step

