"""The shipped intention models, learned on first use from the recorded demonstrations.

`trained(name, method)` learns the model `name` (see `catalog.MODELS`) by `method` ("irl" or
"frequency") from the episodes perception saw in the recorded trials (`recorded.py`), and
caches it for the process. Where no recording ships (a new task), `source="symbolic"`
learns from the symbolic demonstrator's episodes instead, and says so in `source`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

from testbed.errors import BadInput, Problem
from testbed.intent.catalog import MODELS
from testbed.intent.demonstrator import demonstrate
from testbed.intent.learn import IntentModel, learn
from testbed.intent.recorded import data_path, episodes

SOURCES = ("auto", "recorded", "symbolic")


@dataclass(frozen=True)
class TrainedModel:
    name: str
    model: IntentModel
    source: str  # "recorded" (the scene, through perception) or "symbolic"
    trials: int


def trained(name: str, method: str = "irl", source: str = "auto") -> TrainedModel:
    if name not in MODELS:
        raise BadInput("model", Problem("", f"one of {', '.join(MODELS)}", repr(name)))
    if source not in SOURCES:
        raise BadInput("source", Problem("", f"one of {', '.join(SOURCES)}", repr(source)))
    if source == "auto":
        source = "recorded" if data_path(name).exists() else "symbolic"
    return _trained(name, method, source)


@cache
def _trained(name: str, method: str, source: str) -> TrainedModel:
    spec = MODELS[name]
    eps = episodes(name) if source == "recorded" else demonstrate(spec.script, seed=0)
    return TrainedModel(name, learn(spec.task, eps, method), source, len(eps))
