"""Learning the recogniser's normalisation and Sakoe-Chiba window by leave-one-out
(hbkn/selection.py): small seeded sets where the right choice is known, the exactness of
the pruned search, LB_Keogh, the banded DTW and the normalisations."""

from __future__ import annotations

import numpy as np
import pytest

from testbed.errors import BadInput
from testbed.hbkn import synthetic
from testbed.hbkn.constants import DTW_WINDOW_PERCENTS
from testbed.hbkn.dtw import band_radius, dtw_distance, dtw_distance_numpy, parse_window
from testbed.hbkn.lower_bound import envelope, envelopes, lb_keogh
from testbed.hbkn.normalisation import (
    NORMALISATIONS,
    parse_normalisation,
    prepare,
    zscore,
)
from testbed.hbkn.recognizer import DTWRecognizer, Template
from testbed.hbkn.selection import NearestNeighbours, SearchCost, select

BACKEND = "dtaidistance"  # a required dependency: without its C extension these tests fail (tests/test_hbkn_dtw.py)


def _recognizer(xs, ys, **kwargs) -> DTWRecognizer:
    return DTWRecognizer([Template(y, x) for x, y in zip(xs, ys)], backend=BACKEND, **kwargs)


def _accuracy(recognizer: DTWRecognizer, queries, truth) -> float:
    return float(np.mean([recognizer.recognise(q).label == t for q, t in zip(queries, truth)]))


def _best(selection, normalise: str) -> float:
    return max(c.accuracy for c in selection.candidates if c.normalise == normalise)


# ------------------------------------------------------------------------------------------
# the three sets where the right choice is known
# ------------------------------------------------------------------------------------------
def test_when_the_amplitude_carries_the_class_normalisation_is_off():
    xs, ys = synthetic.amplitude_classes(np.random.default_rng(11), per_label=10)
    rec = _recognizer(xs, ys, normalise="auto", window="auto")
    sel = rec.selection
    assert sel.learned == ("normalise", "window")
    assert sel.normalise == "none" and rec.normalisation == "none"
    # removing the size removes the class: both normalisations are far behind
    assert _best(sel, "none") - max(_best(sel, "start_extent"), _best(sel, "zscore")) >= 0.2
    queries, truth = synthetic.amplitude_classes(np.random.default_rng(12), per_label=20)
    assert _accuracy(rec, queries, truth) >= 0.95
    assert _accuracy(_recognizer(xs, ys, normalise="zscore"), queries, truth) <= 0.8


def test_when_the_offset_differs_but_the_shape_carries_the_class_start_and_extent_win():
    xs, ys = synthetic.offset_classes(np.random.default_rng(21), per_label=10)
    rec = _recognizer(xs, ys, normalise="auto", window="auto")
    sel = rec.selection
    assert sel.normalise == "start_extent"
    # won outright, not on the tie rule: raw positions and per-channel z-scores are both worse
    assert _best(sel, "start_extent") - max(_best(sel, "none"), _best(sel, "zscore")) >= 0.15
    queries, truth = synthetic.offset_classes(np.random.default_rng(22), per_label=20)
    assert _accuracy(rec, queries, truth) >= 0.95
    assert _accuracy(_recognizer(xs, ys, normalise="none"), queries, truth) <= 0.8


def test_a_phase_shift_needs_a_window():
    xs, ys = synthetic.phase_classes(np.random.default_rng(2), per_label=6)
    rec = _recognizer(xs, ys, normalise="none", window="auto")
    sel = rec.selection
    assert sel.learned == ("window",) and sel.normalise == "none"
    assert sel.window_percent >= 3 and rec.radius == band_radius(sel.window_percent, 80)
    at_zero = next(c for c in sel.candidates if c.window_percent == 0)
    assert sel.loo_accuracy - at_zero.accuracy >= 0.15
    queries, truth = synthetic.phase_classes(np.random.default_rng(1002), per_label=20)
    assert _accuracy(rec, queries, truth) - _accuracy(_recognizer(xs, ys, normalise="none", window=0), queries, truth) >= 0.1


def test_ties_go_to_the_simpler_choice():
    # two classes that every candidate tells apart perfectly: the simplest one is kept
    t = np.linspace(0, 1, 40)
    rng = np.random.default_rng(41)
    xs = [np.sin(2 * np.pi * t) + 0.01 * rng.standard_normal(40) for _ in range(4)]
    xs += [-np.sin(2 * np.pi * t) + 0.01 * rng.standard_normal(40) for _ in range(4)]
    ys = ["up"] * 4 + ["down"] * 4
    sel = select([x[:, None] for x in xs], ys, backend=BACKEND)
    assert {c.accuracy for c in sel.candidates} == {1.0}
    assert (sel.normalise, sel.window_percent, sel.radius) == ("none", 0.0, 0)


