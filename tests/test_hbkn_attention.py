"""eq. 1: interest factors and where the robot's attention goes."""

from __future__ import annotations

import math

import pytest

from testbed.errors import BadInput
from testbed.hbkn.attention import Attention, interest_factor
from testbed.hbkn.constants import TAU


def test_tau_is_the_papers():
    assert TAU == 5


@pytest.mark.parametrize("k1,value", [(0, 1.0), (1, 0.8187307531), (5, 0.3678794412), (10, 0.1353352832)])
def test_eq1_still_object_decays_with_tau(k1, value):
    assert interest_factor(False, k1) == pytest.approx(value, abs=1e-10)
    assert interest_factor(True, k1) == 1.0


def test_k1_counts_still_steps_and_resets_when_moving():
    att = Attention()
    pattern = [True, False, False, False, True, False]
    got = [att.step({"ball": m}).interest["ball"] for m in pattern]
    expected = [1.0, math.exp(-1 / 5), math.exp(-2 / 5), math.exp(-3 / 5), 1.0, math.exp(-1 / 5)]
    assert got == pytest.approx(expected)
    assert att.k1 == {"ball": 1}


def test_attention_goes_to_the_highest_if():
    att = Attention()
    # experiment 1: the ball appears (moving) while the human is still
    step = att.step({"ball": True, "human": False})
    assert step.focus == "ball"
    # both still: the one that stopped later has the higher IF
    att.step({"ball": False, "human": False})  # ball k1 = 1, human k1 = 2
    step = att.step({"ball": False, "human": False})  # ball k1 = 2, human k1 = 3
    assert step.still_steps == {"ball": 2, "human": 3}
    assert step.focus == "ball"
    # the human performs a behaviour: her IF is 1 at once
    step = att.step({"ball": False, "human": True})
    assert step.focus == "human" and step.interest["human"] == 1.0
    assert step.interest["ball"] == pytest.approx(math.exp(-3 / 5))


def test_equal_interest_is_a_tie_not_a_choice():
    """Experiment 2: both objects appear moving; the robot cannot tell which to attend to."""
    step = Attention().step({"ball": True, "car": True, "human": False})
    assert step.focus is None and step.leaders == ("ball", "car")


def test_an_object_no_longer_perceived_is_forgotten():
    att = Attention()
    att.step({"ball": False, "car": False})
    step = att.step({"car": False})
    assert set(step.interest) == {"car"} and step.still_steps["car"] == 2
    step = att.step({"ball": False, "car": False})
    assert step.still_steps["ball"] == 1  # starts over


@pytest.mark.parametrize("bad", [{"ball": "yes"}, {"ball": 1}, {"": True}, ["ball"]])
def test_bad_motion_input_is_a_clear_error(bad):
    with pytest.raises(BadInput) as err:
        Attention().step(bad, source="motion")
    assert err.value.source == "motion"
    assert "expected" in err.value.message
