"""Bring your own intention model: the predictor interface, its checker, loading by every route,
`testbed evaluate` (held-out next actions, the generated wrong steps, error rows, the same rows
on every backend), and the shipped predictors behind the scene's suggestions."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from testbed.errors import BadInput
from testbed.intent.task_model import model_of
from testbed.predict.check import check_predictor
from testbed.predict.interface import Predictor
from testbed.predict.loading import SHIPPED, load_predictor
from testbed.tasks.loader import load_task

CUBES = model_of(load_task("cube_stacking"))


def cli(*args, cwd=None, timeout=600):
    return subprocess.run([sys.executable, "-m", "testbed.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, cwd=cwd)


class Fine(Predictor):
    """Uniform over the possible actions: meets the interface."""

    name = "fine"

    def fit(self, task, episodes):
        self.task = task

    def reset(self):
        self.state = None

    def observe(self, state, action, time):
        self.state = state

    def predict(self):
        p = self.task.available(self.state).astype(float)
        return p / p.sum()


class Raises(Fine):
    def predict(self):
        raise RuntimeError("out of ideas")


class NotANumber(Fine):
    def predict(self):
        return np.full(self.task.n_actions, np.nan)


class WrongShape(Fine):
    def predict(self):
        return np.ones(2) / 2


class Negative(Fine):
    def predict(self):
        p = np.zeros(self.task.n_actions)
        p[0], p[1] = 1.5, -0.5
        return p


class DoesNotSumToOne(Fine):
    def predict(self):
        return np.ones(self.task.n_actions)


class Unseeded(Fine):
    def predict(self):
        p = np.random.default_rng().random(self.task.n_actions)  # no seed: another answer every time
        return p / p.sum()


class Remembers(Fine):
    """Keeps counting across episodes: reset() does not forget."""

    def fit(self, task, episodes):
        self.task, self.seen = task, 0

    def observe(self, state, action, time):
        self.state, self.seen = state, self.seen + 1

    def predict(self):
        p = np.ones(self.task.n_actions) / self.task.n_actions
        p[self.seen % self.task.n_actions] += 1.0
        return p / p.sum()


class Nameless(Fine):
    name = ""


class NeedsArguments(Fine):
    def __init__(self, depth):
        self.depth = depth


VIOLATIONS = {
    Raises: "predict() raised RuntimeError: out of ideas",
    NotANumber: "predict() gave NaN",
    WrongShape: f"predict() gave shape (2,), expected ({CUBES.task.n_actions},)",
    Negative: "predict() gave a negative probability (-0.5)",
    DoesNotSumToOne: f"predict() sums to {CUBES.task.n_actions}, expected 1",
    Unseeded: "two instances fitted alike under seed 0 answer differently",
    Remembers: "after reset() the same episode gets other answers",
    Nameless: "has no name",
    NeedsArguments: "NeedsArguments() raised TypeError",
}


def test_the_checker_passes_a_predictor_that_meets_the_interface_and_every_shipped_one():
    assert check_predictor(Fine, CUBES) == []
    for name in SHIPPED:
        assert check_predictor(load_predictor(name).make, CUBES) == [], name


@pytest.mark.parametrize("cls", list(VIOLATIONS), ids=lambda c: c.__name__)
def test_the_checker_names_each_violation(cls):
    problems = check_predictor(cls, CUBES)
    assert problems and any(VIOLATIONS[cls] in p for p in problems), problems


# ----------------------------------------------------------------------------- loading


MINE = """
    import numpy as np
    from testbed.predict.interface import Predictor

    class PlanFollower(Predictor):
        '''The demonstrated plan's action where the human is on it, else uniform.'''
        name = "plan_follower"

        def fit(self, task, episodes):
            self.task, self.on_plan, s = task, {}, task.start
            for a in task.plan:
                self.on_plan[s] = a
                s = int(task.successor[s, a])

        def reset(self):
            self.state = None

        def observe(self, state, action, time):
            self.state = state

        def predict(self):
            p = self.task.available(self.state).astype(float)
            if self.state in self.on_plan:
                p = np.zeros(self.task.n_actions)
                p[self.on_plan[self.state]] = 1.0
            return p / p.sum()
