"""The coffee-making task model (the IRL paper, section 4.1; Fig. 7, Fig. 8, Tables 1 and 3).

Ten states, numbered as the paper numbers them (the cup attributes of Fig. 7 composed with
the hand status), and Table 3's nine actions. Preconditions and effects, by state number:

    grasp cup        1 -> 2
    place cup        2 -> 3
    grasp pot        3 -> 4,  6 -> 5,  9 -> 10
    pour water       4 -> 5,  10 -> 5,  5 -> 5 (more water; state 5 is "cup with liquid")
    place pot        4 -> 3,  5 -> 6,  10 -> 9
    grasp spoon      3 -> 7,  9 -> 8
    spoon up coffee  7 -> 8,  8 -> 8 (another spoonful)
    place spoon      7 -> 3,  8 -> 9
    stop             1, 3, 6, 9 (hands free; Table 1 puts stop with the "empty" gesture)

Water poured on coffee powder gives "cup with liquid" (10 -> 5): the ten states do not tell
water from coffee, so task 1 and task 3 end in the same state 6.

The three demonstrated tasks (section 4.1) and their scripts, 100 trials each:
- task 1, water: grasp cup, place cup, grasp pot, pour water, place pot, stop. 20 % of the
  trials grasp the spoon at state 3 and put it back; 30 % pour a second time at state 5.
- task 2, coffee powder: grasp cup, place cup, grasp spoon, spoon up coffee, place spoon,
  stop. 20 % grasp the pot at state 3 and put it back; 30 % take a second spoonful at 8.
- task 3, coffee powder then water (Fig. 8): grasp cup, place cup, grasp spoon, spoon up
  coffee, place spoon, grasp pot, pour water, place pot, stop. At state 3, 30 % of the
  trials grasp the pot and put it back, and 20 % grasp the pot, pour water into the empty
  cup and finish without coffee; at state 8, 5 in 8 of the trials that get there (50 of the
  80) take two extra spoonfuls.

Why these task-3 statistics reproduce Table 3 (frequency and IRL), with gamma = 0.5:
the frequency reward is R(s, a, s') = n(s, a, s') / N (per trial). Stop at 6 is a self-loop
taken once per trial, so V_freq(6) = 1 / (1 - gamma) = L; any other self-loop with reward rho
per trial is worth rho L. With e = 0.2 (pour at 4), b = 0.3 (put back at 4), rho = extra
spoonfuls per trial = 1.0, and the coffee steps taken by c = 1 - e of the trials:
- state 8, "spoon up coffee" (stuck): rho L > c (1 + g + g^2) + g^3 L, i.e.
  rho > 1 - e (1 - g^3) = 0.825. The repeated spoonful, counted about as often as the stop,
  is worth more to the count reward than finishing.
- state 4, "pour water": e + g L > b + g [c (1 + g) + g^2 rho L], i.e.
  rho < 1 + [e (1 - g^3) - b (1 - g)] / g^3 = 1.20. Pouring leads to state 5, two steps from
  the stop; going back to state 3 means the coffee steps, which only c of the trials took:
  the process "tended to finish the task without coffee".
- IRL, state 8, "place spoon" and state 4, "place pot": the demonstrated action a*(s) is
  the action with which each trial finally LEFT the state (`episodes.demonstrated_policy`,
  rule "last"). At 8 every coffee trial left with "place spoon" (80 votes, none for the
  repeated spoonful, though the raw counts are 100 spoonfuls to 80); at 4, 30 trials left
  with "place pot" and 20 with "pour water" (b > e). Eq. 4 then makes a* optimal, but at
  states 4, 7, 8 and 10 only as a tie, for every reward: "pour water" at 4 reaches state 5
  at once and the plan reaches it the long way (3, 7, 8, 9, 10, 5), so the four margins
  V(3) - V(5), V(8) - V(3), V(9) - V(8), V(5) - V(9) sum to zero and eq. 4 (margins >= 0)
  forces each to 0. There the IRL column is the documented tie rule's choice, a*.
So task 3's frequency column has both differences for lower < rho < upper
(`frequency_band`: (0.825, 1.20) here), a band that is non-empty only for
b < e (1 + g + g^2)(1 + g^3), while the IRL column needs b > e.
With the raw-mode rule ("mode") a*(8) would be the repeated spoonful: no statistics give
both columns that way (rho > 1 - e (1 - g^3) > 1 - e = c).
"""

