"""Next-action prediction, held out: how well a predictor says what the human does next.

The recorded trials of a demonstrated task are split into `folds` by trial (a seeded
permutation of the trials, dealt round); for each fold the predictor is fitted on the others
and follows each held-out episode: at every step, before the step is observed, it is asked for
the next action. Per episode: the steps, how many times the step taken was the most likely
action (top-1), among the three most likely (top-3; actions that tie share the places they
tie for, `hit`), and the sum of -log P(the step taken),
each probability floored at `NLL_FLOOR` so that a certain miss costs -log(1e-6) = 13.8 nats,
not infinity.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from testbed.predict.interface import Episode
from testbed.predict.session import Session

#: The least probability a step taken is scored with: -log(NLL_FLOOR) = 13.8 nats at most a step.
NLL_FLOOR = 1e-6
TOP = 3


def folds_of(n_episodes: int, folds: int, seed: int) -> list[list[int]]:
    """Which episodes each fold holds out: a seeded permutation of the trials, dealt round."""
    order = np.random.default_rng(seed).permutation(n_episodes).tolist()
    k = max(1, min(folds, n_episodes))
    return [sorted(order[i::k]) for i in range(k)]


def hit(p: np.ndarray, action: int, k: int) -> float:
    """Whether `action` is among the `k` most likely, tied actions sharing the places they tie
    for (the chance of it under a random tie-break): a uniform answer over 3 possible actions
    scores 1/3 at top-1, not 1 for whichever comes first."""
    above = int((p > p[action]).sum())
    tied = int((p == p[action]).sum())  # itself included
    return float(min(1.0, max(0, k - above) / tied))


def score_episode(session: Session, episode: Episode) -> dict:
    """Follow one held-out episode; its steps, top-1 and top-3 hits, and the sum of each step's
    NLL (nats) and of its square (for the interval)."""
    session.reset()
    steps = 0
    top1 = top3 = nll = nll_sq = 0.0
    for k, seen in enumerate(episode):
        if k and seen.action is not None:
            p = session.predict()
            steps += 1
            top1 += hit(p, seen.action, 1)
            top3 += hit(p, seen.action, TOP)
            cost = -math.log(max(float(p[seen.action]), NLL_FLOOR))
            nll += cost
            nll_sq += cost * cost
        session.observe(seen.state, seen.action, seen.time)
    return {"steps": steps, "top1": round(top1, 9), "top3": round(top3, 9), "nll": round(nll, 9),
            "nll_sq": round(nll_sq, 9)}


def score_episodes(session: Session, episodes: Sequence[Episode], trials: Sequence[int]) -> list[dict]:
    return [{"trial": int(t), **score_episode(session, episodes[t])} for t in trials]
