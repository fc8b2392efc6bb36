"""The one learning path: a demonstrated task's learned model, compiled to a file and read back.

For one demonstration of a model: P(s, a, s') estimated from what perception saw in the
recorded trials (`recorded.py`; or the symbolic demonstrator's episodes, `source="symbolic"`),
the IRL reward of eq. 4 and its policy, and the frequency baseline's policy (section 4.1),
learned with the model's settings (`learn.py`). Written beside the model's task file:

- `compiled/<demonstration>.json`: states (number, name, features), both policies and where
  they differ, the IRL reward and margins, the input policy, the trials, and `inputs`: the
  hash of everything it was made from (the task files, the scene they build, the recording,
  the source, the compiler's version: `tasks/digest.py`);
- `compiled/<demonstration>.mdp.json`: the estimated MDP with the demonstrated policy, in the
  format `testbed irl fit` reads (A x S x S transitions, A x S availability).

Everything that suggests uses what is compiled: `learned_policy` reads the compiled file where
it is current and compiles it first where it is stale, so what `testbed task diagram` draws is
what the browser suggests, and `testbed run`, `scenario run`, `sweep` and `policy` agree.

A recording is learned from only if every trial in it was recorded in the scene the model's
task builds now (its `scene` stamp): from a recording made in another scene (a copy of the
cubes with a fourth cube, say) nothing is learned, and the message names the remedy.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from testbed.errors import BadInput, Problem
from testbed.intent.demonstrator import demonstrate
from testbed.intent.learn import learn
from testbed.intent.recorded import RecordedTrial, load_trials, track
from testbed.intent.task_model import Demonstration, TaskModel
from testbed.tasks.digest import compile_digest, scene_digest
from testbed.tasks.loader import load_task

SOURCES = ("auto", "recorded", "symbolic")
METHODS = ("irl", "frequency")
#: The dense MDP file (A x S x S numbers) is written up to this many states.
MDP_FILE_MAX_STATES = 2000
#: A recording's `scene` stamp: the first digits of the scene's digest.
SCENE_STAMP = 16


@dataclass(frozen=True)
class CompileResult:
    model: str
    demonstration: str
    path: Path
    mdp_path: Path | None
    compiled: bool  # False: it was up to date
    source: str
    trials: int
    inputs: str
    differences: tuple[int, ...]  # state numbers where IRL and frequency differ
    written: bool = True  # False: compiled in memory only (an explicit other source, a read-only folder)
    sessions: int = 0  # of the trials, those from people's sessions (`--include-sessions`)

    def to_dict(self) -> dict:
        return {"model": self.model, "demonstration": self.demonstration, "file": str(self.path),
                "mdp_file": None if self.mdp_path is None else str(self.mdp_path), "compiled": self.compiled,
                "source": self.source, "trials": self.trials, "sessions": self.sessions, "inputs": self.inputs,
                "differences": list(self.differences)}


@dataclass(frozen=True, eq=False)
class LearnedPolicy:
    """One method's policy for one demonstrated task, as its compiled file holds it.

    `method`: what gave the policy ("irl", "frequency", or "default" where too few trials kept
    the pre-programmed policy); `reward`, `margins` and `tied_states` are eq. 4's (IRL only)."""

    task_model: TaskModel
    demonstration: Demonstration
    requested: str  # "irl" or "frequency"
    method: str
    policy: np.ndarray
    reward: np.ndarray | None
    margins: np.ndarray | None
    tied_states: tuple[int, ...]
    demonstrated_is_optimal: bool | None
    message: str
    source: str
    trials: int
    path: Path

    @property
    def task(self):
        """The demonstrated task (the model's states and actions, its goal)."""
        return self.demonstration.task

    @property
    def name(self) -> str:
        return f"{self.task_model.name}/{self.demonstration.name}"

    def policy_names(self) -> list[str]:
        return self.task.action_names(self.policy)


def compiled_path(model: TaskModel, demonstration: str) -> Path:
    return model.folder / "compiled" / f"{demonstration}.json"


def resolve_source(model: TaskModel, demonstration: str, source: str) -> str:
    """`auto` is `recorded` where the demonstration has been recorded, else `symbolic`."""
    if source not in SOURCES:
        raise BadInput("source", Problem("", f"one of {', '.join(SOURCES)}", repr(source)))
    recorded = model.data_path(demonstration).exists()
    if source == "auto":
        return "recorded" if recorded else "symbolic"
    if source == "recorded" and not recorded:
        raise BadInput(model.data_path(demonstration), Problem(
            "", "recorded demonstrations (testbed task record first, or `source` symbolic)", "no file"))
    return source


def model_scene(model: TaskModel) -> str:
    """The digest of the scene the model's own task builds (where its demonstrations are recorded)."""
    return scene_digest(load_task(model.file))


