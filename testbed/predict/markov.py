"""`markov`: an n-gram over the human's past actions, with back-off.

The next action is predicted from the last `ORDER - 1` actions of the episode: counted over
the demonstrations, P(a | the last k actions) for the longest context that was seen at least
`MIN_COUNT` times, backing off to shorter ones down to the actions' overall frequencies (k =
0). Every count is smoothed by `ALPHA`, and the distribution is restricted to the actions the
model makes possible in the current state (the one thing it knows of the model). It reads no
state: a human who is off the plan but repeats its action sequence is predicted as if on it.
"""

from __future__ import annotations

from collections import Counter, defaultdict
from collections.abc import Sequence

import numpy as np

from testbed.predict.interface import Episode, Predictor, PredictorTask

ORDER = 3  # a trigram: two actions of context
MIN_COUNT = 2  # a context seen fewer times backs off to a shorter one
ALPHA = 0.1  # additive smoothing of every count


class MarkovPredictor(Predictor):
    name = "markov"

    def __init__(self, order: int = ORDER) -> None:
        self.order = order

    def fit(self, task: PredictorTask, episodes: Sequence[Episode]) -> None:
        self.task = task
        self.counts: dict[tuple[int, ...], Counter] = defaultdict(Counter)
        for episode in episodes:
            past: list[int] = []
            for seen in episode:
                if seen.action is None:
                    continue
                for k in range(min(len(past), self.order - 1) + 1):
                    self.counts[tuple(past[len(past) - k:])][seen.action] += 1
                past.append(seen.action)
        self.reset()

    def reset(self) -> None:
        self.state: int | None = None
        self.past: list[int] = []

    def observe(self, state: int, action: int | None, time: float) -> None:
        self.state = state
        if action is not None:
            self.past.append(action)

    def predict(self) -> np.ndarray:
        possible = self.task.available(self.state)
        counts = Counter()
        for k in range(min(len(self.past), self.order - 1), -1, -1):
            context = tuple(self.past[len(self.past) - k:])
            found = self.counts.get(context)
            if found and sum(found[a] for a in np.nonzero(possible)[0]) >= MIN_COUNT:
                counts = found
                break
        p = np.array([counts[a] + ALPHA for a in range(self.task.n_actions)], float) * possible
        return p / p.sum()
