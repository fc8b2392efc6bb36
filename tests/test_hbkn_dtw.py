"""DTW arm-behaviour recognition: our DTW against dtaidistance, recognition; segmentation's edge cases."""

from __future__ import annotations

import numpy as np
import pytest

from testbed.errors import BadInput
from testbed.hbkn import synthetic
from testbed.hbkn.constants import BEHAVIOURS
from testbed.hbkn.dtw import (
    dtaidistance_available,
    dtw_distance,
    dtw_distance_numpy,
    dtw_distances,
    fill_dropouts,
    normalise,
)
from testbed.hbkn.recognizer import DTWRecognizer, Template
from testbed.hbkn.segment import SegmentParams, find_segments


def test_dtaidistance_c_extension_loads():
    """dtaidistance is a required dependency (pyproject.toml) and its C extension is the fast
    backend that `auto` picks; the tests below compare against it rather than skip. (Without
    the compiled module, `import dtaidistance` still works and binds `dtaidistance.dtw_cc` to
    None: only importing the submodule itself tells.)"""
    import importlib

    how = ("dtaidistance's C extension (dtaidistance.dtw_cc) does not load: reinstall it from a wheel, "
           "`.venv/bin/pip install --force-reinstall --no-deps --only-binary dtaidistance 'dtaidistance>=2.3'`, "
           "or build it with a C compiler, `.venv/bin/pip install -vvv --force-reinstall --no-deps --no-binary "
           "dtaidistance dtaidistance` (`python -c 'from dtaidistance import dtw; dtw.try_import_c(verbose=True)'` "
           "says what is missing)")
    try:
        dtw_cc = importlib.import_module("dtaidistance.dtw_cc")
    except ImportError as err:
        pytest.fail(f"{how}: {err}")
    assert hasattr(dtw_cc, "distance_ndim"), how
    assert dtaidistance_available(), how


def test_dtw_by_hand():
    # a = 0, 1, 2 and b = 0, 2. Squared costs: rows a, columns b: [0 4; 1 1; 4 0].
    # D: [0 4; 1 1; 5 1] -> FDTW = sqrt(1) = 1
    assert dtw_distance_numpy([0.0, 1.0, 2.0], [0.0, 2.0]) == pytest.approx(1.0)
    # one point against a line: every cell matched to it, sqrt(0 + 1 + 4)
    assert dtw_distance_numpy([[0.0, 0.0]], [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]) == pytest.approx(np.sqrt(5.0))


def test_dtw_properties():
    rng = np.random.default_rng(1)
    a, b = rng.normal(size=(30, 3)), rng.normal(size=(45, 3))
    assert dtw_distance_numpy(a, a) == 0.0
    assert dtw_distance_numpy(a, b) == pytest.approx(dtw_distance_numpy(b, a), abs=1e-12)
    stretched = np.repeat(a, 2, axis=0)  # the same motion at half speed
    assert dtw_distance_numpy(a, stretched) == 0.0


def test_numpy_dtw_agrees_with_dtaidistance():
    rng = np.random.default_rng(2)
    for _ in range(60):
        n, m, d = rng.integers(1, 60), rng.integers(1, 60), rng.integers(1, 4)
        scale = rng.choice([1e-3, 1.0, 1e3])
        a, b = scale * rng.normal(size=(n, d)), scale * rng.normal(size=(m, d))
        ours = dtw_distance(a, b, backend="numpy")
        theirs = dtw_distance(a, b, backend="dtaidistance")
        assert abs(ours - theirs) <= 1e-9 * max(1.0, theirs)


def test_batched_numpy_dtw_agrees_with_dtaidistance_for_ragged_templates():
    rng = np.random.default_rng(3)
    query = rng.normal(size=(100, 3))
    templates = [rng.normal(size=(int(rng.integers(70, 130)), 3)) for _ in range(8)]
    ours = dtw_distances(query, templates, backend="numpy")
    theirs = dtw_distances(query, templates, backend="dtaidistance")
    assert np.abs(ours - theirs).max() <= 1e-9


