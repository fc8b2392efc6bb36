"""`gru`: a small recurrent sequence model of the human's next action, trained in torch.

A gated recurrent unit (Cho et al. 2014, "Learning phrase representations using RNN
encoder-decoder") reads the episode one observation at a time: its input at each step is the
one-hot current state and the one-hot action that led there (a start symbol for the first
observation, and for a change no action explains); a linear read-out of its hidden state
(`HIDDEN` units) gives a logit per action. It knows the model only through the actions
possible in the current state: impossible ones are masked out of the softmax, in training
and in prediction, and every possible action keeps at least `FLOOR` (a step the training
episodes never show is unlikely, never impossible).

`fit` trains it on the episodes' steps (the target at each step is the next action; a step
whose action the model calls impossible in its state, a misread, is no target), by cross-
entropy with Adam: `UPDATES` steps on mini-batches of `BATCH` episodes, reshuffled each pass
by a `torch.Generator` seeded from `task.seed`, the weights initialised under
`torch.manual_seed(task.seed)` (inside `torch.random.fork_rng`, so nobody else's random
stream moves). It runs on the CPU, on one thread (`torch.set_num_threads(1)`, restored after:
it must not fight the other work of the machine), with torch's deterministic algorithms on.
The cost is fixed by `UPDATES` and `BATCH`, not by how many episodes there are: about a second
on this machine for 100 episodes of 30 steps (tests/test_predict_models.py measures it).

Prediction runs the trained cell in numpy (float64): no torch call per step, and the same
answer, bit for bit, whatever torch's thread settings. torch is imported inside `fit` only, so
importing this module (or `testbed.predict`) does not load it.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import pairwise

import numpy as np

from testbed.predict.interface import Episode, Predictor, PredictorTask

#: Hidden units of the GRU.
HIDDEN = 32
#: Gradient steps of `fit`, and the episodes in each mini-batch.
UPDATES = 300
BATCH = 16
#: Adam's step size, and the gradient norm each step is clipped to.
LEARNING_RATE = 0.01
CLIP = 1.0
#: The least probability a possible action gets.
FLOOR = 1e-6
#: The logit an impossible action gets in training (finite, so a padded step never gives NaN).
MASKED = -1e4


class GruPredictor(Predictor):
    """A GRU over (state, previous action), its softmax restricted to the possible actions."""

    name = "gru"

    def fit(self, task: PredictorTask, episodes: Sequence[Episode]) -> None:
        import torch

        self.task = task
        self.possible = task.successor >= 0
        self.start_symbol = task.n_actions  # the "previous action" of a first observation
        threads, deterministic = torch.get_num_threads(), torch.are_deterministic_algorithms_enabled()
        torch.set_num_threads(1)
        torch.use_deterministic_algorithms(True)
        try:
            with torch.random.fork_rng(devices=[]):
                torch.manual_seed(task.seed)
                self.weights, self.losses = _train(task, episodes, self.start_symbol)
        finally:
            torch.set_num_threads(threads)
            torch.use_deterministic_algorithms(deterministic)
        self.reset()

    def reset(self) -> None:
        self.state: int | None = None
        self.hidden = np.zeros(HIDDEN)

    def observe(self, state: int, action: int | None, time: float) -> None:
        w = self.weights
        prev = self.start_symbol if action is None else int(action)
        gi = w["w_ih"][:, state] + w["w_ih"][:, self.task.n_states + prev] + w["b_ih"]  # one-hot input
        self.hidden = _gru_cell(gi, self.hidden, w["w_hh"], w["b_hh"])
        self.state = state

    def predict(self) -> np.ndarray:
        if self.state is None:  # nothing seen yet: the start state, before any step
            self.observe(self.task.start, None, 0.0)
        logits = self.weights["w_out"] @ self.hidden + self.weights["b_out"]
        possible = self.possible[self.state]
        z = np.where(possible, logits, -np.inf)
        p = np.exp(z - z[possible].max())
        p = p / p.sum() + FLOOR * possible
        return p / p.sum()


def _gru_cell(gi: np.ndarray, h: np.ndarray, w_hh: np.ndarray, b_hh: np.ndarray) -> np.ndarray:
    """torch.nn.GRU's cell (gates in its order: reset, update, new), given W_ih x + b_ih."""
    gh = w_hh @ h + b_hh
    n = len(h)
    r = 1.0 / (1.0 + np.exp(-(gi[:n] + gh[:n])))
    z = 1.0 / (1.0 + np.exp(-(gi[n:2 * n] + gh[n:2 * n])))
    new = np.tanh(gi[2 * n:] + r * gh[2 * n:])
    return (1.0 - z) * new + z * h


