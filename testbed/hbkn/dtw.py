"""Arm-behaviour recognition by dynamic time warping (Section III, after [18]).

"The robot behavior with the minimum final DTW distance (FDTW), that is, the most similar one,
is recognized as the human behavior." A query trajectory (positions over time, length x dims)
is compared with every template of the robot's behaviour set; the label of the closest
template wins.

The DTW here is the classic one with squared Euclidean local cost, reported as the square
root of the accumulated cost (the same definition as dtaidistance's `dtw_ndim.distance`, so
both backends agree to rounding):

    D[0, 0] = 0,  D[i, 0] = D[0, j] = inf
    D[i, j] = |a_i - b_j|^2 + min(D[i-1, j], D[i, j-1], D[i-1, j-1])
    FDTW(a, b) = sqrt(D[n, m])

Two backends, selectable with `backend=`:
- "numpy": our own, exact, vectorised along anti-diagonals (cells with i + j = k depend only
  on diagonals k-1 and k-2) and batched over all templates of a query at once;
- "dtaidistance": the library's C `dtw_ndim.distance_fast` (float64, C-contiguous inputs);
- "auto" (default): dtaidistance when its C extension loads, else numpy.

The Sakoe-Chiba window (Sakoe & Chiba 1978) restricts the path to cells with |i - j| <= r
(widened by the length difference when the lengths differ); `radius=None` is unconstrained.

Before comparison every trajectory is prepared by one of the normalisations of
`testbed.hbkn.normalisation`; `testbed.hbkn.recognizer.DTWRecognizer` recognises with it.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import Literal

import numpy as np

from testbed.errors import BadInput, Problem
from testbed.hbkn.normalisation import as_trajectory, fill_dropouts
from testbed.hbkn.normalisation import start_extent as normalise

__all__ = [
    "BACKENDS", "Backend", "as_trajectory", "band_limits", "band_radius",
    "dtaidistance_available", "dtw_distance", "dtw_distance_fast", "dtw_distance_numpy", "dtw_distances",
    "dtw_distances_numpy", "dtw_matrix_fast", "fill_dropouts", "normalise", "parse_window", "resolve_backend",
]

Backend = Literal["auto", "numpy", "dtaidistance"]
BACKENDS: tuple[str, ...] = ("auto", "numpy", "dtaidistance")


# --------------------------------------------------------------------------------------------
# the Sakoe-Chiba window
# --------------------------------------------------------------------------------------------
def parse_window(value, source: str = "window") -> float | str | None:
    """A window in percent of the series length (0 to 100), None or "full" for an
    unconstrained warping path, or "auto" (learn it)."""
    if value is None or value in ("full", "auto"):
        return None if value in (None, "full") else "auto"
    try:
        percent = float(value)
    except (TypeError, ValueError):
        raise BadInput(source, Problem("", "auto, full, or a percentage of the series length from 0 to 100", repr(value))) from None
    if not np.isfinite(percent) or not 0.0 <= percent <= 100.0:
        raise BadInput(source, Problem("", "a percentage of the series length from 0 to 100 (or auto, full)", repr(value)))
    return percent


def band_radius(percent: float | None, length: int) -> int | None:
    """The Sakoe-Chiba band's radius in samples for a window of `percent` % of `length`:
    ceil(percent / 100 * length), the UCR archive's reading of a percentage (its OSULeaf
    figure, w = 7 % of 427 samples, is a band of 30); None (no band) for an unconstrained
    path. A pair of unequal lengths gets the band widened by their difference
    (`band_limits`)."""
    if percent is None:
        return None
    return int(np.ceil(percent / 100.0 * length - 1e-9))


def band_limits(n: int, m: int, radius: int) -> tuple[int, int]:
    """Cells (i, j) of an n x m DTW matrix (0-based) inside the band: lo <= j - i <= hi.

    The band of radius r around the diagonal, widened on one side by the length difference
    so that the end cell (n-1, m-1) stays inside: dtaidistance's `window = r + 1`."""
    return -(radius + max(0, n - m)), radius + max(0, m - n)


