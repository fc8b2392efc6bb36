"""The bear's mind without a scene: marker samples and feedback in, commands out.

Experiment 1 of the HBKN paper read from hand-written feedback (Po, the trials Tch, Pu and
Gr, confusion and asking, WB, Th and HI(Th)); an object out of the bear's reach asked for and
then gestured at; a held object set down before the next trial; two learned toys that start
confused (Fig. 3(b)); and the observer's gate on motion that is not addressed to the bear."""

from __future__ import annotations

import numpy as np
import pytest

from testbed.contract.markers import MarkerSample
from testbed.errors import BadInput
from testbed.hbkn.bear_commands import BearBody, Look, Perform, button_action
from testbed.hbkn.bear_mind import STEP_SECONDS, BearMind
from testbed.hbkn.bear_view import panel, status_text
from testbed.hbkn.constants import U0
from testbed.hbkn.observer import GATE, HumanObserver
from testbed.hbkn.reading import find_cbkl
from testbed.hbkn.store import HBKNStore

RATE = 30.0
REST = {"hand_right": (0.16, -0.4, 0.86), "hand_left": (-0.24, -0.64, 0.73)}
BALL = (0.3, 0.45, 0.78)
CAR = (0.42, 0.45, 0.78)


class Run:
    """Feeds a mind still samples at RATE and a body whose state the test sets."""

    def __init__(self, mind: BearMind, objects: dict[str, tuple]):
        self.mind, self.objects, self.t = mind, objects, 0.0
        self.busy, self.held, self.reach = False, None, True

    def body(self) -> BearBody:
        return BearBody(self.busy, self.held, None, lambda point, clearance: self.reach)

    def for_(self, seconds: float) -> list[tuple[str, str | None]]:
        """Performed (behaviour, target) over `seconds`; Look commands are dropped."""
        out = []
        for _ in range(int(round(seconds * RATE))):
            self.t += 1 / RATE
            positions = {n: np.array(p, float) for n, p in {**REST, **self.objects}.items()}
            self.mind.sense(MarkerSample(self.t, positions))
            out += self.mind.advance(self.t, self.body())
        return [(c.behaviour, c.target) for c in out if isinstance(c, Perform)]


def _mind(tmp_path, objects: dict[str, tuple], **kwargs) -> Run:
    mind = BearMind("p1", HBKNStore(tmp_path), list(objects), [*REST, *objects], RATE, 0.0, **kwargs)
    return Run(mind, objects)


def test_experiment_1_read_from_feedback_alone(tmp_path):
    run = _mind(tmp_path, {"ball": BALL})
    assert run.for_(1.0) == []  # nothing shown yet: nothing to do
    performed = {}
    for feedback in ("Po", "Pos(Tch)", "Neg(Pu)", "Neg(Gr)", "WB", "Th", "HI(Th)"):
        run.mind.feedback(feedback)
        performed[feedback] = run.for_(4.0)
    assert performed["Po"] == [("Tch", "ball")]  # Fig. 4(d): the first trial, then it waits
    assert performed["Pos(Tch)"] == [("Pu", "ball")] and performed["Neg(Pu)"] == [("Gr", "ball")]
    assert performed["Neg(Gr)"] == [("ask", None)]  # no trial left, UL passed U0: it asks
    assert performed["WB"] == [("ask", None)]  # new information left it confused: asks again
    assert performed["Th"] == [("Th", "ball")]  # the inferred intention, at once
    assert performed["HI(Th)"] == []  # confirmed what it did: the reading ends
    assert [a.kind for a in run.mind.acts] == ["trial", "trial", "trial", "ask", "ask", "intent"]
    assert run.mind.inferred == ("ball", "Th", True)
    assert find_cbkl(run.mind.store.load("p1", "ball")) == ("Po", "Tch", "Gr", "Th")  # saved
    assert status_text(run.mind)[0] == "intent"


def test_the_uncertainty_rises_past_u0_before_it_asks(tmp_path):
    run = _mind(tmp_path, {"ball": BALL})
    for feedback in ("Po", "Pos(Tch)", "Neg(Pu)", "Neg(Gr)"):
        run.mind.feedback(feedback)
        run.for_(4.0)
    ul = list(run.mind.timeline.all_ul)
    ask = next(a for a in run.mind.acts if a.kind == "ask")
    before = [u for t, u in zip(run.mind.timeline.all_t, ul) if t < ask.time - 1e-9]
    assert before[-1] <= U0 < max(ul)  # eq. 3: it asked in the step UL passed U0
    assert all(b >= a for a, b in zip(before, before[1:]))


