"""`check_predictor`: the predictor interface's executable specification.

In the manner of Gymnasium's `env_checker`, it runs a predictor class through everything the
testbed will ask of it, on a real task, and says what is wrong in words:

1. it makes one (`cls()`, no arguments), and it has a `name`;
2. `fit(task, episodes)` on the task's symbolic demonstrations (seeded);
3. `reset()`, then each observation of a demonstrated episode through `observe(state, action,
   time)`, asking `predict()` after each: an array of one probability per action, finite, not
   negative, summing to 1;
4. the same again after a second `reset()`: the same answers (reset forgets the episode);
5. a second instance fitted the same way, under the same seed: the same answers
   (deterministic).

`check_predictor(cls, task)` returns the list of violations (empty: it meets the interface);
`assert_predictor` raises BadInput listing them. `testbed evaluate` and the scene run it on a
predictor before using it.
"""

from __future__ import annotations

import numpy as np

from testbed.errors import BadInput, Problem
from testbed.intent.task_model import TaskModel
from testbed.predict.session import PredictorFault, Session
from testbed.predict.task_view import predictor_task, symbolic_episodes

#: Demonstrations the checker fits on, and how many of them it follows.
FIT_EPISODES = 20
FOLLOWED = 3


def check_predictor(cls, model: TaskModel, seed: int = 0) -> list[str]:
    """Every way `cls` fails the interface on `model`'s demonstrated task (none: it meets it)."""
    task = predictor_task(model, seed=seed)
    episodes = symbolic_episodes(model, trials=FIT_EPISODES, seed=seed)
    spec = getattr(cls, "__name__", repr(cls))
    try:
        first = cls()
    except Exception as err:  # noqa: BLE001
        return [f"{spec}() raised {type(err).__name__}: {err} (a predictor is made with no arguments)"]
    name = getattr(first, "name", None)
    problems = [] if isinstance(name, str) and name else [f"{spec} has no name (a non-empty str attribute `name`)"]
    answers = []
    for k in range(2):
        instance = first if k == 0 else cls()
        try:
            instance.fit(task, episodes)
        except Exception as err:  # noqa: BLE001
            return problems + [f"fit(task, episodes) raised {type(err).__name__}: {err}"]
        try:
            answers.append(_follow(instance, task, episodes[:FOLLOWED], name or spec))
            if k == 0:
                again = _follow(instance, task, episodes[:FOLLOWED], name or spec)
                if not _same(answers[0], again):
                    problems.append("after reset() the same episode gets other answers (reset must forget the "
                                    "episode before)")
        except PredictorFault as fault:
            return problems + [fault.detail]
    if not _same(*answers):
        problems.append(f"two instances fitted alike under seed {seed} answer differently (draw every random "
                        "number from task.seed)")
    return problems


def assert_predictor(cls, model: TaskModel, spec: str, seed: int = 0) -> None:
    """BadInput naming the predictor and each violation, if it does not meet the interface."""
    problems = check_predictor(cls, model, seed)
    if problems:
        raise BadInput(f"predictor {spec}", [Problem("", "a predictor that meets the interface "
                                                         "(docs/predictors.md)", p) for p in problems])


def _follow(predictor, task, episodes, name: str) -> list[np.ndarray]:
    out = []
    session = Session(predictor, task.n_actions, name)
    for e, episode in enumerate(episodes):
        session.reset()
        for k, seen in enumerate(episode):
            try:
                session.observe(seen.state, seen.action, seen.time)
                out.append(session.predict())
            except PredictorFault as fault:
                raise PredictorFault(name, f"{fault.detail} (episode {e}, after observation {k}: state "
                                           f"{seen.state}, action {seen.action})") from None
    return out


def _same(a: list[np.ndarray], b: list[np.ndarray]) -> bool:
    return len(a) == len(b) and all(np.allclose(x, y, rtol=0, atol=1e-9) for x, y in zip(a, b))