def inputs_digest(model: TaskModel, demonstration: str, source: str, sessions: Path | None = None) -> str:
    """The hash of everything the compiled demonstration is made from, for `source` (resolved),
    and the file of people's sessions mixed in (`sessions_file`), if any."""
    recording = model.data_path(demonstration) if source == "recorded" else None
    return compile_digest(list(model.files), recording, f"{source} {demonstration}", model_scene(model), sessions)


def _sessions_of(doc: dict) -> Path | None:
    """The sessions file a compiled document was made with (None: none)."""
    mixed = doc.get("sessions")
    return Path(mixed["file"]) if isinstance(mixed, dict) and mixed.get("file") else None


def read_compiled(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None


def current(model: TaskModel, demonstration: str, source: str = "auto") -> dict | None:
    """The compiled file's document if it is up to date for `source`, else None. For `auto`, a
    file compiled on purpose from the symbolic demonstrator (`testbed task compile --source
    symbolic`) stays in force while its own inputs are unchanged."""
    doc = read_compiled(compiled_path(model, demonstration))
    if doc is None:
        return None
    wanted = resolve_source(model, demonstration, source)
    if doc.get("inputs") == inputs_digest(model, demonstration, wanted, _sessions_of(doc)):
        return doc  # a model with people's sessions in it stays current while they are unchanged
    if source == "auto" and doc.get("source") == "symbolic" \
            and doc.get("inputs") == inputs_digest(model, demonstration, "symbolic"):
        return doc
    return None


def checked_trials(model: TaskModel, demonstration: str, path: Path | None = None) -> list[RecordedTrial]:
    """The recorded trials (of `path`: a file of people's sessions; default the task's
    recording), if every one was recorded in the scene the model's task builds now (BadInput
    naming the file and the remedy otherwise)."""
    sessions = path is not None
    path = model.data_path(demonstration) if path is None else path
    trials = load_trials(path)
    scene = model_scene(model)[:SCENE_STAMP]
    foreign = [t for t in trials if t.scene != scene]
    if foreign:
        stamps = sorted({t.scene or "none" for t in foreign})
        remedy = (f"record them in task {model.task_name}'s own scene (testbed view --task {model.folder} --record "
                  "DIR), or compile without them" if sessions else
                  f"record them again (testbed task record {model.folder}), or learn from the symbolic "
                  "demonstrator instead (`source` symbolic)")
        raise BadInput(path, Problem(
            "scene", f"trials recorded in the scene task {model.task_name} builds now ({scene}): nothing is "
                     f"learned from another scene's; {remedy}",
            f"{len(foreign)} of {len(trials)} trials recorded in scene {', '.join(stamps)}"))
    return trials


def recorded_episodes(model: TaskModel, demonstration: str, path: Path | None = None) -> list[list]:
    """The episodes perception saw in the recorded trials (of `path`, a file of people's
    sessions; default the task's recording), made in this scene: `checked_trials`."""
    encoder = model.encoder(demonstration)
    return [track(encoder, t)[0] for t in checked_trials(model, demonstration, path)]


def compile_demonstration(model: TaskModel, name: str, source: str = "auto", force: bool = False,
                          write: bool = True, sessions: Path | None = None) -> tuple[CompileResult, dict]:
    """Compile one demonstration (unless its file is up to date and not `force`d): the result
    and the compiled document. `write=False` keeps it in memory (the file is left as it is).
    `sessions`: a file of people's sessions (`recorded.sessions_file` of a `--record` folder),
    whose episodes are learned from beside the source's; the compiled file names it, and stays
    current only while it is unchanged."""
    src = resolve_source(model, name, source)
    if sessions is not None:
        sessions = Path(sessions).resolve()
    digest = inputs_digest(model, name, src, sessions)
    path = compiled_path(model, name)
    mdp_path = path.with_name(f"{name}.mdp.json")
    doc = read_compiled(path)
    if not force and doc is not None and doc.get("inputs") == digest:
        return CompileResult(model.name, name, path, mdp_path if mdp_path.exists() else None, False, doc["source"],
                             doc["trials"], digest, tuple(doc["differences"]),
                             sessions=(doc.get("sessions") or {}).get("trials", 0)), doc
    demo = model.demonstration(name)
    s = model.settings
    eps = (recorded_episodes(model, name) if src == "recorded"
           else demonstrate(demo.script, s.trials, seed=s.seed, sampling=s.sampling))
    people = recorded_episodes(model, name, sessions) if sessions is not None else []
    eps = list(eps) + people
    kwargs = dict(gamma=s.gamma, l1_penalty=s.l1_penalty, threshold=s.threshold, rule=s.rule)
    irl, freq = learn(demo.task, eps, "irl", **kwargs), learn(demo.task, eps, "frequency", **kwargs)
    task = demo.task
    numbers = [st.number for st in task.states]
    differences = tuple(numbers[i] for i in np.nonzero(irl.policy != freq.policy)[0])
    doc = {
        "task": model.task_name, "model": model.name, "demonstration": name, "inputs": digest, "source": src,
        "trials": len(eps), "gamma": s.gamma, "lambda": s.l1_penalty, "rule": s.rule,
        "irl_method": irl.method, "frequency_method": freq.method, "message": irl.message,
        "frequency_message": freq.message,
        "demonstrated_is_optimal": None if irl.irl is None else bool(irl.irl.demonstrated_is_optimal),
        "start": numbers[task.start], "goal": sorted(numbers[g] for g in task.goal),
        "actions": [a.name for a in task.actions],
        "states": [{"number": st.number, "name": st.name, "features": _plain(model.values(i)),
                    "irl": task.actions[int(irl.policy[i])].name,
                    "frequency": task.actions[int(freq.policy[i])].name,
                    "demonstrated": task.actions[int(irl.input_policy[i])].name,
                    "next_irl": numbers[int(task.successor[i, int(irl.policy[i])])],
                    "next_frequency": numbers[int(task.successor[i, int(freq.policy[i])])],
                    "depth": int(d),
                    "reward": None if irl.irl is None else _num(irl.irl.reward[i]),
                    "margin": None if irl.irl is None else _num(irl.irl.margins[i]),
                    "tie": bool(irl.irl is not None and i in irl.irl.tied_states)}
                   for i, (st, d) in enumerate(zip(task.states, task.depths()))],
        "differences": list(differences),
    }
    if sessions is not None:
        doc["sessions"] = {"file": str(sessions), "trials": len(people)}
    written_mdp = None
    if write:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            _write(path, doc)
            if task.n_states <= MDP_FILE_MAX_STATES:
                mdp = irl.mdp
                _write(mdp_path, {
                    "gamma": mdp.gamma, "l1_penalty": s.l1_penalty,
                    "transitions": [[[_num(x) for x in row] for row in m.toarray()] for m in mdp.transitions],
                    "available": mdp.available.T.tolist(), "policy": [int(a) for a in irl.input_policy],
                    "states": [st.name for st in task.states], "actions": [a.name for a in task.actions]})
                written_mdp = mdp_path
        except OSError:
            write = False  # a folder we may not write (an installed package): the model lives in memory
    return CompileResult(model.name, name, path, written_mdp, True, src, len(eps), digest, differences, write,
                         len(people)), doc


_CACHE: dict[tuple, LearnedPolicy] = {}


def learned_policy(model: TaskModel, method: str = "irl", demonstration: str | None = None,
                   source: str = "auto") -> LearnedPolicy:
    """The policy the scene suggests from: the compiled file's, compiled first if it is stale.

    With `source="auto"` (the scene's) a stale file is compiled again and written; another
    source asked for explicitly is compiled in memory where the file holds something else."""
    if method not in METHODS:
        raise BadInput("method", Problem("", f"one of {', '.join(METHODS)}", repr(method)))
    demo = model.demonstration(demonstration)
    doc = current(model, demo.name, source)
    if doc is None:
        _, doc = compile_demonstration(model, demo.name, source, force=True, write=source == "auto")
    key = (str(compiled_path(model, demo.name)), doc["inputs"], method, model.name)
    if key not in _CACHE:
        _CACHE[key] = _policy_from(model, demo, method, doc)
    return _CACHE[key]


def _policy_from(model: TaskModel, demo: Demonstration, method: str, doc: dict) -> LearnedPolicy:
    task = demo.task
    by_number = {st.number: i for i, st in enumerate(task.states)}
    rows = sorted(doc["states"], key=lambda r: by_number[r["number"]])
    if [r["number"] for r in rows] != [st.number for st in task.states] or doc["actions"] != [a.name for a in task.actions]:
        raise BadInput(compiled_path(model, demo.name), Problem(
            "states", f"the states and actions of model {model.name} (compile it again: testbed task compile)",
            "another model's"))
    policy = np.array([task.action_index(r[method]) for r in rows], dtype=int)
    irl = method == "irl" and doc["irl_method"] == "irl"
    reward = np.array([np.nan if r["reward"] is None else r["reward"] for r in rows], float) if irl else None
    margins = np.array([np.nan if r["margin"] is None else r["margin"] for r in rows], float) if irl else None
    ties = tuple(i for i, r in enumerate(rows) if r["tie"]) if irl else ()
    return LearnedPolicy(model, demo, method, doc[f"{method}_method"], policy, reward, margins, ties,
                         doc.get("demonstrated_is_optimal") if irl else None,
                         doc["message"] if method == "irl" else doc.get("frequency_message", ""),
                         doc["source"], int(doc["trials"]), compiled_path(model, demo.name))


def _num(x: float) -> float | None:
    x = float(x)
    return None if math.isnan(x) else float(f"{x:.12g}")


def _plain(values: dict) -> dict:
    return {k: list(v) if isinstance(v, tuple) else v for k, v in values.items()}


def _write(path: Path, doc: dict) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")
    tmp.replace(path)