from __future__ import annotations

from types import MappingProxyType

from testbed.intent.demonstrator import DemonstrationScript, Imperfection
from testbed.intent.mdp import Action, State
from testbed.intent.symbolic import SymbolicTask

STATES: tuple[State, ...] = (
    State(1, "cup outside, hand free"),
    State(2, "cup in hand"),
    State(3, "cup inside and empty, hand free"),
    State(4, "pot in hand, cup empty"),
    State(5, "pot in hand, cup with liquid"),
    State(6, "cup with liquid, hand free"),
    State(7, "spoon in hand, cup empty"),
    State(8, "spoon in hand, cup with coffee powder"),
    State(9, "cup with coffee powder, hand free"),
    State(10, "pot in hand, cup with coffee powder"),
)

ACTIONS: tuple[Action, ...] = tuple(Action(n) for n in (
    "grasp cup", "place cup", "grasp pot", "pour water", "place pot",
    "grasp spoon", "spoon up coffee", "place spoon", "stop",
))

WORDING = MappingProxyType({
    "grasp cup": "grasp the cup",
    "place cup": "place the cup",
    "grasp pot": "grasp the pot",
    "pour water": "pour water into the cup",
    "place pot": "place the pot",
    "grasp spoon": "grasp the spoon",
    "spoon up coffee": "spoon coffee powder into the cup",
    "place spoon": "place the spoon",
    "stop": "stop: the task is done",
})

# (state number, action name) -> next state number
_EFFECTS_BY_NUMBER = {
    (1, "grasp cup"): 2,
    (2, "place cup"): 3,
    (3, "grasp pot"): 4, (6, "grasp pot"): 5, (9, "grasp pot"): 10,
    (4, "pour water"): 5, (10, "pour water"): 5, (5, "pour water"): 5,
    (4, "place pot"): 3, (5, "place pot"): 6, (10, "place pot"): 9,
    (3, "grasp spoon"): 7, (9, "grasp spoon"): 8,
    (7, "spoon up coffee"): 8, (8, "spoon up coffee"): 8,
    (7, "place spoon"): 3, (8, "place spoon"): 9,
    (1, "stop"): 1, (3, "stop"): 3, (6, "stop"): 6, (9, "stop"): 9,
}

_ACTION_INDEX = {a.name: i for i, a in enumerate(ACTIONS)}
EFFECTS = MappingProxyType({(s - 1, _ACTION_INDEX[a]): t - 1 for (s, a), t in _EFFECTS_BY_NUMBER.items()})


def _task(name: str, goal_number: int, description: str) -> SymbolicTask:
    return SymbolicTask(
        name=name, states=STATES, actions=ACTIONS, effects=EFFECTS, start=0,
        goal=frozenset({goal_number - 1}), stop=_ACTION_INDEX["stop"], wording=WORDING,
        description=description,
    )


TASK_1 = _task("coffee task 1", 6, "take the pot and pour water in the cup")
TASK_2 = _task("coffee task 2", 9, "take the spoon and spoon up coffee in the cup")
TASK_3 = _task("coffee task 3", 6, "coffee powder, then water (Fig. 8)")
TASKS = MappingProxyType({1: TASK_1, 2: TASK_2, 3: TASK_3})