def test_an_object_out_of_reach_is_asked_for_then_gestured_at(tmp_path):
    run = _mind(tmp_path, {"ball": BALL}, wait_for_object=3.0)
    run.reach = False
    run.mind.feedback("Po")
    assert run.for_(1.0) == [("ask", None)]
    assert run.mind.wants == "ball" and run.mind.acts[-1].kind == "ask for the object"
    assert run.for_(1.5) == []  # waiting for it to be handed back
    assert run.for_(1.5) == [("Tch", "ball")]  # nobody did: it gestures the trial towards it
    assert run.mind.wants is None and any("nobody handed the ball back" in line for line in run.mind.log)


def test_an_object_handed_back_within_reach_ends_the_wait(tmp_path):
    run = _mind(tmp_path, {"ball": BALL}, wait_for_object=30.0)
    run.reach = False
    run.mind.feedback("Po")
    assert run.for_(1.0) == [("ask", None)]
    run.reach = True  # the human put it back in front of the bear, hands at rest
    assert run.for_(0.5) == [("Tch", "ball")]


def test_what_a_paw_holds_is_set_down_before_another_trial(tmp_path):
    run = _mind(tmp_path, {"ball": BALL})
    run.held = "ball"
    run.mind.feedback("Po")
    assert run.for_(0.5)[0] == ("Re", "ball")  # Tch is no behaviour on a held ball: set it down


def test_the_mind_waits_while_the_body_is_busy(tmp_path):
    run = _mind(tmp_path, {"ball": BALL})
    run.busy = True
    run.mind.feedback("Po")
    assert run.for_(2.0) == [] and run.mind.has_work  # the trial waits for the body
    run.busy = False
    assert run.for_(0.5) == [("Tch", "ball")]


def test_two_learned_toys_start_confused_and_ask(learned_toys):
    store = learned_toys
    run = _mind(store.root, {"ball": BALL, "toy_car": CAR})
    assert run.mind.mode == "objects" and run.mind.confused
    assert run.for_(4.0) == [("ask", None)]  # Fig. 3(b): confused about the object, it asks
    view = panel(run.mind)
    assert view["cbkl"] == {"ball": ["Po", "Tch", "Gr", "Th"], "toy_car": ["WO", "Pu"]} and view["asking"]
    run.mind.feedback("Pu")  # one behaviour tells the object: only the car's CBKL has Pu
    assert run.for_(1.0) == [("Pu", "toy_car")] and run.mind.inferred[:2] == ("toy_car", "Pu")


def test_the_head_turns_to_the_moving_human(tmp_path):
    mind = BearMind("p1", HBKNStore(tmp_path), ["ball"], [*REST, "ball"], RATE, 0.0)
    looks = []
    for k in range(int(3 * RATE)):
        t = (k + 1) / RATE
        right = np.array(REST["hand_right"]) + [0.2 * np.sin(2 * np.pi * t), 0.0, 0.0]  # waving
        mind.sense(MarkerSample(t, {"hand_right": right, "hand_left": np.array(REST["hand_left"]),
                                    "ball": np.array(BALL)}))
        looks += [c for c in mind.advance(t, BearBody(False, None, None, lambda p, c: True)) if isinstance(c, Look)]
    assert mind.focus == "human" and looks
    assert np.linalg.norm(looks[-1].point[:2] - np.array(REST["hand_right"][:2])) < 0.25


def test_button_payloads_become_feedback_or_are_refused():
    assert str(button_action({"feedback": "Pos", "behaviour": "Tch"})) == "Pos(Tch)"
    assert str(button_action({"action": "HI(Th)"})) == "HI(Th)"
    with pytest.raises(BadInput, match="feedback"):
        button_action({"feedback": "Maybe", "behaviour": "Tch"})
    with pytest.raises(BadInput, match="behaviour"):
        button_action({"feedback": "Pos", "behaviour": "Kick"})
    with pytest.raises(BadInput):
        button_action(["Pos", "Tch"])


def _palm_sweep(centre, seconds: float = 4.5) -> list[np.ndarray]:
    """The right palm resting at `centre`, sweeping 0.25 m sideways and back over 1.2 s, resting."""
    out = []
    for k in range(int(seconds * RATE)):
        t = k / RATE
        u = np.clip((t - 1.0) / 1.2, 0.0, 1.0)
        out.append(np.array(centre, float) + [0.25 * np.sin(np.pi * u), 0.0, 0.0])
    return out