# --------------------------------------------------------------------------------------------
# DTW
# --------------------------------------------------------------------------------------------
@lru_cache(maxsize=1)
def dtaidistance_available() -> bool:
    """True when dtaidistance's C extension loads (the fast backend exists)."""
    import importlib

    try:  # dtaidistance sets its own `dtw_cc` to None when the extension is missing: import the module
        importlib.import_module("dtaidistance.dtw_cc")
        importlib.import_module("dtaidistance.dtw_ndim")
    except Exception:  # any import failure just means: not available
        return False
    return True


def resolve_backend(backend: str) -> str:
    if backend not in BACKENDS:
        raise BadInput("backend", Problem("backend", f"one of {', '.join(BACKENDS)}", repr(backend)))
    if backend == "auto":
        return "dtaidistance" if dtaidistance_available() else "numpy"
    if backend == "dtaidistance" and not dtaidistance_available():
        raise BadInput("backend", Problem("backend", "numpy or auto: dtaidistance's C extension is not available", "dtaidistance"))
    return backend


def dtw_distances_numpy(query: np.ndarray, templates: Sequence[np.ndarray], radius: int | None = None) -> np.ndarray:
    """FDTW of `query` (n x d) to each template (m_k x d), all templates in one batch.

    Templates are zero-padded to the longest; a padded cell (i, j > m_k) is never an
    ancestor of a real cell (i', j' <= m_k), so each D[n, m_k] is exact. Cells outside a
    template's Sakoe-Chiba band (`band_limits`, when `radius` is not None) cost inf. Working
    per anti-diagonal k = i + j, with the diagonal stored by row index i:

        cur[i] = cost(i, k - i) + min(prev1[i - 1], prev1[i], prev2[i - 1])

    (prev1[i-1] = D[i-1, j], prev1[i] = D[i, j-1], prev2[i-1] = D[i-1, j-1]).
    """
    n, dims = query.shape
    lengths = np.array([t.shape[0] for t in templates])
    big = int(lengths.max())
    k_count = len(templates)
    padded = np.zeros((k_count, big, dims))
    for k, t in enumerate(templates):
        padded[k, : t.shape[0]] = t
    # cost[k, i, j] = |q_i - t_j|^2, with an inf border at i = 0 and j = 0 (1-based cells)
    cost = np.full((k_count, n + 1, big + 1), np.inf)
    inner = cost[:, 1:, 1:]
    inner[...] = 0.0
    for d in range(dims):  # |q_i - t_j|^2 summed one dimension at a time: exact, no cancellation
        step = query[None, :, d, None] - padded[:, None, :, d]
        step *= step
        inner += step
    if radius is not None:
        offset = np.arange(big)[None, :] - np.arange(n)[:, None]  # j - i
        for k, m in enumerate(lengths.tolist()):
            lo, hi = band_limits(n, m, radius)
            inner[k][(offset < lo) | (offset > hi)] = np.inf
    # skew: diag[k, s, i] = cost[k, i, s - i]
    rows = np.arange(n + 1)
    sums = np.arange(n + big + 1)[:, None]
    cols = sums - rows
    inside = (cols >= 0) & (cols <= big)
    diag = np.where(inside[None], cost[:, np.broadcast_to(rows, cols.shape), np.clip(cols, 0, big)], np.inf)

    prev2 = np.full((k_count, n + 1), np.inf)
    prev2[:, 0] = 0.0  # diagonal 0: D[0, 0]
    prev1 = np.full((k_count, n + 1), np.inf)  # diagonal 1: D[0, 1], D[1, 0]
    out = np.empty(k_count)
    finishing: dict[int, list[int]] = {}
    for k, m in enumerate(lengths.tolist()):
        finishing.setdefault(n + m, []).append(k)
    cur = np.empty((k_count, n + 1))
    for s in range(2, n + big + 1):
        cur[:, 0] = np.inf  # D[0, s] (the buffers rotate, so set it every time)
        body = cur[:, 1:]
        np.minimum(prev1[:, :-1], prev1[:, 1:], out=body)
        np.minimum(body, prev2[:, :-1], out=body)
        body += diag[:, s, 1:]
        done = finishing.get(s)
        if done is not None:
            out[done] = cur[done, n]
        prev2, prev1, cur = prev1, cur, prev2
    return np.sqrt(out)


