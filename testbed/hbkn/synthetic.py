"""Synthetic hand trajectories for the DTW recogniser's tests and benchmark (seeded, no scene).

Each of the eight behaviours gets a fixed 3-D prototype curve over normalised time s in
[0, 1] (a rough caricature: waving oscillates sideways, pointing reaches and holds, throwing
swings up and forward ...). `sample` draws one performance: a random monotone time warp
(the human is faster here, slower there), a random overall length, a random offset and size,
and Gaussian noise. Every draw takes a `numpy.random.Generator`, so results are reproducible.
"""

from __future__ import annotations

import numpy as np

from testbed.hbkn.constants import BEHAVIOURS


def prototype(label: str, s: np.ndarray) -> np.ndarray:
    """The prototype curve of a behaviour at normalised times `s` (shape len(s) x 3)."""
    s = np.asarray(s, dtype=float)
    bump = np.sin(np.pi * s)  # out and back
    ramp = np.clip(2.0 * s, 0.0, 1.0)  # reach, then hold
    zero = np.zeros_like(s)
    curves = {
        "WB": (0.5 * np.sin(6 * np.pi * s), 0.2 * bump, 0.6 * bump),
        "WO": (0.4 * np.sin(4 * np.pi * s), zero, 0.9 * bump),
        "Po": (0.1 * ramp, 1.0 * ramp, 0.3 * ramp),
        "Tch": (zero, 0.7 * bump, -0.4 * bump),
        "Pu": (zero, 1.0 * s, -0.2 * np.sin(2 * np.pi * s)),
        "Gr": (0.2 * bump, 0.6 * ramp, -0.3 * ramp + 0.6 * np.clip(2 * s - 1, 0, 1)),
        "Re": (0.3 * s, 0.3 * bump, -0.8 * s),
        "Th": (zero, -0.4 * bump + 1.2 * s**2, 0.8 * np.sin(np.pi * np.clip(1.5 * s, 0, 1))),
    }
    if label not in curves:
        raise KeyError(label)
    return np.stack(curves[label], axis=1)


def time_warp(rng: np.random.Generator, length: int, strength: float = 0.3) -> np.ndarray:
    """A random monotone map of `length` samples onto [0, 1] (0 and 1 included)."""
    rates = np.exp(strength * rng.standard_normal(length - 1))
    kernel = np.ones(5) / 5.0
    rates = np.convolve(np.pad(rates, 2, mode="edge"), kernel, mode="valid")
    s = np.concatenate(([0.0], np.cumsum(rates)))
    return s / s[-1]


def sample(
    label: str,
    rng: np.random.Generator,
    length: int | None = None,
    noise: float = 0.02,
    warp: float = 0.3,
    offset: float = 0.5,
    scale: tuple[float, float] = (0.7, 1.3),
) -> np.ndarray:
    """One performance of `label`: time-warped, shifted, scaled and noisy (length x 3)."""
    n = int(length) if length is not None else int(rng.integers(80, 121))
    curve = prototype(label, time_warp(rng, n, warp))
    curve = curve * rng.uniform(*scale) + rng.uniform(-offset, offset, size=3)
    return curve + noise * rng.standard_normal(curve.shape)


def dataset(rng: np.random.Generator, per_label: int, labels=BEHAVIOURS, **kwargs) -> tuple[list[np.ndarray], list[str]]:
    """`per_label` samples of every label, in label order."""
    xs, ys = [], []
    for label in labels:
        for _ in range(per_label):
            xs.append(sample(label, rng, **kwargs))
            ys.append(label)
    return xs, ys
