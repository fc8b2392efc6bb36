"""A predictor fitted for the live scene (`testbed run`, `view`, `scenario run`, `sweep`).

The IRL paper's two models come from the task's compiled file (`intent.compiled`, the one
learning path: what the diagram draws is what the browser suggests). Any other predictor is
fitted on the demonstrations of the model's live demonstrated task as the tracker read them
(the recorded trials, or the symbolic demonstrator's where none are recorded), once per
process for the same predictor source and the same inputs.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, replace

import numpy as np

from testbed.intent.compiled import inputs_digest, learned_policy, resolve_source
from testbed.intent.task_model import Demonstration, TaskModel
from testbed.predict.interface import Predictor
from testbed.predict.loading import PredictorSpec
from testbed.predict.session import call
from testbed.predict.task_view import (
    predictor_task,
    recorded_episodes,
    symbolic_episodes,
)

#: The shipped predictors whose fitted form is the compiled file's policy.
COMPILED = ("irl", "frequency")


@dataclass(frozen=True, eq=False)
class Fitted:
    """A predictor fitted on one demonstrated task of a model, and what it was fitted from."""

    spec: PredictorSpec
    model: TaskModel
    demonstration: Demonstration
    predictor: Predictor
    source: str  # "recorded" or "symbolic"
    trials: int
    label: str  # what the suggestion says it came from ("irl policy", "markov")
    reward: np.ndarray | None = None  # eq. 4's, for the diagram (IRL only)

    @property
    def name(self) -> str:
        return f"{self.model.name}/{self.demonstration.name}"

    def state_policy(self) -> np.ndarray | None:
        """The action suggested in every state, for predictors whose answer is the state's alone."""
        policy = getattr(self.predictor, "state_policy", None)
        return None if policy is None else np.asarray(policy(), int)


_FITTED: dict[tuple, Fitted] = {}


def fitted(spec: PredictorSpec, model: TaskModel, demonstration: str | None = None) -> Fitted:
    """`spec`'s predictor fitted for the scene on `model`'s demonstration (PredictorFault if it fails)."""
    demo = model.demonstration(demonstration)
    if spec.shipped and spec.name in COMPILED:
        learned = learned_policy(model, spec.name, demo.name)
        return Fitted(spec, model, demo, spec.make.from_compiled(learned), learned.source, learned.trials,
                      f"{learned.method} policy", learned.reward)
    source = resolve_source(model, demo.name, "auto")
    # the spec as asked for and its source: two classes of one module are two predictors
    key = (spec.spec, spec.digest, str(model.file), model.name, demo.name, inputs_digest(model, demo.name, source))
    if key not in _FITTED:
        episodes = (recorded_episodes(model, demo.name) if source == "recorded"
                    else symbolic_episodes(model, demo.name))
        predictor = call(spec.name, spec.make)
        call(spec.name, predictor.fit, predictor_task(model, demo.name), episodes)
        _FITTED[key] = Fitted(spec, model, demo, predictor, source, len(episodes), spec.name)
    # each scene follows its own copy (two scenes in one process never share an episode)
    return replace(_FITTED[key], predictor=copy.deepcopy(_FITTED[key].predictor))
