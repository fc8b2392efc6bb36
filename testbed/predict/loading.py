"""Anyone's predictor, by name: a shipped one, `package.module:Class`, `path/to/file.py:Class`, or an
entry point of the group `testbed.predictors`.

    load_predictor("markov")                        # shipped (SHIPPED below)
    load_predictor("my_lab.models:Planner")         # an importable module
    load_predictor("predictors/mine.py:Mine")       # a file anywhere (imported under a name of its own)
    load_predictor("planner")                       # an installed package's entry point:
                                                    #   [project.entry-points."testbed.predictors"]
                                                    #   planner = "my_lab.models:Planner"

The result is a `PredictorSpec`: how to make a fresh predictor, its display name, and a digest
of its source (the file's bytes, or the class's module source) that keys resumable results.
A spec that does not load is BadInput naming the file or module and what went wrong.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.metadata
import importlib.util
import inspect
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from testbed.errors import BadInput, Problem
from testbed.predict.interface import Predictor

#: The predictors that ship, by name.
SHIPPED = {
    "irl": "testbed.predict.policies:IrlPredictor",
    "frequency": "testbed.predict.policies:FrequencyPredictor",
    "markov": "testbed.predict.markov:MarkovPredictor",
    "bayes": "testbed.predict.bayes:BayesPredictor",
    "gru": "testbed.predict.gru:GruPredictor",
    "oracle": "testbed.predict.bounds:OraclePredictor",
    "uniform": "testbed.predict.bounds:UniformPredictor",
}
ENTRY_POINTS = "testbed.predictors"
METHODS = ("predict", "fit", "reset", "observe")


@dataclass(frozen=True)
class PredictorSpec:
    """A loadable predictor: `make()` gives a fresh, unfitted one."""

    spec: str  # as it was asked for
    name: str
    make: Callable[[], Predictor]
    digest: str  # of its source: a changed file is another predictor
    shipped: bool = False


def load_predictor(spec: str) -> PredictorSpec:
    text = str(spec).strip()
    if not text:
        raise BadInput("predictor", Problem("", "a predictor: a name, module:Class or file.py:Class", repr(spec)))
    if text in SHIPPED:
        cls = _from_module(text, SHIPPED[text])
        return PredictorSpec(text, text, cls, _source_digest(cls), shipped=True)
    found = _entry_point(text)
    if found is not None:
        return found
    if ":" not in text:
        known = ", ".join([*SHIPPED, *sorted(_entry_point_names())])
        raise BadInput("predictor", Problem("", f"a predictor's name ({known}), package.module:Class or "
                                                "path/to/file.py:Class", repr(text)))
    where, _, attr = text.rpartition(":")
    if where.endswith(".py") or "/" in where or Path(where).is_file():
        cls = _from_file(Path(where), attr, text)
        digest = hashlib.sha256(Path(where).read_bytes()).hexdigest()
    else:
        cls = _from_module(text, text)
        digest = _source_digest(cls)
    return PredictorSpec(text, getattr(cls, "name", None) or attr, cls, digest)


def _entry_point_names() -> list[str]:
    return [ep.name for ep in importlib.metadata.entry_points(group=ENTRY_POINTS)]


def _entry_point(name: str) -> PredictorSpec | None:
    for ep in importlib.metadata.entry_points(group=ENTRY_POINTS):
        if ep.name == name:
            try:
                cls = ep.load()
            except Exception as err:  # noqa: BLE001 - someone else's package
                raise BadInput(f"entry point {ep.value}", Problem(
                    "", f"a class the entry point {name!r} of {ENTRY_POINTS} names", f"{type(err).__name__}: {err}"))
            return PredictorSpec(name, getattr(cls, "name", None) or name, _checked_class(cls, ep.value),
                                 _source_digest(cls))
    return None


def _from_module(spec: str, target: str):
    module_name, _, attr = target.partition(":")
    try:
        module = importlib.import_module(module_name)
    except Exception as err:  # noqa: BLE001
        raise BadInput(f"module {module_name}", Problem("", f"an importable module holding {attr or 'a predictor'}",
                                                        f"{type(err).__name__}: {err}")) from None
    if not hasattr(module, attr):
        raise BadInput(f"module {module_name}", Problem("", f"a class {attr!r} in it", "no such name"))
    return _checked_class(getattr(module, attr), spec)


def _from_file(path: Path, attr: str, spec: str):
    if not path.is_file():
        raise BadInput(str(path), Problem("", "a Python file holding the predictor class", "no such file"))
    name = f"testbed_predictor_{hashlib.sha256(str(path.resolve()).encode()).hexdigest()[:12]}"
    loader = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(loader)
    sys.modules[name] = module  # so that pickling and dataclasses inside it work
    try:
        loader.loader.exec_module(module)
    except Exception as err:  # noqa: BLE001 - anyone's file
        sys.modules.pop(name, None)
        raise BadInput(str(path), Problem("", "a Python file that imports", f"{type(err).__name__}: {err}")) from None
    if not hasattr(module, attr):
        found = [n for n, v in vars(module).items() if inspect.isclass(v) and all(hasattr(v, m) for m in METHODS)]
        raise BadInput(str(path), Problem("", f"a class {attr!r} in it (predictor classes there: "
                                              f"{', '.join(found) or 'none'})", "no such name"))
    return _checked_class(getattr(module, attr), spec)


def _checked_class(cls, spec: str):
    if not callable(cls) or not all(callable(getattr(cls, m, None)) for m in METHODS):
        missing = [m for m in METHODS if not callable(getattr(cls, m, None))]
        raise BadInput(spec, Problem("", f"a predictor class ({', '.join(METHODS)})",
                                     f"{getattr(cls, '__name__', cls)!r} has no {', '.join(missing)}"))
    return cls


def _source_digest(cls) -> str:
    try:
        source = inspect.getsource(sys.modules[cls.__module__])
    except (OSError, TypeError, KeyError):
        source = f"{cls.__module__}.{cls.__qualname__}"
    return hashlib.sha256(source.encode()).hexdigest()