def test_every_candidate_is_reported_and_the_best_is_chosen():
    xs, ys = synthetic.offset_classes(np.random.default_rng(51), per_label=5)
    sel = select(xs, ys, backend=BACKEND)
    assert [(c.normalise, c.window_percent) for c in sel.candidates] == [
        (n, float(p)) for n in NORMALISATIONS for p in DTW_WINDOW_PERCENTS]
    assert sel.loo_accuracy == max(c.accuracy for c in sel.candidates)
    first_best = next(c for c in sel.candidates if c.accuracy == sel.loo_accuracy)
    assert (sel.normalise, sel.window_percent) == (first_best.normalise, first_best.window_percent)
    doc = sel.to_dict()
    assert len(doc["candidates"]) == len(NORMALISATIONS) * len(DTW_WINDOW_PERCENTS)
    assert doc["cost"]["brute_force_dtw"] > 0


def test_a_choice_given_by_hand_is_kept_and_the_other_searched():
    xs, ys = synthetic.offset_classes(np.random.default_rng(61), per_label=5)
    sel = select(xs, ys, normalise="zscore", window="auto", backend=BACKEND)
    assert sel.learned == ("window",) and {c.normalise for c in sel.candidates} == {"zscore"}
    sel = select(xs, ys, normalise="auto", window=7.5, backend=BACKEND)
    assert sel.learned == ("normalise",) and {c.window_percent for c in sel.candidates} == {7.5}
    rec = _recognizer(xs, ys, normalise="zscore", window=10)
    assert rec.selection is None and rec.normalisation == "zscore" and rec.radius == 6


def test_leave_one_out_needs_a_label_with_two_templates():
    xs, ys = synthetic.dataset(np.random.default_rng(71), per_label=1)  # one template per behaviour
    rec = _recognizer(xs, ys, normalise="auto", window="auto")
    sel = rec.selection
    assert sel.learned == () and sel.loo_accuracy is None and not sel.candidates
    assert "two templates" in sel.reason
    assert (rec.normalisation, rec.window_percent, rec.radius) == ("start_extent", None, None)


def test_the_bears_recogniser_learns_its_choice_from_its_own_templates():
    from testbed.hbkn.templates import BehaviourRecognizer

    bear = BehaviourRecognizer(backend=BACKEND)
    sel = bear.selection
    assert sel.learned == ("normalise", "window") and sel.templates == len(bear.recorded)
    assert bear.dtw.normalisation == sel.normalise and bear.dtw.window_percent == sel.window_percent
    assert sel.loo_accuracy == max(c.accuracy for c in sel.candidates)


# ------------------------------------------------------------------------------------------
# the search is exact
# ------------------------------------------------------------------------------------------
def _brute_force_neighbours(series, radius):
    n = len(series)
    d = np.full((n, n), np.inf)
    for i in range(n):
        for j in range(n):
            if i != j:
                d[i, j] = dtw_distance_numpy(series[i], series[j], radius)
    return np.argmin(d, axis=1)


@pytest.mark.parametrize("ragged,prune_below", [(False, 1.0), (False, 0.0), (False, None), (True, None)])
def test_the_search_finds_the_brute_force_neighbours(monkeypatch, ragged, prune_below):
    """Pruned (always: 1.0), one C distance matrix per band (never: 0.0), or as it decides."""
    from testbed.hbkn import selection

    if prune_below is not None:
        monkeypatch.setattr(selection, "PRUNE_BELOW", prune_below)
    rng = np.random.default_rng(81)
    xs, _ = synthetic.dataset(rng, per_label=3, length=None if ragged else 50, noise=0.05)
    series = [prepare(x, "start_extent") for x in xs]
    cost = SearchCost()
    search = NearestNeighbours(series, "dtaidistance", cost)
    for radius in (0, 2, 5, 12):  # increasing, as the selection calls it (warm starts)
        assert search.search(radius).tolist() == _brute_force_neighbours(series, radius).tolist()
    per_radius = len(series) * (len(series) - 1) // 2
    assert cost.brute_force == 4 * per_radius
    if prune_below == 1.0:  # after the first band (one matrix), LB_Keogh and abandoning skip most DTWs
        assert cost.pruned > 0 and cost.computed < 2 * per_radius
    if prune_below == 0.0:  # one band's starting distances are computed before it decides
        assert cost.brute_force <= cost.computed <= cost.brute_force + len(series) and cost.pruned == 0
    if ragged:  # no LB_Keogh for series of different lengths: a matrix per band
        assert cost.computed == cost.brute_force and cost.pruned == 0


