"""Training the two gesture CNNs on rendered hand frames, and scoring them on fresh ones.

Stochastic back-propagation (the paper's word; here mini-batch SGD with momentum) on the
calibrated 50 x 50 crops, with small random shifts and turns of each crop as augmentation.
Deterministic: torch's and numpy's generators are seeded, one thread.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from testbed.perception.gesture_cnn import GESTURES, GestureCNN, predict

EPOCHS = 40
BATCH = 32
LEARNING_RATE = 0.02
MOMENTUM = 0.9


@dataclass(frozen=True)
class Dataset:
    crops: np.ndarray  # (N, 50, 50) float32
    labels: np.ndarray  # (N,) int
    missing: int  # samples where the pipeline found no hand

    @classmethod
    def from_samples(cls, samples) -> Dataset:
        kept = [s for s in samples if s.crop is not None]
        crops = np.array([s.crop for s in kept], dtype=np.float32).reshape(-1, 50, 50)
        return cls(crops, np.array([s.label for s in kept], dtype=np.int64), len(samples) - len(kept))


def shift_and_turn(batch: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
    """Random shifts of up to 2 pixels and turns of up to 6 degrees."""
    n = batch.shape[0]
    angle = (torch.rand(n, generator=generator) - 0.5) * 2 * np.radians(6)
    shift = (torch.rand(n, 2, generator=generator) - 0.5) * 2 * (2 / 25)
    cos, sin = torch.cos(angle), torch.sin(angle)
    theta = torch.stack([torch.stack([cos, -sin, shift[:, 0]], 1), torch.stack([sin, cos, shift[:, 1]], 1)], 1)
    grid = nn.functional.affine_grid(theta, batch.shape, align_corners=False)
    return nn.functional.grid_sample(batch, grid, align_corners=False, padding_mode="zeros")


def train(data: Dataset, fixed_c2: bool, seed: int, epochs: int = EPOCHS, progress=None,
          augment=shift_and_turn, build=None) -> GestureCNN:
    """Train a network on `data`. `augment(batch, generator)`: each batch's augmentation;
    `build()`: an untrained network of another shape (called after the seed is set)."""
    torch.manual_seed(seed)
    torch.set_num_threads(1)
    generator = torch.Generator().manual_seed(seed)
    model = GestureCNN(fixed_c2=fixed_c2) if build is None else build()
    optimiser = torch.optim.SGD(model.parameters(), lr=LEARNING_RATE, momentum=MOMENTUM)
    schedule = torch.optim.lr_scheduler.CosineAnnealingLR(optimiser, epochs)
    x = torch.from_numpy(data.crops[:, None])
    y = torch.from_numpy(data.labels)
    loss_fn = nn.CrossEntropyLoss()
    for _ in range(epochs):
        model.train()
        order = torch.randperm(len(x), generator=generator)
        for start in range(0, len(x), BATCH):
            idx = order[start:start + BATCH]
            optimiser.zero_grad()
            loss = loss_fn(model(augment(x[idx], generator)), y[idx])
            loss.backward()
            optimiser.step()
        schedule.step()
        if progress is not None:
            progress(1)
    model.eval()
    return model


@dataclass(frozen=True)
class Score:
    accuracy: float
    per_class: dict[str, float]
    confusion: list[list[int]]  # rows: true gesture, columns: predicted
    n: int

    def as_dict(self) -> dict:
        return {"accuracy": self.accuracy, "per_class": self.per_class, "confusion": self.confusion, "n": self.n}


def score(model: GestureCNN, data: Dataset, missing_as_wrong: bool = True) -> Score:
    """Accuracy over the samples (a sample whose hand the pipeline missed counts as wrong)."""
    k = len(GESTURES)
    confusion = np.zeros((k, k), dtype=int)
    if len(data.labels):
        predicted, _ = predict(model, data.crops)
        for t, q in zip(data.labels, predicted):
            confusion[t, q] += 1
    total = len(data.labels) + (data.missing if missing_as_wrong else 0)
    correct = int(np.trace(confusion))
    per_class = {g: (float(confusion[i, i] / confusion[i].sum()) if confusion[i].sum() else float("nan"))
                 for i, g in enumerate(GESTURES)}
    return Score(correct / total if total else float("nan"), per_class, confusion.tolist(), total)