"""


def _write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(textwrap.dedent(text))
    return path


def test_a_predictor_loads_by_name_module_file_and_entry_point(tmp_path, monkeypatch):
    assert load_predictor("markov").name == "markov" and load_predictor("markov").shipped
    uniform = load_predictor("testbed.predict.bounds:UniformPredictor")
    assert uniform.name == "uniform" and not uniform.shipped
    mine = load_predictor(f"{_write(tmp_path, 'mine.py', MINE)}:PlanFollower")
    assert mine.name == "plan_follower" and check_predictor(mine.make, CUBES) == []
    # an installed package's entry point (a distribution found on sys.path)
    _write(tmp_path, "lab_models.py", MINE)
    info = tmp_path / "lab_models-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: lab-models\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[testbed.predictors]\nfollower = lab_models:PlanFollower\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    follower = load_predictor("follower")
    assert follower.name == "plan_follower" and follower.make().name == "plan_follower"


def test_a_predictor_that_does_not_load_is_bad_input_naming_the_file(tmp_path):
    broken = _write(tmp_path, "broken.py", "import nothing_of_this_name\n")
    with pytest.raises(BadInput) as err:
        load_predictor(f"{broken}:Anything")
    assert str(broken) in err.value.message and "ModuleNotFoundError" in err.value.message
    with pytest.raises(BadInput, match="a class 'Missing' in it"):
        load_predictor(f"{_write(tmp_path, 'mine.py', MINE)}:Missing")
    with pytest.raises(BadInput, match="a predictor's name"):
        load_predictor("no_such_predictor")
    out = cli("scenario", "run", "tasks/cube_stacking/scenarios/fig10.yaml", "--predictor", f"{broken}:Anything",
              timeout=120)
    assert out.returncode == 2 and str(broken) in out.stderr and "Traceback" not in out.stderr


# ----------------------------------------------------------------------------- the wrong steps


def test_the_wrong_step_suite_of_cube_stacking_is_the_hand_count():
    """Blue, green, red, stop: at the empty spot the human may place green or red or stop (3),
    on blue place red, remove blue or stop (3), on blue and green remove green or stop (2),
    with the stack done remove red (1): nine wrong steps."""
    from testbed.evaluate.wrong_steps import suite
    from testbed.predict.task_view import predictor_task

    task = predictor_task(CUBES)
    named = [(len(task.plan[:c.done]), task.states[c.state], task.actions[c.action]) for c in suite(task)]
    assert named == [(0, "empty", "place green"), (0, "empty", "place red"), (0, "empty", "stop"),
                     (1, "blue", "place red"), (1, "blue", "remove blue"), (1, "blue", "stop"),
                     (2, "blue, green", "remove green"), (2, "blue, green", "stop"),
                     (3, "blue, green, red", "remove red")]


def test_the_irl_flags_every_wrong_step_and_leads_back_and_uniform_does_not():
    from testbed.evaluate.wrong_steps import run_suite
    from testbed.predict.session import Session
    from testbed.predict.task_view import predictor_task, recorded_episodes

    task, episodes = predictor_task(CUBES), recorded_episodes(CUBES)
    results = {}
    for name in ("irl", "uniform"):
        predictor = load_predictor(name).make()
        predictor.fit(task, episodes)
        rows = run_suite(Session(predictor, task.n_actions), task)
        results[name] = rows
    plain, *wrong = results["irl"]
    assert plain == {"kind": "plain", "steps": 4, "false_alarms": 0}
    assert len(wrong) == 9 and all(r["flagged"] and r["recovered"] for r in wrong)
    # back from "remove blue" (the stack empty again): place blue, green, red and stop, the shortest way
    assert {r["case"]: r["extra_steps"] for r in wrong}["1:" + str(task.actions.index("remove blue"))] == 0
    uniform = results["uniform"][1:]
    assert not any(r["recovered"] for r in uniform)  # the first possible action, over and over


# ----------------------------------------------------------------------------- testbed evaluate


RAISES = """
    from testbed.predict.interface import Predictor

    class Broken(Predictor):
        name = "broken"
        def fit(self, task, episodes): pass
        def reset(self): pass
        def observe(self, state, action, time): pass
        def predict(self): raise ValueError("no idea at all")
