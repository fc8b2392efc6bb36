"""The two learning predictors that ship, `bayes` (inverse planning, Baker, Saxe and Tenenbaum
2009) and `gru` (a recurrent network in torch), read like the issue's experiments:

- both meet the interface (`check_predictor`) on coffee making and cube stacking;
- fitted on 80 symbolic demonstrations (seed 0) and asked along the plain demonstrated plan:
  inverse planning puts the plan's next action first at every step; the GRU puts first what
  the demonstrations did after the same history (on coffee_making's task_3 that is not the
  plan where the demonstrators' habit is another: the printed top-1 says where);
- held out (20 episodes, seed 1), both beat the `uniform` bound's top-1 (printed, with the
  other shipped predictors beside them: `pytest -s` shows the table);
- the posterior of inverse planning moves to the intention the human shows;
- the GRU trains in seconds on 100 episodes of 30 steps (printed), the same seed gives the
  same model bit for bit and another seed another, and it gives impossible actions no mass;
- importing the predictors (and loading `gru` by name) does not load torch.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from collections import Counter
from itertools import pairwise

import numpy as np
import pytest

from testbed.intent.task_model import model_of
from testbed.predict.bayes import BayesPredictor
from testbed.predict.check import check_predictor
from testbed.predict.gru import FLOOR, GruPredictor
from testbed.predict.interface import observations
from testbed.predict.loading import load_predictor
from testbed.predict.task_view import predictor_task, symbolic_episodes
from testbed.tasks.loader import load_task

TASKS = ("coffee_making", "cube_stacking")
#: Demonstrations fitted on and held out (seeds 0 and 1), as in `testbed evaluate`'s folds.
TRAIN, TEST = 80, 20
#: The GRU's training budget (the issue: under a minute a task on the CPU).
FIT_SECONDS = 60.0
#: Episodes and steps of the GRU's timing run (the issue's size: 100 episodes, up to ~30 steps).
TIMED_EPISODES, TIMED_STEPS = 100, 30


@pytest.fixture(scope="module")
def models():
    return {name: model_of(load_task(name)) for name in TASKS}


@pytest.fixture(scope="module")
def fitted(models):
    """(predictor, task) -> the predictor fitted on the task's 80 demonstrations of seed 0."""
    out = {}
    for name, model in models.items():
        task = predictor_task(model, seed=0)
        train = symbolic_episodes(model, trials=TRAIN, seed=0)
        for cls in (BayesPredictor, GruPredictor):
            p = cls()
            p.fit(task, train)
            out[cls.name, name] = p
    return out


def _plain_plan(predictor, task) -> list[tuple[int, int, np.ndarray]]:
    """(state, the plan's action there, the prediction there) along the demonstrated plan."""
    predictor.reset()
    s = task.start
    predictor.observe(s, None, 0.0)
    out = []
    for t, a in enumerate(task.plan):
        out.append((s, a, predictor.predict()))
        s = int(task.successor[s, a])
        predictor.observe(s, a, float(t + 1))
    return out


# ------------------------------------------------------------------------------ the interface
@pytest.mark.parametrize("task_name", TASKS)
@pytest.mark.parametrize("predictor", ["bayes", "gru"])
def test_meets_the_interface(models, predictor, task_name):
    """Loaded by its shipped name, each passes the interface's executable specification."""
    spec = load_predictor(predictor)
    assert spec.shipped and spec.name == predictor
    assert check_predictor(spec.make, models[task_name]) == []