SCRIPTS = MappingProxyType({
    1: DemonstrationScript(
        TASK_1,
        ("grasp cup", "place cup", "grasp pot", "pour water", "place pot", "stop"),
        (
            Imperfection("grasp the spoon and put it back", 2, ("grasp spoon", "place spoon"), 0.2),
            Imperfection("pour a second time", 4, ("pour water",), 0.3),
        ),
    ),
    2: DemonstrationScript(
        TASK_2,
        ("grasp cup", "place cup", "grasp spoon", "spoon up coffee", "place spoon", "stop"),
        (
            Imperfection("grasp the pot and put it back", 2, ("grasp pot", "place pot"), 0.2),
            Imperfection("a second spoonful", 7, ("spoon up coffee",), 0.3),
        ),
    ),
    3: DemonstrationScript(
        TASK_3,
        ("grasp cup", "place cup", "grasp spoon", "spoon up coffee", "place spoon",
         "grasp pot", "pour water", "place pot", "stop"),
        (
            Imperfection("grasp the pot and put it back", 2, ("grasp pot", "place pot"), 0.3),
            Imperfection("grasp the pot, pour water into the empty cup, finish without coffee", 2,
                         ("grasp pot", "pour water", "place pot", "stop"), 0.2),
            Imperfection("two extra spoonfuls", 7, ("spoon up coffee", "spoon up coffee"), 0.625),
        ),
    ),
})

# Table 3 as extracted from the paper, states 1..10. The extraction has five cells a row for
# six columns: task 2's two columns are identical everywhere and merged (its one cell is
# used for both), and state 6 reads "Stop" in every column.
TABLE_3 = MappingProxyType({
    1: {
        "frequency": ("grasp cup", "place cup", "grasp pot", "pour water", "place pot", "stop",
                      "place spoon", "place spoon", "grasp pot", "pour water"),
        "irl": ("grasp cup", "place cup", "grasp pot", "pour water", "place pot", "stop",
                "place spoon", "place spoon", "grasp pot", "pour water"),
    },
    2: {
        "frequency": ("grasp cup", "place cup", "grasp spoon", "pour water", "place pot", "stop",
                      "spoon up coffee", "place spoon", "grasp pot", "pour water"),
        "irl": ("grasp cup", "place cup", "grasp spoon", "pour water", "place pot", "stop",
                "spoon up coffee", "place spoon", "grasp pot", "pour water"),
    },
    3: {
        # the text (section 4.1) names two differences, at states 4 and 8; the extracted row
        # of state 5 reads "Pour water" in this column (see TABLE_3_TEXT_FREQUENCY_TASK_3)
        "frequency": ("grasp cup", "place cup", "grasp spoon", "pour water", "pour water", "stop",
                      "spoon up coffee", "spoon up coffee", "grasp pot", "pour water"),
        "irl": ("grasp cup", "place cup", "grasp spoon", "place pot", "place pot", "stop",
                "spoon up coffee", "place spoon", "grasp pot", "pour water"),
    },
})

TABLE_3_TEXT_FREQUENCY_TASK_3 = ("grasp cup", "place cup", "grasp spoon", "pour water", "place pot", "stop",
                                 "spoon up coffee", "spoon up coffee", "grasp pot", "pour water")
"""Task 3's frequency column as section 4.1's text has it: the IRL column but for state 4
("pour water") and state 8 ("spoon up coffee"), "two differences between the two approaches"."""


def frequency_band(gamma: float, e: float, b: float) -> tuple[float, float]:
    """The extra spoonfuls per trial, rho, for which task 3's frequency policy has both
    differences of the text (see the module docstring): lower < rho < upper.

    e: fraction of trials that pour at state 4 and finish without coffee; b: fraction that
    put the pot back at state 4. Valid while the rest of the frequency policy keeps the plan.
    """
    g = gamma
    lower = 1.0 - e * (1.0 - g ** 3)
    upper = 1.0 + (e * (1.0 - g ** 3) - b * (1.0 - g)) / g ** 3
    return lower, upper
