"""tools/bench/bench_perception.py scores the gesture CNNs over every staged hand and over the
hands in full view: which hands the robot or a prop hides in part, from the simulator's
segmentation (ground truth, for scoring only), and the figures over the hands left."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parent.parent / "tools" / "bench" / "bench_perception.py"


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("bench_perception", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_hand_under_the_robots_gripper_is_not_in_full_view(bench):
    """Gesture seed 8: hand 194 reaches under the robot's gripper at its home (its fingers are
    hidden: the modified CNN reads its Grip as Hold), hand 0 is in the open. Measured on their
    own, the hands between only staged (measured: 1.0 and 0.85 of their palm and fingers seen)."""
    shares = bench.hand_in_view(195, 8, only={0, 194})
    assert shares[1:194] == [None] * 193
    assert shares[0] >= 0.99
    assert 0.5 < shares[194] < bench.FULL_VIEW_SHARE


def test_the_figures_in_full_view_leave_out_only_the_hidden_hands(bench):
    """Per hand (modified right, traditional right), None where no hand was found: the hidden
    hand is left out, a hand not found in full view still counts as wrong."""
    by_condition = {"clean": {"modified": 0.5, "traditional": 0.25, "missing": 1, "n": 4,
                              "hands": [(True, True), (False, False), None, (True, False)]}}
    out = bench.in_full_view(by_condition, [1.0, 0.4, 1.0, 0.97])["clean"]
    assert out["modified"] == 0.5 and "hands" not in out
    assert out["in_full_view"] == {"modified": round(2 / 3, 4), "traditional": round(1 / 3, 4), "missing": 1, "n": 3}