"""


def test_evaluate_writes_the_leaderboard_with_an_error_row_for_a_predictor_that_raises(tmp_path):
    broken = _write(tmp_path, "broken.py", RAISES)
    out = cli("evaluate", "--predictors", f"irl,uniform,{broken}:Broken", "--tasks", "cube_stacking", "--folds", "2",
              "--noise", "0,0.2", "--backend", "serial", "--out", tmp_path / "ev", "--json", timeout=600)
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    board = {(r["predictor"], r["task"], r["noise"]): r for r in doc["leaderboard"]}
    irl, uniform = board[("irl", "cube_stacking", 0.0)], board[("uniform", "cube_stacking", 0.0)]
    assert irl["steps"] == 460 and irl["episodes"] == 100 and irl["wrong_steps"] == 9
    assert irl["top1"]["value"] > uniform["top1"]["value"] + 0.2
    assert irl["correction_recall"]["value"] == 1.0 and irl["false_alarm_rate"]["value"] == 0.0
    assert irl["top1"]["low"] < irl["top1"]["value"] < irl["top1"]["high"]
    assert "no idea at all" in board[("broken", "cube_stacking", 0.0)]["error"]
    assert {p.name for p in (tmp_path / "ev").iterdir()} >= {"leaderboard.md", "leaderboard.json", "rows.jsonl",
                                                              "top1_against_noise.png",
                                                              "recall_against_false_alarms.png"}
    assert "| cube_stacking | 0 | - | irl |" in (tmp_path / "ev" / "leaderboard.md").read_text()
    again = json.loads(cli("evaluate", "--predictors", f"irl,uniform,{broken}:Broken", "--tasks", "cube_stacking",
                           "--folds", "2", "--noise", "0,0.2", "--backend", "serial", "--out", tmp_path / "ev",
                           "--json").stdout)
    assert again["ran"] == 0 and again["kept"] == doc["jobs"] and again["leaderboard"] == doc["leaderboard"]


def test_evaluate_shows_the_drop_to_an_unseen_population(tmp_path):
    out = cli("evaluate", "--predictors", "irl,markov", "--tasks", "cube_stacking", "--folds", "2",
              "--train-population", "careful", "--test-population", "hasty", "--backend", "serial",
              "--out", tmp_path / "ev", "--json")
    assert out.returncode == 0, out.stderr
    rows = {(r["predictor"], r["population"]): r for r in json.loads(out.stdout)["leaderboard"] if r["task"] != "all"}
    for name in ("irl", "markov"):
        seen, unseen = rows[(name, "careful")], rows[(name, "hasty")]
        assert unseen["top1"]["value"] < seen["top1"]["value"], (name, seen["top1"], unseen["top1"])
    bad = cli("evaluate", "--tasks", "cube_stacking", "--train-population", "sloppy", "--out", tmp_path / "x")
    assert bad.returncode == 2 and "careful, hasty, forgetful" in bad.stderr


def test_the_rows_are_the_same_on_serial_and_ray(local_ray, tmp_path):
    from testbed.batch.backends import make_pool
    from testbed.batch.local import SerialPool
    from testbed.evaluate.jobs import plan_jobs
    from testbed.evaluate.runner import evaluate

    jobs = plan_jobs(["irl", "markov", "gru"], ["cube_stacking"], (0.0, 0.1), 2, 3)
    serial = evaluate(jobs, tmp_path / "serial", SerialPool)
    ray = evaluate(jobs, tmp_path / "ray", lambda: make_pool("ray", 2))
    assert len(serial.rows) > 200 and serial.rows == ray.rows and serial.board == ray.board


def test_a_wrong_step_played_in_the_scene_is_read_by_perception_flagged_and_recovered():
    """`--in-scene`: the human removes blue right after placing it (a step the plan does not
    take); the camera sees it, the IRL's suggestion is a correction, and a human who follows the
    suggestions rebuilds blue, green, red and stops."""
    from testbed.evaluate.jobs import plan_jobs, run_job

    jobs = [j for j in plan_jobs(["irl"], ["cube_stacking"], (0.0,), 2, 0, in_scene=True) if j.kind == "scene"]
    assert len(jobs) == 1 + 9  # the plain plan and the nine wrong steps
    remove_blue = f"1:{CUBES.task.action_index('remove blue')}"
    (row,) = run_job(next(j for j in jobs if j.fold == 4))
    assert row["case"] == remove_blue and row["scene"] is True
    assert row["flagged"] and row["recovered"] and row["extra_steps"] == 0, row


def test_each_predictor_is_fitted_for_the_scene_on_its_own():
    """Two predictors of one module (oracle and uniform) fitted for the scene in one process are
    two predictors, each from the model's recorded trials."""
    from testbed.predict.fitting import fitted

    oracle, uniform = (fitted(load_predictor(name), CUBES) for name in ("oracle", "uniform"))
    assert oracle.source == uniform.source == "recorded" and oracle.trials == 100
    answers = []
    for fit in (oracle, uniform):
        fit.predictor.reset()
        fit.predictor.observe(CUBES.task.start, None, 0.0)
        answers.append(fit.predictor.predict())
    assert answers[0].max() == 1.0 and np.allclose(answers[1][answers[1] > 0], 1 / 4)


def test_what_follows_a_step_of_the_arm_is_never_a_correction():
    """A step the arm takes is a step of the team: the human's wrong step is flagged, the arm's
    (even one off the plan) is not, and the predictor is told both."""
    from testbed.predict.session import Session
    from testbed.predict.task_view import predictor_task, recorded_episodes, symbolic_task

    task, episodes = predictor_task(CUBES), recorded_episodes(CUBES)
    predictor = load_predictor("irl").make()
    predictor.fit(task, episodes)
    session, words = Session(predictor, task.n_actions), symbolic_task(task)
    act = {name: k for k, name in enumerate(task.actions)}
    state = task.start
    session.observe(state, None, 0.0)

    def step(name, by):
        nonlocal state
        state = int(task.successor[state, act[name]])
        session.observe(state, act[name], 1.0, by)
        return session.suggestion(words)

    wrong = step("place green", "human")
    assert wrong.off_plan and session.correction and wrong.action_name == "remove green"
    back = step("remove green", "robot")
    assert not back.off_plan and not session.correction and back.action_name == "place blue"
    off = step("place red", "robot")  # the arm off the plan: still the team's step, not flagged
    assert not off.off_plan and session.last_by == "robot" and off.action_name == "remove red"
    again = step("place green", "human") if task.successor[state, act["place green"]] >= 0 else None
    assert again is None or again.off_plan
