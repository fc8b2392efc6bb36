"""DTW recognition of the simulated human's eight behaviours against the bear's own recorded
behaviours (Section III), on a committed seeded set of tracked human trajectories; the tools
that made the set and the templates still make the same data. The full 400-seed evaluation is
tools/eval_recognition.py (not run here)."""

from __future__ import annotations

import importlib.util
import sys

import numpy as np
import pytest

from testbed.errors import BadInput
from testbed.hbkn.constants import BEHAVIOURS
from testbed.hbkn.features import FEATURE_DIMS, features, to_body_frame
from testbed.hbkn.segment import PauseSegmenter, find_segments
from testbed.hbkn.templates import (
    DATA_DIR,
    DEFAULT_TEMPLATES,
    BehaviourRecognizer,
    load_templates,
)
from testbed.paths import PROJECT_ROOT

HUMAN_SET = DATA_DIR / "human_behaviours.npz"


def _tool(name: str):
    path = PROJECT_ROOT / "tools" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def recorder():
    return _tool("record_human_behaviours")


@pytest.fixture(scope="module")
def human_set(recorder):
    return recorder.load(HUMAN_SET)


@pytest.fixture(scope="module")
def recognizer():
    return BehaviourRecognizer()


def _cut(rec):
    cuts, _ = find_segments(rec.hands)
    s, e = rec.truth
    overlap = [min(c.stop, e) - max(c.start, s) for c in cuts]
    return cuts, (cuts[int(np.argmax(overlap))] if cuts else None)


def _objects(rec, cut):
    return [rec.objects[cut.start:cut.stop, 3 * j: 3 * j + 3] for j in range(rec.objects.shape[1] // 3)]


def test_the_behaviour_set_is_the_bears_own_recorded_motion():
    templates = load_templates()
    assert {t.label for t in templates} == set(BEHAVIOURS)
    assert {t.target for t in templates} == {"ball", "toy_car"}
    held = {(t.label, t.held) for t in templates}
    assert ("Re", True) in held and ("Th", True) in held
    for t in templates:
        assert t.paws.shape[1] == 6 and len(t.paws) > 30
        assert features(t.paws[:, :3], t.paws[:, 3:], obj=t.obj).shape == (len(t.paws), FEATURE_DIMS)


def test_the_human_set_is_what_the_recording_tool_describes(human_set, recorder):
    assert [r.seed for r in human_set] == list(range(96))
    for r in human_set:
        assert (r.label, r.target, r.held) == recorder.plan(r.seed)
        assert np.isnan(r.hands).any()  # the tracker's dropouts are in the data


def test_every_recording_is_cut_into_one_behaviour_at_the_human_s_pauses(human_set):
    for rec in human_set:
        cuts, best = _cut(rec)
        s, e = rec.truth
        assert len(cuts) == 1, (rec.seed, rec.label, cuts)
        iou = (min(best.stop, e) - max(best.start, s)) / (max(best.stop, e) - min(best.start, s))
        assert iou > 0.75, (rec.seed, rec.label, iou)  # a Gr ends holding still: the cut ends sooner


def test_recognition_of_the_eight_behaviours_is_at_least_98_percent(human_set, recognizer):
    k = len(BEHAVIOURS)
    confusion = np.zeros((k, k), dtype=int)
    for rec in human_set:
        _, cut = _cut(rec)
        result = recognizer.recognise(rec.hands[cut.start:cut.stop], _objects(rec, cut))
        confusion[BEHAVIOURS.index(rec.label), BEHAVIOURS.index(result.label)] += 1
    accuracy = np.trace(confusion) / confusion.sum()
    assert confusion.sum(axis=1).tolist() == [12] * k
    assert accuracy >= 0.98, f"accuracy {accuracy:.3f}\n{confusion}"


def test_both_dtw_backends_recognise_alike(human_set):
    theirs = BehaviourRecognizer(backend="dtaidistance")
    # the same learned choice (both backends' searches agree: tests/test_hbkn_selection.py)
    ours = BehaviourRecognizer(backend="numpy", normalise=theirs.dtw.normalisation, window=theirs.dtw.window_percent)
    for rec in human_set[:16]:
        _, cut = _cut(rec)
        hands, objects = rec.hands[cut.start:cut.stop], _objects(rec, cut)
        a, b = ours.recognise(hands, objects), theirs.recognise(hands, objects)
        assert a.label == b.label and abs(a.distance - b.distance) < 1e-9


def test_the_online_segmenter_cuts_where_the_offline_one_does(human_set):
    rec = human_set[5]
    online = PauseSegmenter()
    found = []
    for t, row in zip(rec.times, rec.hands):
        found += online.push(t, row)
    cuts, _ = find_segments(rec.hands)
    assert len(found) == len(cuts) == 1
    start, end, hands = found[0]
    assert start == pytest.approx(rec.times[cuts[0].start]) and end == pytest.approx(rec.times[cuts[0].stop - 1])
    assert np.array_equal(hands, rec.hands[cuts[0].start:cuts[0].stop], equal_nan=True)


def test_features_ignore_where_and_how_big_and_which_way():
    rng = np.random.default_rng(0)
    t = np.linspace(0, 1, 60)
    arm = np.stack([0.4 * np.sin(np.pi * t / 2), 0.05 * np.sin(2 * np.pi * t), 0.1 * np.sin(np.pi * t)], axis=1)
    base = features(arm)
    c, s = np.cos(0.7), np.sin(0.7)
    turned = arm @ np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
    moved = 2.5 * turned + np.array([0.3, -1.0, 0.8])
    assert np.allclose(features(moved), base, atol=1e-9)
    mirrored = to_body_frame(arm, np.zeros(3), 0.0, mirror=True)
    assert np.allclose(features(mirrored)[:, 1], -base[:, 1], atol=1e-9)
    far = arm + np.array([0.0, 0.0, 0.0])
    obj = np.tile([5.0, 5.0, 0.0], (60, 1)) + 0.01 * rng.standard_normal((60, 3))
    assert np.all(features(far, obj=obj)[:, 7:] == 0.0)  # an object never approached: no effect


def test_a_segment_with_no_data_is_refused(recognizer):
    with pytest.raises(BadInput, match="hands"):
        recognizer.recognise(np.zeros((10, 3)))
    with pytest.raises(BadInput, match="at least one tracked sample"):
        recognizer.recognise(np.full((10, 6), np.nan))


def test_the_recording_tool_still_produces_the_committed_trajectories(human_set, recorder):
    for seed in (3, 45):  # a touch of the ball; a throw of the toy car from the hand that holds it
        fresh = recorder.record(seed)
        kept = human_set[seed]
        assert (fresh.label, fresh.target, fresh.held) == (kept.label, kept.target, kept.held)
        assert fresh.truth == kept.truth
        q = recorder.QUANTUM
        assert np.array_equal(np.isnan(fresh.hands), np.isnan(kept.hands))
        ok = ~np.isnan(fresh.hands)
        assert np.abs(fresh.hands[ok] - kept.hands[ok]).max() <= q / 2 + 0.001  # storage step + 1 mm (noise is 4 mm)


def test_the_template_tool_still_produces_the_committed_templates():
    tool = _tool("record_bear_templates")
    committed = {(t.label, t.target, t.held): t for t in load_templates(DEFAULT_TEMPLATES)}
    for label, target, held in (("Pu", "toy_car", False), ("Th", "ball", True)):
        fresh = tool.record_one(label, target, held)
        kept = committed[(label, target, held)]
        assert fresh.side == kept.side and fresh.paws.shape == kept.paws.shape
        assert np.abs(fresh.paws - kept.paws).max() < 1e-5  # stored as float32