@pytest.mark.parametrize("where,addressed", [((0.25, 0.3, 0.85), True), ((-0.7, -0.2, 0.85), False)])
def test_the_observer_takes_only_motion_near_the_toys_as_a_behaviour(where, addressed):
    markers = [*REST, "ball", "cup"]
    observer = HumanObserver(markers, ["ball"], RATE)
    found = []
    for k, palm in enumerate(_palm_sweep(where)):
        sample = MarkerSample((k + 1) / RATE, {"hand_right": palm, "hand_left": np.array(REST["hand_left"]),
                                               "ball": np.array(BALL), "cup": np.array((-0.65, -0.1, 0.8))})
        found += observer.push(sample)
    assert len(found) == 1 and found[0].target == "ball"  # one cut, the toy it came nearest
    assert found[0].accepted is addressed
    if not addressed:  # it came nearer the cup, and further than GATE from the ball
        assert found[0].note.startswith("not addressed to the bear (nearest cup")
        gap = np.linalg.norm(np.array(where) + [0.25, 0, 0] - np.array(BALL))
        assert gap > GATE
    assert not observer.human_active and observer.hands_home()


def test_the_observer_ignores_a_motion_it_is_told_to():
    observer = HumanObserver([*REST, "ball"], ["ball"], RATE)
    observer.ignore_motion()
    found = []
    for k, palm in enumerate(_palm_sweep((0.25, 0.3, 0.85))):
        found += observer.push(MarkerSample((k + 1) / RATE, {"hand_right": palm,
                                                             "hand_left": np.array(REST["hand_left"]),
                                                             "ball": np.array(BALL)}))
    assert found == [] and any("ignored" in line for line in observer.log)


def _palm_path(legs) -> list[np.ndarray]:
    """The right palm along `legs`, each (point, seconds) a move there at even speed, or a rest
    where it is when the point is None."""
    out, here = [], np.array(REST["hand_right"], float)
    for point, seconds in legs:
        n = int(round(seconds * RATE))
        goal = here if point is None else np.array(point, float)
        out += [here + (goal - here) * (i + 1) / n for i in range(n)]
        here = goal
    return out


def _observe(path) -> tuple[HumanObserver, list]:
    observer = HumanObserver([*REST, "ball"], ["ball"], RATE)
    found = []
    for k, palm in enumerate(path):
        found += observer.push(MarkerSample((k + 1) / RATE, {"hand_right": palm,
                                                             "hand_left": np.array(REST["hand_left"]),
                                                             "ball": np.array(BALL)}))
    return observer, found


def test_a_palm_only_going_home_is_no_behaviour():
    """A person holds a point in front of the ball for longer than the segmenter's pause, then
    sends the palm home (the seat's rest key): one behaviour, the point; the way home is none."""
    point = (0.28, 0.2, 0.88)  # 25 cm in front of the ball
    observer, found = _observe(_palm_path([(None, 1.0), (point, 1.2), (None, 2.5), (REST["hand_right"], 1.2),
                                           (None, 2.5)]))
    assert len(found) == 1 and found[0].accepted and found[0].target == "ball"
    assert found[0].time < 5.0  # the way out, cut at the held point
    assert any("going home" in line for line in observer.log)
    assert observer.hands_home() and not observer.human_active


def test_a_behaviour_from_a_held_point_that_ends_at_home_is_still_one():
    """From the held point the palm first sweeps 20 cm further out, then comes home: that cut is a
    behaviour (it went further from home than where it set off), not the way home."""
    point, further = (0.28, 0.2, 0.88), (0.28, 0.4, 0.88)
    observer, found = _observe(_palm_path([(None, 1.0), (point, 1.2), (None, 2.5), (further, 0.6),
                                           (REST["hand_right"], 1.4), (None, 2.5)]))
    assert len(found) == 2 and all(item.target == "ball" for item in found)
    assert not any("going home" in line for line in observer.log)


def test_one_time_step_per_step_seconds_whatever_the_loop_rate(tmp_path):
    mind = BearMind("p1", HBKNStore(tmp_path), ["ball"], [*REST, "ball"], RATE, 0.0)
    body = BearBody(False, None, None, lambda p, c: True)
    mind.advance(1.0, body)  # a loop that ticks once a second
    mind.advance(2.0, body)
    assert len(mind.timeline.all_t) == int(round(2.0 / STEP_SECONDS))
