"""Where a human arm behaviour starts and ends: cut the tracked hands at pauses (Section V.1).

The paper marked the start and end of each behaviour with colour patches "to simplify the
experimental setup"; here the perceiver cuts the tracked palm trajectories where the hands
rest. The human is *moving* at a sample when either palm's speed, measured on a lightly
smoothed track over a short window, is above `speed_threshold`; a *pause* is a run of still
samples lasting at least `min_pause` seconds. Each stretch of motion between pauses that lasts
at least `min_duration` is one behaviour. Shorter stills inside a behaviour (the hold of a
point, the touch of an object, the hand closing on a ball) stay inside it, so `min_pause`
must be longer than those and shorter than the rest the human takes between behaviours.

Dropouts (NaN rows of a marker) are bridged by linear interpolation for the speed; a stretch
where both palms are lost counts as still. The cut trajectories keep their NaN rows: the
recogniser fills them (`dtw.fill_dropouts`) after the cut.

`find_segments` is the offline cut of a whole recording; `PauseSegmenter` the same cut done
online, fed one tracker sample at a time, handing out each behaviour once its closing pause
has lasted `min_pause`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from testbed.errors import BadInput, Problem

SPEED_THRESHOLD = 0.07  # m/s: well above the speed tracker noise gives a resting, smoothed palm
MIN_PAUSE = 1.4  # s: longer than the stills inside a behaviour (a point is held up to ~1.1 s)
MIN_DURATION = 0.6  # s: the shortest behaviour (a release from the hand) lasts about 2 s
SMOOTH = 5  # samples of the centred moving average before differencing
SPEED_SPAN = 0.25  # s over which the displacement is measured


@dataclass(frozen=True)
class Cut:
    """Samples [start, stop) of a recording that hold one behaviour."""

    start: int
    stop: int

    def __len__(self) -> int:
        return self.stop - self.start


def _interpolate(x: np.ndarray) -> np.ndarray:
    """NaN rows filled linearly in time; ends held at the nearest valid row; all-NaN stays."""
    out = x.copy()
    valid = ~np.isnan(x).any(axis=1)
    if valid.all() or not valid.any():
        return out
    t = np.arange(len(x))
    for d in range(x.shape[1]):
        out[:, d] = np.interp(t, t[valid], x[valid, d])
    return out


def _moving_average(x: np.ndarray, window: int) -> np.ndarray:
    if window <= 1 or len(x) == 0:
        return x
    pad = window // 2
    padded = np.pad(x, ((pad, window - 1 - pad), (0, 0)), mode="edge")
    kernel = np.ones(window) / window
    return np.stack([np.convolve(padded[:, d], kernel, mode="valid") for d in range(x.shape[1])], axis=1)


def palm_speed(positions: np.ndarray, dt: float, smooth: int = SMOOTH, span: float = SPEED_SPAN) -> np.ndarray:
    """Speed of one palm (n,), from the displacement over `span` seconds of a smoothed track,
    centred on each sample; NaN where the marker has no data at all."""
    x = np.asarray(positions, dtype=float)
    n = len(x)
    if n == 0:
        return np.zeros(0)
    valid = ~np.isnan(x).any(axis=1)
    if not valid.any():
        return np.full(n, np.nan)
    filled = _moving_average(_interpolate(x), smooth)
    k = max(1, int(round(span / dt)))
    half = k // 2
    ahead = np.clip(np.arange(n) + (k - half), 0, n - 1)
    behind = np.clip(np.arange(n) - half, 0, n - 1)
    steps = ahead - behind
    speed = np.linalg.norm(filled[ahead] - filled[behind], axis=1) / (np.maximum(steps, 1) * dt)
    speed[steps < k] = np.nan  # the window runs off the data: not known yet (counts as still)
    first, last = np.flatnonzero(valid)[[0, -1]]
    speed[:first] = np.nan
    speed[last + 1:] = np.nan
    return speed


def moving_flags(hands: np.ndarray, dt: float, speed_threshold: float = SPEED_THRESHOLD) -> np.ndarray:
    """Per sample: is either palm moving? `hands` is n x 3k (k palms side by side)."""
    hands = np.asarray(hands, dtype=float)
    if hands.ndim == 2 and len(hands) == 0:
        return np.zeros(0, dtype=bool)
    if hands.ndim != 2 or hands.shape[1] % 3 != 0:
        raise BadInput("hands", Problem("shape", "n x 3k (k palms' x y z side by side)", str(hands.shape)))
    speeds = [palm_speed(hands[:, 3 * i: 3 * i + 3], dt) for i in range(hands.shape[1] // 3)]
    stacked = np.nan_to_num(np.stack(speeds, axis=1), nan=0.0)
    return stacked.max(axis=1) >= speed_threshold


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    if len(mask) == 0:
        return []
    edges = np.flatnonzero(np.diff(np.concatenate(([0], mask.astype(np.int8), [0]))))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist()))


@dataclass(frozen=True)
class SegmentParams:
    dt: float = 1.0 / 30.0
    speed_threshold: float = SPEED_THRESHOLD
    min_pause: float = MIN_PAUSE
    min_duration: float = MIN_DURATION

    def __post_init__(self) -> None:
        for name in ("dt", "speed_threshold", "min_pause", "min_duration"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise BadInput("segmentation", Problem(name, "a positive number", repr(value)))


def find_segments(hands: np.ndarray, params: SegmentParams = SegmentParams()) -> tuple[list[Cut], bool]:
    """The behaviours in a recording, and whether the last one has ended.

    Returns the cuts and `open_tail`: True when motion (or a still shorter than `min_pause`)
    runs to the end of the data, i.e. the last behaviour may not be over yet; that last cut
    is then *not* in the list.
    """
    moving = moving_flags(hands, params.dt, params.speed_threshold)
    n = len(moving)
    pause_len = max(1, int(round(params.min_pause / params.dt)))
    min_len = max(1, int(round(params.min_duration / params.dt)))
    # merge motion runs separated by stills shorter than a pause
    groups: list[list[int]] = []
    for start, stop in _runs(moving):
        if groups and start - groups[-1][1] < pause_len:
            groups[-1][1] = stop
        else:
            groups.append([start, stop])
    cuts: list[Cut] = []
    open_tail = False
    for k, (start, stop) in enumerate(groups):
        if k == len(groups) - 1 and n - stop < pause_len:
            open_tail = True
            break
        begin = max(0, start - 1)  # the rest sample the motion left from
        end = min(n, stop + 1)
        if end - begin >= min_len:
            cuts.append(Cut(begin, end))
    return cuts, open_tail


@dataclass
class PauseSegmenter:
    """Online `find_segments`: `push` one tracker sample (the palms' n x 3k row) at a time;
    it returns the behaviours that have just ended, each as (start time, end time, hands)."""

    params: SegmentParams = field(default_factory=SegmentParams)
    keep: float = 30.0  # s of data kept while a behaviour has not ended (a longer one is cut)
    _times: list[float] = field(default_factory=list)
    _rows: list[np.ndarray] = field(default_factory=list)

    @property
    def active(self) -> bool:
        """True while the hands are moving, or have not yet rested `min_pause` since moving."""
        if not self._rows:
            return False
        _, open_tail = find_segments(np.array(self._rows), self.params)
        return open_tail

    def push(self, time: float, row) -> list[tuple[float, float, np.ndarray]]:
        self._times.append(float(time))
        self._rows.append(np.asarray(row, dtype=float).ravel())
        pause_len = max(1, int(round(self.params.min_pause / self.params.dt)))
        if len(self._rows) < 2:
            return []
        hands = np.array(self._rows)
        cuts, open_tail = find_segments(hands, self.params)
        out = [(self._times[c.start], self._times[c.stop - 1], hands[c.start: c.stop]) for c in cuts]
        if cuts:
            drop = cuts[-1].stop
        elif not open_tail:
            drop = max(0, len(self._rows) - pause_len)  # only rest so far: keep a pause's worth
        else:
            drop = max(0, len(self._rows) - int(self.keep / self.params.dt))
        if drop:
            del self._times[:drop]
            del self._rows[:drop]
        return out
