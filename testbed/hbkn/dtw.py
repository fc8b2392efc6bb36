"""Arm-behaviour recognition by dynamic time warping (Section III, after [18]).

"The robot behavior with the minimum final DTW distance (FDTW), that is, the most similar one,
is recognized as the human behavior." A query trajectory (positions over time, length x dims)
is compared with every template of the robot's behaviour set; the label of the closest
template wins.

The DTW here is the classic unconstrained one with squared Euclidean local cost, reported as
the square root of the accumulated cost (the same definition as dtaidistance's
`dtw_ndim.distance`, so both backends agree to rounding):

    D[0, 0] = 0,  D[i, 0] = D[0, j] = inf
    D[i, j] = |a_i - b_j|^2 + min(D[i-1, j], D[i, j-1], D[i-1, j-1])
    FDTW(a, b) = sqrt(D[n, m])

Two backends, selectable with `backend=`:
- "numpy": our own, exact, vectorised along anti-diagonals (cells with i + j = k depend only
  on diagonals k-1 and k-2) and batched over all templates of a query at once;
- "dtaidistance": the library's C `dtw_ndim.distance_fast` (float64, C-contiguous inputs);
- "auto" (default): dtaidistance when its C extension loads, else numpy.

Before comparison every trajectory goes through `normalise` (see there) unless the
recogniser is built with `normalise=False`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np

from testbed.errors import BadInput, Problem

Backend = Literal["auto", "numpy", "dtaidistance"]
BACKENDS: tuple[str, ...] = ("auto", "numpy", "dtaidistance")


# --------------------------------------------------------------------------------------------
# inputs
# --------------------------------------------------------------------------------------------
def as_trajectory(x, source: str = "trajectory", allow_nan: bool = False) -> np.ndarray:
    """A (length, dims) float64 C-contiguous array; a 1-D input is one dimension."""
    try:
        arr = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        raise BadInput(source, Problem("", "a numeric array of shape length x dims", type(x).__name__)) from None
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim != 2 or arr.shape[0] < 1 or arr.shape[1] < 1:
        raise BadInput(source, Problem("shape", "length x dims with length >= 1 and dims >= 1", str(arr.shape)))
    bad = ~np.isfinite(arr)
    if allow_nan:
        bad &= ~np.isnan(arr)
    if bad.any():
        raise BadInput(source, Problem("values", "finite numbers" + (" (NaN marks a dropout)" if allow_nan else ""), "inf or NaN"))
    return np.ascontiguousarray(arr)


def fill_dropouts(x, source: str = "trajectory") -> np.ndarray:
    """Rows with any NaN are dropouts: interior ones are interpolated linearly in time (per
    dimension), leading and trailing ones are cut off."""
    arr = as_trajectory(x, source, allow_nan=True)
    valid = ~np.isnan(arr).any(axis=1)
    if not valid.any():
        raise BadInput(source, Problem("values", "at least one sample without NaN", "all NaN"))
    if valid.all():
        return arr
    t = np.arange(len(arr))
    first, last = np.flatnonzero(valid)[[0, -1]]
    filled = np.empty_like(arr)
    for d in range(arr.shape[1]):
        filled[:, d] = np.interp(t, t[valid], arr[valid, d])
    return np.ascontiguousarray(filled[first : last + 1])


def normalise(x, source: str = "trajectory") -> np.ndarray:
    """Make a trajectory comparable across where and how large the human moved.

    1. dropouts (NaN rows) filled as in `fill_dropouts`;
    2. the start point subtracted: every behaviour starts at the origin, so the hand's rest
       position (and the camera's offset) does not count;
    3. divided by the largest distance from the start: the gesture's extent becomes 1, so a
       short arm, or a human further from the camera, gives the same shape.
    A trajectory that never leaves its start point is left unscaled (all zeros).
    Time is not resampled: absorbing speed differences is what DTW is for.
    """
    arr = fill_dropouts(x, source)
    arr = arr - arr[0]
    extent = float(np.sqrt((arr**2).sum(axis=1)).max())
    if extent > 1e-12:
        arr = arr / extent
    return np.ascontiguousarray(arr)


# --------------------------------------------------------------------------------------------
# DTW
# --------------------------------------------------------------------------------------------
@lru_cache(maxsize=1)
def dtaidistance_available() -> bool:
    """True when dtaidistance's C extension loads (the fast backend exists)."""
    try:
        from dtaidistance import (
            dtw_cc,  # noqa: F401
            dtw_ndim,  # noqa: F401
        )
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


def dtw_distances_numpy(query: np.ndarray, templates: Sequence[np.ndarray]) -> np.ndarray:
    """FDTW of `query` (n x d) to each template (m_k x d), all templates in one batch.

    Templates are zero-padded to the longest; a padded cell (i, j > m_k) is never an
    ancestor of a real cell (i', j' <= m_k), so each D[n, m_k] is exact. Working per
    anti-diagonal k = i + j, with the diagonal stored by row index i:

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


def dtw_distance_numpy(a, b) -> float:
    """FDTW of two trajectories with our own numpy DTW."""
    a = as_trajectory(a, "a")
    b = as_trajectory(b, "b")
    _same_dims(a, b)
    return float(dtw_distances_numpy(a, [b])[0])


def dtw_distance(a, b, backend: Backend = "auto") -> float:
    """FDTW of two trajectories with the chosen backend."""
    a = as_trajectory(a, "a")
    b = as_trajectory(b, "b")
    _same_dims(a, b)
    if resolve_backend(backend) == "dtaidistance":
        from dtaidistance import dtw_ndim

        return float(dtw_ndim.distance_fast(a, b))
    return float(dtw_distances_numpy(a, [b])[0])


def dtw_distances(query, templates: Sequence, backend: Backend = "auto") -> np.ndarray:
    """FDTW of one query to many templates."""
    q = as_trajectory(query, "query")
    ts = [as_trajectory(t, f"templates[{i}]") for i, t in enumerate(templates)]
    for t in ts:
        _same_dims(q, t)
    if resolve_backend(backend) == "dtaidistance":
        from dtaidistance import dtw_ndim

        return np.array([dtw_ndim.distance_fast(q, t) for t in ts])
    return dtw_distances_numpy(q, ts)


def _same_dims(a: np.ndarray, b: np.ndarray) -> None:
    if a.shape[1] != b.shape[1]:
        raise BadInput("trajectories", Problem("dims", f"the same number of dimensions ({a.shape[1]})", str(b.shape[1])))


# --------------------------------------------------------------------------------------------
# recognition
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Template:
    """One example of a behaviour: its label and trajectory (length x dims)."""

    label: str
    trajectory: np.ndarray


@dataclass(frozen=True)
class Recognition:
    """The recognised label, its FDTW, and the best FDTW of every label."""

    label: str
    distance: float
    by_label: dict[str, float]


class DTWRecognizer:
    """The human arm behaviour recognition module: least final DTW distance wins.

    Several templates per label are allowed; a label's distance is its closest template's.
    Ties go to the template listed first (deterministic).
    """

    def __init__(self, templates: Sequence[Template], backend: Backend = "auto", normalise: bool = True):
        if not templates:
            raise BadInput("templates", Problem("", "at least one template"))
        self.backend = resolve_backend(backend)
        self.normalised = normalise
        prepared = [self._prepare(t.trajectory, f"templates[{i}] ({t.label})") for i, t in enumerate(templates)]
        dims = {p.shape[1] for p in prepared}
        if len(dims) != 1:
            raise BadInput("templates", Problem("dims", "every template with the same number of dimensions", str(sorted(dims))))
        self.dims = dims.pop()
        self.labels = tuple(str(t.label) for t in templates)
        self._trajectories = prepared

    def _prepare(self, x, source: str) -> np.ndarray:
        return normalise(x, source) if self.normalised else fill_dropouts(x, source)

    def distances(self, query, source: str = "query") -> np.ndarray:
        """FDTW of the (prepared) query to every template, in template order."""
        q = self._prepare(query, source)
        if q.shape[1] != self.dims:
            raise BadInput(source, Problem("dims", f"{self.dims} dimensions like the templates", str(q.shape[1])))
        return dtw_distances(q, self._trajectories, self.backend)

    def recognise(self, query, source: str = "query") -> Recognition:
        d = self.distances(query, source)
        best = int(np.argmin(d))
        by_label: dict[str, float] = {}
        for label, value in zip(self.labels, d):
            by_label[label] = min(by_label.get(label, np.inf), float(value))
        return Recognition(self.labels[best], float(d[best]), by_label)