def _sequences(task: PredictorTask, episodes: Sequence[Episode], start_symbol: int):
    """Each episode as (states, previous actions, targets): the target of a step is the next
    observation's action, -1 where there is none or the model calls it impossible there."""
    out = []
    for episode in episodes:
        states, prevs, targets = [], [], []
        for seen, after in pairwise(episode):
            states.append(seen.state)
            prevs.append(start_symbol if seen.action is None else seen.action)
            ok = after.action is not None and task.successor[seen.state, after.action] >= 0
            targets.append(after.action if ok else -1)
        if any(t >= 0 for t in targets):
            out.append((states, prevs, targets))
    return out


def _train(task: PredictorTask, episodes: Sequence[Episode], start_symbol: int):
    """The trained weights (numpy, float64) and the loss of each update."""
    import torch
    from torch import nn

    n_in = task.n_states + task.n_actions + 1
    gru = nn.GRU(n_in, HIDDEN, batch_first=True)
    out = nn.Linear(HIDDEN, task.n_actions)
    sequences = _sequences(task, episodes, start_symbol)
    losses: list[float] = []
    if sequences:
        length = max(len(s) for s, _, _ in sequences)
        n = len(sequences)
        x = torch.zeros(n, length, n_in)
        y = torch.full((n, length), -100, dtype=torch.long)  # cross_entropy's ignore_index
        allowed = torch.ones(n, length, task.n_actions, dtype=torch.bool)
        possible = torch.as_tensor(task.successor >= 0)
        for i, (states, prevs, targets) in enumerate(sequences):
            t = torch.arange(len(states))
            st = torch.as_tensor(states)
            x[i, t, st] = 1.0
            x[i, t, task.n_states + torch.as_tensor(prevs)] = 1.0
            y[i, t] = torch.as_tensor([a if a >= 0 else -100 for a in targets])
            allowed[i, t] = possible[st]
        params = [*gru.parameters(), *out.parameters()]
        optimiser = torch.optim.Adam(params, lr=LEARNING_RATE)
        shuffle = torch.Generator().manual_seed(task.seed)
        order = torch.randperm(n, generator=shuffle)
        cursor = 0
        for _ in range(UPDATES):
            if cursor >= n:
                order, cursor = torch.randperm(n, generator=shuffle), 0
            batch = order[cursor:cursor + BATCH]
            cursor += BATCH
            hidden, _ = gru(x[batch])
            logits = out(hidden).masked_fill(~allowed[batch], MASKED)
            loss = nn.functional.cross_entropy(logits.reshape(-1, task.n_actions), y[batch].reshape(-1),
                                               ignore_index=-100)
            optimiser.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(params, CLIP)
            optimiser.step()
            losses.append(loss.item())

    def arr(t) -> np.ndarray:
        return t.detach().numpy().astype(np.float64)

    weights = {"w_ih": arr(gru.weight_ih_l0), "b_ih": arr(gru.bias_ih_l0), "w_hh": arr(gru.weight_hh_l0),
               "b_hh": arr(gru.bias_hh_l0), "w_out": arr(out.weight), "b_out": arr(out.bias)}
    return weights, losses