def test_both_backends_select_alike():
    xs, ys = synthetic.phase_classes(np.random.default_rng(91), per_label=4, length=40)
    fast = select(xs, ys, backend="dtaidistance")
    slow = select(xs, ys, backend="numpy")
    assert [c.correct for c in fast.candidates] == [c.correct for c in slow.candidates]
    assert (fast.normalise, fast.window_percent) == (slow.normalise, slow.window_percent)


def test_the_same_request_is_answered_from_the_memo():
    xs, ys = synthetic.amplitude_classes(np.random.default_rng(95), per_label=3)
    first = select(xs, ys, backend=BACKEND)
    assert select(xs, ys, backend=BACKEND) is first
    changed = [x.copy() for x in xs]
    changed[0][3, 0] += 1.0
    assert select(changed, ys, backend=BACKEND) is not first


# ------------------------------------------------------------------------------------------
# the pieces: banded DTW, LB_Keogh, normalisations, arguments
# ------------------------------------------------------------------------------------------
def test_a_band_of_radius_zero_is_the_euclidean_distance_and_a_wide_band_unconstrained():
    rng = np.random.default_rng(101)
    a, b = rng.normal(size=(30, 2)), rng.normal(size=(30, 2))
    assert dtw_distance_numpy(a, b, 0) == pytest.approx(np.sqrt(((a - b) ** 2).sum()))
    assert dtw_distance_numpy(a, b, 30) == pytest.approx(dtw_distance_numpy(a, b))
    widths = [dtw_distance_numpy(a, b, r) for r in range(0, 12)]
    assert all(x >= y - 1e-12 for x, y in zip(widths, widths[1:]))  # a wider band never costs more


def test_banded_numpy_dtw_agrees_with_dtaidistance():
    rng = np.random.default_rng(102)
    for _ in range(60):
        n, m, d = rng.integers(1, 50), rng.integers(1, 50), rng.integers(1, 4)
        a, b = rng.normal(size=(n, d)), rng.normal(size=(m, d))
        radius = int(rng.integers(0, 12))
        ours, theirs = dtw_distance(a, b, "numpy", radius), dtw_distance(a, b, "dtaidistance", radius)
        assert abs(ours - theirs) <= 1e-9 * max(1.0, theirs)


def test_lb_keogh_never_exceeds_the_banded_dtw():
    rng = np.random.default_rng(103)
    for _ in range(80):
        n, m, d = rng.integers(2, 40), rng.integers(2, 40), rng.integers(1, 3)
        q, c = np.cumsum(rng.normal(size=(n, d)), axis=0), np.cumsum(rng.normal(size=(m, d)), axis=0)
        radius = None if rng.random() < 0.2 else int(rng.integers(0, 10))
        low, high = envelope(c, n, radius)
        assert lb_keogh(q, low, high) <= dtw_distance_numpy(q, c, radius) + 1e-9
    # and for equal lengths the batched envelopes are the per-series ones, and the bound bites
    stack = np.cumsum(rng.normal(size=(5, 30, 2)), axis=1)
    low, high = envelopes(stack, 3)
    for k in range(5):
        one = envelope(stack[k], 30, 3)
        assert np.array_equal(low[k], one[0]) and np.array_equal(high[k], one[1])
    assert lb_keogh(stack[0], low[1], high[1]) > 0.0


def test_zscore_is_per_channel_and_leaves_a_flat_channel_at_zero():
    rng = np.random.default_rng(104)
    x = np.column_stack([3.0 + 2.0 * rng.normal(size=50), np.full(50, 7.0)])
    z = zscore(x)
    assert np.allclose(z[:, 0].mean(), 0.0) and np.allclose(z[:, 0].std(), 1.0)
    assert np.all(z[:, 1] == 0.0)
    assert np.allclose(zscore(5.0 * x + 1.0), z)


def test_bad_choices_are_clear_errors():
    for value in (-1, 101, "wide", float("nan"), "5%"):
        with pytest.raises(BadInput, match="window"):
            parse_window(value)
    assert parse_window("12.5") == 12.5 and parse_window("full") is None and parse_window("auto") == "auto"
    with pytest.raises(BadInput, match="normalise"):
        parse_normalisation("minmax")
    assert parse_normalisation(True) == "start_extent" and parse_normalisation(False) == "none"
    with pytest.raises(BadInput, match="window"):
        DTWRecognizer([Template("A", np.zeros((4, 1)))], window=-5)