def test_importing_the_predictors_does_not_load_torch():
    code = ("import sys, json; import testbed.predict.loading as L, testbed.predict.bayes, testbed.predict.gru; "
            "L.load_predictor('gru'); L.load_predictor('bayes'); print(json.dumps('torch' in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert json.loads(out.stdout) is False


# ------------------------------------------------------------------------------ the plain plan
@pytest.mark.parametrize("task_name", TASKS)
def test_inverse_planning_predicts_the_plan_at_every_step(fitted, models, task_name):
    task = predictor_task(models[task_name])
    along = _plain_plan(fitted["bayes", task_name], task)
    hits = [int(np.argmax(p)) == a for _, a, p in along]
    print(f"\nbayes on {task_name}'s plain plan: top-1 {sum(hits)}/{len(hits)}")
    assert all(hits), [(task.states[s], task.actions[a], task.actions[int(np.argmax(p))]) for s, a, p in along]


def test_the_gru_predicts_the_plan_of_cube_stacking_at_every_step(fitted, models):
    task = predictor_task(models["cube_stacking"])
    along = _plain_plan(fitted["gru", "cube_stacking"], task)
    hits = [int(np.argmax(p)) == a for _, a, p in along]
    print(f"\ngru on cube_stacking's plain plan: top-1 {sum(hits)}/{len(hits)}")
    assert all(hits)


def test_the_gru_predicts_what_the_demonstrations_did_after_the_same_history(fitted, models):
    """On coffee making's task_3 the demonstrations' habit is not always the plan (62.5 % take two
    extra spoonfuls at state 7, and with the demonstrator's exact sampling every trial that goes
    straight to the spoon does): a sequence model learns the habit. Wherever the training
    episodes that share the plain plan's history agree by a strict majority on the next
    action, the GRU puts that action first."""
    model = models["coffee_making"]
    task = predictor_task(model)
    train = symbolic_episodes(model, trials=TRAIN, seed=0)
    along = _plain_plan(fitted["gru", "coffee_making"], task)
    hits, checked = 0, 0
    for t, (s, a, p) in enumerate(along):
        history = tuple(task.plan[:t])
        following = Counter(int(e[t + 1].action) for e in train if len(e) > t + 1
                            and tuple(o.action for o in e[1:t + 1]) == history)
        hits += int(np.argmax(p)) == a
        top = following.most_common(2)
        if top and (len(top) == 1 or top[0][1] > top[1][1]):
            checked += 1
            assert int(np.argmax(p)) == top[0][0], (t, task.states[s], following)
    print(f"\ngru on coffee_making task_3's plain plan: top-1 {hits}/{len(along)} (the demonstrations' "
          f"majority after the same history matched at all {checked} steps that have one)")
    assert checked >= 4


# ------------------------------------------------------------------------------ held out
def _top1(predictor, episodes) -> float:
    hits = n = 0
    for episode in episodes:
        predictor.reset()
        for seen, after in pairwise(episode):
            predictor.observe(*seen)
            if after.action is not None:
                hits += int(np.argmax(predictor.predict())) == after.action
                n += 1
    return hits / n


@pytest.mark.parametrize("task_name", TASKS)
def test_held_out_top1_beats_the_uniform_bound(fitted, models, task_name):
    model = models[task_name]
    task = predictor_task(model, seed=0)
    train = symbolic_episodes(model, trials=TRAIN, seed=0)
    test = symbolic_episodes(model, trials=TEST, seed=1)
    scores = {}
    for name in ("uniform", "oracle", "markov", "frequency"):
        p = load_predictor(name).make()
        p.fit(task, train)
        scores[name] = _top1(p, test)
    for name in ("bayes", "gru"):
        scores[name] = _top1(fitted[name, task_name], test)
    print(f"\n{task_name} ({task.name}), fit {TRAIN} (seed 0), held out {TEST} (seed 1): top-1 "
          + ", ".join(f"{k} {v:.3f}" for k, v in scores.items()))
    assert scores["bayes"] > scores["uniform"] + 0.1
    assert scores["gru"] > scores["uniform"] + 0.1


# ------------------------------------------------------------------------------ inverse planning
def _follow(predictor: BayesPredictor, task, plan):
    """The goal and plan masses before the first step and after each step of `plan`."""
    predictor.reset()
    s = task.start
    predictor.observe(s, None, 0.0)
    masses = [(predictor.goal_mass(), predictor.plan_mass())]
    for t, a in enumerate(plan):
        s = int(task.successor[s, a])
        predictor.observe(s, a, float(t + 1))
        masses.append((predictor.goal_mass(), predictor.plan_mass()))
    return masses


def test_the_posterior_moves_to_the_intention_the_human_shows(fitted, models):
    """Fitted on task_3's demonstrations (coffee, then water), the observer watches a human who
    does task_1 (water only: it grasps the pot first) and one who does task_2 (coffee only: it
    stops with powder in the cup)."""
    model = models["coffee_making"]
    task = predictor_task(model)  # goals and plans: task_3, task_1, task_2
    bayes = fitted["bayes", "coffee_making"]
    tasks = ["task_3", *[d for d in model.demonstrations if d != "task_3"]]
    one, two = tasks.index("task_1"), tasks.index("task_2")
    water = _follow(bayes, task, predictor_task(model, "task_1").plan)
    # grasp cup, place cup say nothing between them; grasping the pot (step 3) does
    assert water[3][0][one] > water[2][0][one] and water[3][1][one] > 2 * water[2][1][one]
    assert water[-1][0][one] > 0.99 and water[-1][0][two] < 0.01
    assert water[-1][1][one] > 2 * water[0][1][one]
    coffee = _follow(bayes, task, predictor_task(model, "task_2").plan)
    assert coffee[-1][0][two] > 10 * coffee[0][0][two]  # stopping with coffee only: task_2's goal
    assert int(np.argmax(coffee[-1][0])) == two and int(np.argmax(coffee[-1][1])) == two
    print(f"\nbayes: task_2's goal {coffee[0][0][two]:.3f} -> {coffee[-1][0][two]:.3f} as a human does "
          f"task_2; task_1's plan {water[0][1][one]:.3f} -> {water[-1][1][one]:.3f} as one does task_1")


def test_inverse_planning_fits_beta_and_the_prior(fitted):
    """The fitted rationality and plan-following lie inside their grids, and the prior favours
    the plan the demonstrations follow (task_3's) while every hypothesis keeps some mass."""
    from testbed.predict import bayes

    p = fitted["bayes", "coffee_making"]
    assert bayes.BETAS[0] < p.beta < bayes.BETAS[-1] and bayes.FOLLOWS[0] < p.follow < bayes.FOLLOWS[-1]
    best = p.hypotheses[int(np.argmax(p.prior))]
    assert (best.kind, best.index) == ("plan", 0)
    assert (p.prior > 0).all()


# ------------------------------------------------------------------------------ the GRU
def _random_walks(task, n: int, steps: int, seed: int) -> list:
    """`n` seeded episodes of `steps` uniformly drawn possible moves, then stop where possible."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        s, path = task.start, []
        for _ in range(steps - 1):
            moves = [a for a in np.nonzero(task.available(s))[0] if a != task.stop]
            a = int(rng.choice(moves))
            path.append((s, a, int(task.successor[s, a])))
            s = path[-1][2]
        if task.available(s)[task.stop]:
            path.append((s, task.stop, s))
        out.append(observations(path))
    return out


@pytest.fixture(scope="module")
def timed(models):
    """The GRU fitted on 100 episodes of 30 steps under seeds 0, 0 and 1, each fit timed."""
    model = models["coffee_making"]
    episodes = _random_walks(predictor_task(model), TIMED_EPISODES, TIMED_STEPS, seed=0)
    out = []
    for seed in (0, 0, 1):
        p = GruPredictor()
        t0 = time.perf_counter()
        p.fit(predictor_task(model, seed=seed), episodes)
        out.append((p, time.perf_counter() - t0))
    return out, episodes


def test_the_gru_trains_in_seconds(timed):
    (fits, episodes) = timed
    seconds = [t for _, t in fits]
    print(f"\ngru fit on {len(episodes)} episodes of {max(len(e) - 1 for e in episodes)} steps: "
          + ", ".join(f"{t:.2f} s" for t in seconds))
    assert max(seconds) < FIT_SECONDS
    losses = fits[0][0].losses
    assert np.mean(losses[-10:]) < np.mean(losses[:10])  # it learned


def test_the_gru_is_its_seed(timed):
    """The same seed: the same weights and the same answers, bit for bit; another seed: another model."""
    (first, _), (again, _), (other, _) = timed[0]
    episodes = timed[1]
    for key, w in first.weights.items():
        assert np.array_equal(w, again.weights[key]), key
    assert any(not np.array_equal(w, other.weights[key]) for key, w in first.weights.items())
    answers = []
    for p in (first, again, other):
        p.reset()
        seen = []
        for o in episodes[0]:
            p.observe(*o)
            seen.append(p.predict())
        answers.append(np.array(seen))
    assert np.array_equal(answers[0], answers[1])
    assert not np.array_equal(answers[0], answers[2])


def test_the_gru_gives_impossible_actions_no_mass(fitted, models):
    model = models["coffee_making"]
    task = predictor_task(model)
    gru = fitted["gru", "coffee_making"]
    for episode in [*symbolic_episodes(model, trials=TEST, seed=1), *_random_walks(task, 5, 20, seed=3)]:
        gru.reset()
        for seen in episode:
            gru.observe(*seen)
            p = gru.predict()
            possible = task.available(seen.state)
            assert (p[~possible] == 0).all()
            assert (p[possible] >= FLOOR / 2).all() and abs(p.sum() - 1) < 1e-12