@lru_cache(maxsize=1)
def _c_distance():
    """dtaidistance's C `distance_ndim` and its keyword defaults, as `dtw_ndim.distance_fast`
    passes them (built once: the Python wrapper's per-call checks cost about as much as a
    short DTW, and the leave-one-out search makes thousands of calls)."""
    from dtaidistance import dtw_cc
    from dtaidistance.dtw import DTWSettings

    return dtw_cc.distance_ndim, DTWSettings(use_ndim=True).c_kwargs()


def dtw_distance_fast(a: np.ndarray, b: np.ndarray, radius: int | None = None, max_dist: float | None = None) -> float:
    """FDTW by dtaidistance's C DTW (`dtw_ndim.distance_fast`; inputs float64, C-contiguous).

    Its `window` counts the diagonal as 1 (and 0 means unconstrained), so a band of radius r
    is `window = r + 1`. With `max_dist` it abandons early: inf once the distance is sure to
    exceed `max_dist`, the exact distance otherwise."""
    distance, defaults = _c_distance()
    a, b = np.ascontiguousarray(a, dtype=np.float64), np.ascontiguousarray(b, dtype=np.float64)
    return float(distance(a, b, **{**defaults, "window": 0 if radius is None else radius + 1,
                                   "max_dist": 0 if max_dist is None else max_dist}))


def dtw_matrix_fast(series: Sequence[np.ndarray], radius: int | None = None, parallel: bool = False) -> np.ndarray:
    """FDTW of every pair of `series` (each length x d, lengths may differ) in one call of
    dtaidistance's C `dtw_ndim.distance_matrix_fast`: a symmetric matrix, zero diagonal."""
    from dtaidistance import dtw_ndim

    arrays = [np.ascontiguousarray(s, dtype=np.float64) for s in series]
    window = None if radius is None else radius + 1
    return np.asarray(dtw_ndim.distance_matrix_fast(arrays, window=window, parallel=parallel), dtype=np.float64)


def dtw_distance_numpy(a, b, radius: int | None = None) -> float:
    """FDTW of two trajectories with our own numpy DTW."""
    a = as_trajectory(a, "a")
    b = as_trajectory(b, "b")
    _same_dims(a, b)
    return float(dtw_distances_numpy(a, [b], radius)[0])


def dtw_distance(a, b, backend: Backend = "auto", radius: int | None = None) -> float:
    """FDTW of two trajectories with the chosen backend (`radius`: Sakoe-Chiba band, None
    for none)."""
    a = as_trajectory(a, "a")
    b = as_trajectory(b, "b")
    _same_dims(a, b)
    _check_radius(radius)
    if resolve_backend(backend) == "dtaidistance":
        return dtw_distance_fast(a, b, radius)
    return float(dtw_distances_numpy(a, [b], radius)[0])


def dtw_distances(query, templates: Sequence, backend: Backend = "auto", radius: int | None = None) -> np.ndarray:
    """FDTW of one query to many templates."""
    q = as_trajectory(query, "query")
    ts = [as_trajectory(t, f"templates[{i}]") for i, t in enumerate(templates)]
    for t in ts:
        _same_dims(q, t)
    _check_radius(radius)
    if resolve_backend(backend) == "dtaidistance":
        return np.array([dtw_distance_fast(q, t, radius) for t in ts])
    return dtw_distances_numpy(q, ts, radius)


def _check_radius(radius) -> None:
    if radius is not None and (not isinstance(radius, (int, np.integer)) or radius < 0):
        raise BadInput("radius", Problem("", "None or a whole number of samples >= 0", repr(radius)))


def _same_dims(a: np.ndarray, b: np.ndarray) -> None:
    if a.shape[1] != b.shape[1]:
        raise BadInput("trajectories", Problem("dims", f"the same number of dimensions ({a.shape[1]})", str(b.shape[1])))