def test_normalise_removes_start_and_size():
    rng = np.random.default_rng(4)
    x = synthetic.sample("Th", rng)
    n = normalise(x)
    assert np.allclose(n[0], 0.0)
    assert np.linalg.norm(n, axis=1).max() == pytest.approx(1.0)
    assert np.allclose(normalise(2.5 * x + np.array([3.0, -1.0, 7.0])), n)
    assert np.all(normalise(np.ones((5, 3))) == 0.0)  # a hand that never moved stays put


def test_fill_dropouts():
    x = np.array([[np.nan, 0.0], [0.0, 0.0], [np.nan, np.nan], [2.0, 4.0], [np.nan, 1.0]])
    assert fill_dropouts(x).tolist() == [[0.0, 0.0], [1.0, 2.0], [2.0, 4.0]]
    with pytest.raises(BadInput, match="all NaN"):
        fill_dropouts(np.full((3, 2), np.nan))


@pytest.mark.parametrize("backend", ["numpy", "dtaidistance"])
def test_recognises_time_warped_noisy_behaviours(backend):
    rng = np.random.default_rng(5)
    xs, ys = synthetic.dataset(rng, per_label=1)  # one template per behaviour
    recognizer = DTWRecognizer([Template(y, x) for x, y in zip(xs, ys)], backend=backend)
    queries, truth = synthetic.dataset(np.random.default_rng(6), per_label=6, noise=0.03, warp=0.4)
    predicted = [recognizer.recognise(q).label for q in queries]
    accuracy = np.mean([p == t for p, t in zip(predicted, truth)])
    assert accuracy >= 0.95, list(zip(truth, predicted))


def test_backends_recognise_identically():
    rng = np.random.default_rng(7)
    xs, ys = synthetic.dataset(rng, per_label=2)
    templates = [Template(y, x) for x, y in zip(xs, ys)]
    queries, _ = synthetic.dataset(np.random.default_rng(8), per_label=2, noise=0.05)
    a = DTWRecognizer(templates, backend="numpy")
    b = DTWRecognizer(templates, backend="dtaidistance")
    for q in queries:
        ra, rb = a.recognise(q), b.recognise(q)
        assert ra.label == rb.label and ra.distance == pytest.approx(rb.distance, abs=1e-9)


def test_several_templates_per_label_take_the_closest():
    recognizer = DTWRecognizer(
        [Template("A", [0.0, 1.0]), Template("B", [0.0, -1.0]), Template("A", [0.0, -0.9])],
        backend="numpy",
        normalise=False,
    )
    result = recognizer.recognise([0.0, -0.95])
    assert result.label == "A" and result.by_label["A"] == pytest.approx(0.05) and result.by_label["B"] == pytest.approx(0.05)


def test_bad_backend_and_dims_are_clear_errors():
    with pytest.raises(BadInput, match="backend"):
        dtw_distance([0.0], [0.0], backend="fortran")
    recognizer = DTWRecognizer([Template("A", np.zeros((4, 3)))], backend="numpy")
    with pytest.raises(BadInput, match="dims"):
        recognizer.recognise(np.zeros((4, 2)))


def test_segmenter_edge_cases():
    """Pause segmentation lives in hbkn/segment.py (the bear's, on tracked trajectories in
    tests/test_bear_recognition.py); here its edge cases."""
    still = np.zeros((90, 3))
    assert find_segments(still) == ([], False)
    gone = np.full((50, 3), np.nan)
    assert find_segments(gone) == ([], False)
    # a move with no data before it: leading NaN are no behaviour; the cut holds the ramp
    t = np.linspace(0, 1, 60)[:, None]
    move = np.concatenate([np.full((10, 3), np.nan), np.zeros((20, 3)), np.hstack([t, t, t]), np.ones((20, 3))])
    (seg,), open_tail = find_segments(move, SegmentParams(speed_threshold=0.1, min_pause=0.3))
    assert not open_tail and 10 <= seg.start <= 30 and 90 <= seg.stop <= len(move)
    with pytest.raises(BadInput, match="min_pause"):
        SegmentParams(min_pause=0)


def test_synthetic_behaviours_are_all_distinct_labels():
    assert set(synthetic.dataset(np.random.default_rng(0), 1)[1]) == set(BEHAVIOURS)
