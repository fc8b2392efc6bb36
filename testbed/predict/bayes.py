"""`bayes`: Bayesian inverse planning over the demonstrated goals and plans.

After Baker, Saxe and Tenenbaum (2009), "Action understanding as inverse planning": the
human is taken to be a noisy-rational planner with an unknown intention, the observer holds
a posterior over intentions, updates it by Bayes' rule with each action seen, and predicts
the next action as the posterior mixture of what each intention would do.

Hypotheses (`Hypothesis`), from the task's demonstrated tasks (`PredictorTask.goals`,
`.plans`, this task's first):

- **goal g** (each distinct demonstrated goal): a Boltzmann-rational human,
  P(a | s, g) proportional to exp(beta * Q_g(s, a)) over the actions possible in s (their
  eq. 1), with Q_g(s, a) = -(1 + d_g(s')) for every action but stop (one step, then the
  fewest steps d_g from its effect s' to a goal state, through the model's successor table:
  `SymbolicTask.distances`), and for stop 0 at a goal state; stopping anywhere else never
  reaches the goal, and is worth what an unreachable goal is worth, -(1 + UNREACHABLE x S)
  (S the number of states, more than any finite distance). A self-loop that is not stop
  (a second spoonful) costs its one step.
- **plan p** (each distinct demonstrated plan): the human does the plan's action with
  probability `follow` where the plan passes the state, and otherwise (and everywhere off
  the plan) is goal-directed toward the plan's goal as above.

Every hypothesis' policy is mixed with a lapse (`LAPSE`: a uniformly drawn possible action),
so no possible action is impossible under any hypothesis and one odd step never zeroes a
posterior. An observed action the model says is impossible in the state before it (a
misread) says nothing about the intention and leaves the posterior as it was; so does an
observation no action explains (action None).

`fit` sets beta and `follow` by maximum likelihood over the grids `BETAS` x `FOLLOWS`, each
episode explained by the mixture of hypotheses (Baker et al.'s model with one intention per
episode); for each pair the prior over hypotheses is the mixture weights fitted by EM
(`EM_ITERATIONS`), each hypothesis' weight smoothed by `PRIOR_PSEUDOCOUNT` (a Dirichlet
prior), so that an intention the training episodes never show keeps some mass. It draws
nothing at random: the same episodes give the same predictor whatever the seed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise

import numpy as np

from testbed.predict.interface import Episode, Predictor, PredictorTask
from testbed.predict.task_view import symbolic_task

#: The grid of Boltzmann rationalities beta that `fit` chooses from (maximum likelihood).
BETAS = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0)
#: The grid of plan-following probabilities (a plan hypothesis' action where its plan passes).
FOLLOWS = (0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95)
#: The rate at which a human of any intention does a uniformly drawn possible action.
LAPSE = 0.01
#: Pseudo-episodes each hypothesis' prior weight gets (Dirichlet smoothing of the EM weights).
PRIOR_PSEUDOCOUNT = 1.0
#: EM iterations of the mixture weights, per grid point.
EM_ITERATIONS = 50
#: Q of stop off the goal and of an action whose effect cannot reach it, in units of the
#: number of states: -(1 + UNREACHABLE x S), below every finite distance.
UNREACHABLE = 1.0
#: Unfitted defaults (a predictor fitted on no episodes).
BETA, FOLLOW = 2.0, 0.9


@dataclass(frozen=True)
class Hypothesis:
    """One intention the human may hold: `kind` "goal" or "plan", `index` into the task's
    `goals` or `plans` (the first demonstrated task that has it), and the goal it reaches."""

    kind: str
    index: int
    goal: frozenset[int]

    @property
    def label(self) -> str:
        return f"{self.kind}[{self.index}]"


def hypotheses_of(task: PredictorTask) -> tuple[Hypothesis, ...]:
    """Each distinct demonstrated goal, then each distinct demonstrated plan (with its task's goal)."""
    goals = task.goals or (task.goal,)
    plans = task.plans or ((task.plan,) if task.plan else ())
    out: list[Hypothesis] = []
    for k, g in enumerate(goals):
        if all(h.goal != g for h in out):
            out.append(Hypothesis("goal", k, frozenset(g)))
    seen: list[tuple[int, ...]] = []
    for k, p in enumerate(plans):
        if p and p not in seen:
            seen.append(p)
            out.append(Hypothesis("plan", k, frozenset(goals[k] if k < len(goals) else task.goal)))
    return tuple(out)


def q_values(task: PredictorTask, distance: np.ndarray, goal: frozenset[int]) -> np.ndarray:
    """S x A: Q_g(s, a) = -(1 + d_g(s')) for a move, stop 0 at a goal state, -(1 + cap) where the
    goal cannot be reached (or the human stops short of it); -inf for impossible actions."""
    cap = UNREACHABLE * task.n_states
    d = np.minimum(distance, cap)
    succ = task.successor
    q = -(1.0 + d[np.maximum(succ, 0)])
    at_goal = np.zeros(task.n_states, bool)
    at_goal[list(goal)] = True
    q[:, task.stop] = np.where(at_goal, 0.0, -(1.0 + cap))
    return np.where(succ >= 0, q, -np.inf)


def boltzmann(q: np.ndarray, beta: float) -> np.ndarray:
    """S x A: P(a | s) proportional to exp(beta Q(s, a)) over the possible actions (eq. 1 of
    Baker et al.); a state with no possible action gets none."""
    z = beta * q
    top = np.max(z, axis=1, keepdims=True)
    top = np.where(np.isfinite(top), top, 0.0)
    w = np.exp(z - top)  # exp(-inf) = 0 for impossible actions
    total = w.sum(axis=1, keepdims=True)
    return np.divide(w, total, out=np.zeros_like(w), where=total > 0)


def plan_policy(task: PredictorTask, plan: Sequence[int]) -> dict[int, int]:
    """State -> the plan's action there, walking the plan from the start through the successor table."""
    out: dict[int, int] = {}
    s = task.start
    for a in plan:
        if s < 0 or task.successor[s, a] < 0:
            break
        out.setdefault(s, int(a))
        s = int(task.successor[s, a])
    return out


class BayesPredictor(Predictor):
    """Inverse planning: a posterior over the demonstrated goals and plans, its mixture predicted."""

    name = "bayes"

    def fit(self, task: PredictorTask, episodes: Sequence[Episode]) -> None:
        self.task = task
        self.hypotheses = hypotheses_of(task)
        view = symbolic_task(task)
        distances = {h.goal: view.distances(h.goal) for h in self.hypotheses}
        self._q = [q_values(task, distances[h.goal], h.goal) for h in self.hypotheses]
        self._plans = [plan_policy(task, task.plans[h.index]) if h.kind == "plan" else {} for h in self.hypotheses]
        self._possible = (task.successor >= 0).astype(float)
        n_possible = self._possible.sum(axis=1, keepdims=True)
        self._uniform = np.divide(self._possible, n_possible, out=np.zeros_like(self._possible),
                                  where=n_possible > 0)
        steps = _steps(episodes, task.successor)
        self.beta, self.follow, self.prior = BETA, FOLLOW, _smoothed(np.zeros(len(self.hypotheses)), 0)
        self.log_likelihood = 0.0
        if steps[0].size:
            best = -np.inf
            for beta in BETAS:
                for follow in FOLLOWS:
                    with np.errstate(divide="ignore"):  # impossible actions: log 0, never indexed
                        log_p = np.log(self._policies(beta, follow))  # H x S x A
                    per_episode = _per_episode(log_p, steps, len(episodes))  # E x H
                    prior, total = _mixture_weights(per_episode)
                    if total > best + 1e-12:  # ties: the first of the grid
                        best, self.beta, self.follow, self.prior = total, beta, follow, prior
            self.log_likelihood = float(best)
        self.policies = self._policies(self.beta, self.follow)
        self.reset()

    def _policies(self, beta: float, follow: float) -> np.ndarray:
        """H x S x A: each hypothesis' P(a | s), lapse included."""
        out = np.empty((len(self.hypotheses), *self.task.successor.shape))
        for k, (h, q) in enumerate(zip(self.hypotheses, self._q)):
            pi = boltzmann(q, beta)
            for s, a in self._plans[k].items():
                pi[s] *= 1.0 - follow
                pi[s, a] += follow
            out[k] = (1.0 - LAPSE) * pi + LAPSE * self._uniform
        return out

    def reset(self) -> None:
        self.state: int | None = None
        self.log_posterior = np.log(self.prior)

    def observe(self, state: int, action: int | None, time: float) -> None:
        before = self.state
        if action is not None and before is not None and self.task.successor[before, action] >= 0:
            self.log_posterior = self.log_posterior + np.log(self.policies[:, before, action])  # Bayes' rule
            self.log_posterior -= np.logaddexp.reduce(self.log_posterior)
        self.state = state

    @property
    def posterior(self) -> np.ndarray:
        """P(hypothesis | the episode so far), in the order of `hypotheses`."""
        p = np.exp(self.log_posterior - self.log_posterior.max())
        return p / p.sum()

    def goal_mass(self) -> np.ndarray:
        """For each demonstrated task (the order of `task.goals`): the posterior mass of the
        hypotheses that reach its goal (tasks that share a goal share their mass)."""
        post = self.posterior
        goals = self.task.goals or (self.task.goal,)
        return np.array([sum(p for h, p in zip(self.hypotheses, post) if h.goal == g) for g in goals])

    def plan_mass(self) -> np.ndarray:
        """For each demonstrated task (the order of `task.plans`): the posterior mass of its plan."""
        post = self.posterior
        plans = self.task.plans
        return np.array([sum(p for h, p in zip(self.hypotheses, post)
                             if h.kind == "plan" and plans[h.index] == plan) for plan in plans])

    def predict(self) -> np.ndarray:
        s = self.task.start if self.state is None else self.state
        p = self.posterior @ self.policies[:, s, :]
        return p / p.sum()


def _steps(episodes: Sequence[Episode], successor: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every informative step of the episodes as arrays: (episode, state before, action)."""
    e_, s_, a_ = [], [], []
    for e, episode in enumerate(episodes):
        for before, after in pairwise(episode):
            if after.action is not None and successor[before.state, after.action] >= 0:
                e_.append(e)
                s_.append(before.state)
                a_.append(after.action)
    return np.array(e_, int), np.array(s_, int), np.array(a_, int)


def _per_episode(log_p: np.ndarray, steps, n_episodes: int) -> np.ndarray:
    """E x H: each episode's log-likelihood under each hypothesis."""
    e, s, a = steps
    out = np.zeros((n_episodes, log_p.shape[0]))
    for k in range(log_p.shape[0]):
        out[:, k] = np.bincount(e, weights=log_p[k, s, a], minlength=n_episodes)
    return out


def _smoothed(counts: np.ndarray, n: int) -> np.ndarray:
    return (counts + PRIOR_PSEUDOCOUNT) / (n + PRIOR_PSEUDOCOUNT * len(counts))


def _mixture_weights(per_episode: np.ndarray) -> tuple[np.ndarray, float]:
    """The smoothed mixture weights over hypotheses (EM on the episodes) and the episodes'
    total log-likelihood under them."""
    n, h = per_episode.shape
    prior = np.full(h, 1.0 / h)
    for _ in range(EM_ITERATIONS):
        joint = per_episode + np.log(prior)
        resp = np.exp(joint - np.logaddexp.reduce(joint, axis=1, keepdims=True))
        prior = _smoothed(resp.sum(axis=0), n)
    total = float(np.logaddexp.reduce(per_episode + np.log(prior), axis=1).sum())
    return prior, total
