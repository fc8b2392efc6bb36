"""The declarative intention model: states, actions and demonstrations from the task file.

The coffee model's file gives the paper's ten states and the effects of its state diagram
(section 4.1, Fig. 9); the cube model's the 16 ordered stacks of section 4.2; a fourth cube is
an edit of the YAML alone (65 stacks, a model that learns, a scene where the human stacks it);
the state space of five and six cubes is enumerated with arrays; and every fault of a model
section is one message naming the file and each field.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from testbed.errors import BadInput
from testbed.intent.features import stack_count
from testbed.intent.task_model import compile_model, model_of, models_of
from testbed.paths import tasks_dir
from testbed.tasks.loader import available_tasks, load_task

# The coffee model's effects as the paper's state diagram has them (section 4.1): state
# number, action -> next state number. Water on coffee powder is "cup with liquid" (10 -> 5).
PAPER_COFFEE_EFFECTS = {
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


def test_every_shipped_task_with_a_model_compiles():
    compiled = {name: [m.name for m in models_of(load_task(name))] for name in available_tasks()}
    assert compiled["coffee_making"] == ["coffee_making"]
    assert compiled["cube_stacking"] == ["cube_stacking"]
    assert compiled["tabletop"] == ["coffee_making", "cube_stacking"]  # from its includes
    assert compiled["bear_play"] == []


def test_the_coffee_file_gives_the_papers_ten_states_and_state_diagram():
    model = model_of(load_task("coffee_making"))
    task = model.task
    assert [s.number for s in task.states] == list(range(1, 11))
    effects = {(task.states[s].number, task.actions[a].name): task.states[s2].number
               for (s, a), s2 in task.effects.items()}
    assert effects == PAPER_COFFEE_EFFECTS
    assert task.states[task.start].number == 1 and {task.states[g].number for g in task.goal} == {6}
    assert {task.states[g].number for g in model.demonstration("task_2").task.goal} == {9}
    assert model.values(task.state_index(8)) == {"cup": "inside", "content": "powder", "hand": "spoon"}
    assert [c.action for c in model.cues] == ["pour water", "spoon up coffee"]
    assert model.keep == ("coffee_can", "cup")


def test_the_cube_file_gives_the_sixteen_ordered_stacks_with_generated_names():
    model = model_of(load_task("cube_stacking"))
    names = [s.name for s in model.task.states]
    assert len(names) == 16 and names[:5] == ["empty", "blue", "green", "red", "blue, green"]
    assert names[-1] == "red, green, blue"
    assert [model.task.states[g].name for g in model.task.goal] == ["blue, green, red"]


def test_compiling_twice_gives_the_same_model():
    a, b = (model_of(load_task("cube_stacking")) for _ in range(2))
    assert np.array_equal(a.task.successor, b.task.successor)
    assert a.task.states == b.task.states


# ----------------------------------------------------------------------------- more cubes


def cubes_task(folder: Path, colours: tuple[str, ...]) -> Path:
    """A copy of cube_stacking with one more cube per colour past the third: an edit of the
    YAML text alone (a prop line, the word -> prop map, the goal and the plan)."""
    text = (tasks_dir() / "cube_stacking" / "task.yaml").read_text()
    extra = colours[3:]
    spots = [(0.31, 0.31), (0.45, 0.15), (0.45, -0.01), (0.45, -0.17), (0.45, 0.31)]
    props = "".join(f"  - {{name: cube_{c}, model: cube.urdf, position: [{x}, {y}], colour: {c}, "
                    f"stackable: true}}\n" for c, (x, y) in zip(extra, spots))
    text = text.replace("\n# Table 4's", props + "\n# Table 4's", 1)
    text = text.replace("red: cube_red}", "red: cube_red" + "".join(f", {c}: cube_{c}" for c in extra) + "}", 1)
    text = text.replace("goal: {stack: [cube_blue, cube_green, cube_red]}",
                        "goal: {stack: [" + ", ".join(f"cube_{c}" for c in colours) + "]}")
    text = text.replace("plan: [place blue, place green, place red, stop]",
                        "plan: [" + ", ".join(f"place {c}" for c in colours) + ", stop]")
    folder.mkdir()
    path = folder / "task.yaml"
    path.write_text(text.replace("name: cube_stacking", f"name: {folder.name}", 1))
    return path


def test_a_fourth_yellow_cube_from_yaml_alone_gives_65_ordered_stacks(tmp_path):
    path = cubes_task(tmp_path / "four_cubes", ("blue", "green", "red", "yellow"))
    task = load_task(path)
    assert "place yellow" in task.actions and task.actions["remove yellow"].target == "cube_yellow"
    model = model_of(task)
    sizes = [len(model.values(s)["stack"]) for s in range(model.task.n_states)]
    assert model.task.n_states == 65 == 1 + 4 + 12 + 24 + 24
    assert [sizes.count(k) for k in range(5)] == [1, 4, 12, 24, 24]
    assert [model.task.states[g].name for g in model.task.goal] == ["blue, green, red, yellow"]
    from testbed.intent.compiled import learned_policy

    learned = learned_policy(model)  # compiled into the copy's folder (nothing recorded there: symbolic)
    assert learned.source == "symbolic" and learned.path == path.parent / "compiled" / "blue_green_red.json"
    assert learned.path.is_file() and learned.trials == 100
    assert learned.method == "irl" and learned.demonstrated_is_optimal
    policy = learned.policy_names()
    by_name = {s.name: policy[i] for i, s in enumerate(model.task.states)}
    assert [by_name[k] for k in ("empty", "blue", "blue, green", "blue, green, red", "blue, green, red, yellow")] \
        == ["place blue", "place green", "place red", "place yellow", "stop"]


@pytest.mark.parametrize("n", [5, 6])
def test_five_and_six_cubes_are_enumerated_whole(tmp_path, n):
    colours = ("blue", "green", "red", "yellow", "purple", "black")[:n]
    model = model_of(load_task(cubes_task(tmp_path / f"cubes_{n}", colours)))
    assert model.task.n_states == stack_count(n) == {5: 326, 6: 1957}[n]
    mdp = model.task.nominal_mdp()
    # each stack of k cubes can take n - k more, lose its top (k > 0) or stop
    sizes = np.array([len(model.values(s)["stack"]) for s in range(model.task.n_states)])
    assert np.array_equal(model.task.available.sum(axis=1), (n - sizes) + (sizes > 0) + 1)
    assert mdp.n_states == model.task.n_states


def test_the_human_stacks_a_fourth_cube_in_the_scene_and_perception_reads_it(tmp_path):
    """The four-cube copy in the real scene: the simulated human stacks all four, the model
    suggests each next cube from what the camera sees, and the same predicates evaluated on
    the simulator's ground truth give the state perception read."""
    from testbed.app.headless import Headless
    from testbed.app.intent_agent import IntentAgent
    from testbed.app.perception_agent import PerceptionAgent
    from testbed.app.readings import reading_from_truth

    task = load_task(cubes_task(tmp_path / "four_cubes", ("blue", "green", "red", "yellow")))
    perception = PerceptionAgent()
    intent = IntentAgent(perception)
    said = []
    with Headless(task, 4, [perception, intent]) as run:
        run.advance(0.6)
        said.append(intent.current().action_name)
        for colour in ("blue", "green", "red", "yellow"):
            run.perform(f"place {colour}")
            said.append(intent.current().action_name)
        assert run.world.task_state().stack == ("cube_blue", "cube_green", "cube_red", "cube_yellow")
        watch = intent.active
        truth = watch.tracker.encoder.encode(reading_from_truth(run.world))
    model = watch.fitted.model
    assert said == ["place blue", "place green", "place red", "place yellow", "stop"]
    assert watch.tracker.state == truth == model.task.state_index("blue, green, red, yellow")
    assert [model.task.actions[s.action].name for s in watch.tracker.steps] == [
        "place blue", "place green", "place red", "place yellow"]


# ----------------------------------------------------------------------------- faults


def _edit(path: Path, change) -> None:
    data = yaml.safe_load(path.read_text())
    change(data)
    path.write_text(yaml.safe_dump(data, sort_keys=False))


def _action(data, name):
    return next(a for a in data["actions"] if a["name"] == name)


def _demo(data, name):
    return next(d for d in data["model"]["demonstrations"] if d["name"] == name)


COFFEE_FAULTS = {
    "unreadable_area": (lambda d: d["model"]["features"]["cup"]["values"].append("on_shelf"),
                        ["model.features.cup.values[3]", "an area perception can read", "'on_shelf'"]),
    "unreadable_content": (lambda d: d["model"]["features"]["content"]["values"]["liquid"].append("tea"),
                           ["model.features.content.values.liquid[2]", "a content perception can read", "'tea'"]),
    "unknown_feature_kind": (lambda d: d["model"]["features"]["cup"].update(kind="colour"),
                             ["model.features.cup.kind", "'colour'"]),
    "misspelt_model_field": (lambda d: d["model"].update(goals={}), ["model.goals", "no such field"]),
    "condition_on_no_feature": (lambda d: _action(d, "grasp cup")["when"].update(hands="free"),
                                ["actions[0] (grasp cup).when.hands", "a feature of the model"]),
    "condition_bad_value": (lambda d: _action(d, "grasp cup")["when"].update(hand="kettle"),
                            ["actions[0] (grasp cup).when.hand", "'kettle'"]),
    "effect_bad_value": (lambda d: _action(d, "pour water")["then"].update(content="tea"),
                         ["actions[3] (pour water).then.content", "'tea'"]),
    "precondition_never_met": (lambda d: _action(d, "grasp spoon")["when"].update(cup="hand"),
                               ["actions[5] (grasp spoon).when", "none of the", "reachable states"]),
    "goal_unreachable": (lambda d: d["model"].update(goal={"cup": "outside", "content": "liquid"}),
                         ["model.goal", "a goal that the start can reach", "the start reaches 10",
                          "1 (cup outside, hand free)"]),
    "plan_breaks_a_precondition": (lambda d: _demo(d, "task_3")["plan"].insert(1, "grasp spoon"),
                                   ["model.demonstrations[2] (task_3).plan[1] (grasp spoon)",
                                    "possible in state 2 (cup in hand)"]),
    "plan_unknown_action": (lambda d: _demo(d, "task_1")["plan"].insert(3, "brew"),
                            ["model.demonstrations[0] (task_1).plan[3]", "'brew'"]),
    "plan_without_stop": (lambda d: _demo(d, "task_1")["plan"].pop(),
                          ["model.demonstrations[0] (task_1).plan", "ends with stop"]),
    "imperfection_at_no_state": (lambda d: _demo(d, "task_1")["imperfections"][0].update(at=42),
                                 ["model.demonstrations[0] (task_1).imperfections[0]", ".at", "42"]),
    "imperfection_detour_breaks": (lambda d: _demo(d, "task_2")["imperfections"][0].update(do=["pour water"]),
                                   ["model.demonstrations[1] (task_2).imperfections[0]", ".do[0] (pour water)"]),
    "rates_over_one": (lambda d: _demo(d, "task_3")["imperfections"][0].update(rate=0.9),
                       ["model.demonstrations[2] (task_3).imperfections", "at most 1", "1.1"]),
    "unknown_learn_from": (lambda d: d["model"].update(learn_from="task_9"), ["model.learn_from", "'task_9'"]),
    "cue_on_a_changing_action": (lambda d: _action(d, "grasp cup").update(cue={"near": "cup"}),
                                 ["actions[0] (grasp cup).cue", "leaves some state unchanged"]),
    "ambiguous_state_number": (lambda d: d["model"]["states"][2]["when"].pop("hand"),
                               ["model.states[2].when", "pick out one reachable state", "states match"]),
    "two_stops": (lambda d: d["actions"].append({"name": "rest", "motion": "stop"}),
                  ["actions", "exactly one action with motion stop", "stop, rest"]),
}

CUBE_FAULTS = {
    "push_without_precondition": (lambda d: d["actions"][0].pop("when"),
                                  ["actions[0] (place {target}) as 'place blue'.then",
                                   "an effect defined wherever the precondition holds", "none in state 2 (blue)"]),
    "stack_of_a_prop_not_stackable": (lambda d: d["model"]["features"]["stack"].update(
        of=dict(d["model"]["features"]["stack"]["of"], table="table")),
                                      ["model.features.stack.of", "'table'"]),
    "start_no_value": (lambda d: d["model"].update(start={"stack": [1, 2]}), ["model.start.stack", "[1, 2]"]),
}


#: Faults of the milk-tea task's substances, mixtures and containers (a task file alone).
MILK_TEA_FAULTS = {
    "undeclared_supply": (lambda d: d["props"][0].update(supplies="coffee"),
                          ["props[0] (teapot).supplies", "a substance of the task", "'coffee'"]),
    "undeclared_content": (lambda d: d["props"][2].update(content="soup"), ["props[2] (cup).content", "'soup'"]),
    "empty_as_a_substance": (lambda d: d["substances"].update(empty={"colour": "white", "form": "liquid"}),
                             ["substances.empty", "a name other than empty"]),
    "bad_colour": (lambda d: d["substances"]["tea"].update(colour=[2, 0, 0]), ["substances.tea.colour", "0..1"]),
    "bad_form": (lambda d: d["substances"]["tea"].update(form="gas"), ["substances.tea.form", "'gas'"]),
    "mixture_of_nothing": (lambda d: d["mixtures"][0].update(of=["tea", "honey"]),
                           ["mixtures[0].of[1]", "'honey'"]),
    "mixture_made_of_itself": (lambda d: d["mixtures"].append({"of": ["milk_tea", "tea"], "gives": "milk"}),
                               ["mixtures", "out of itself"]),
    "pour_from_a_solid": (lambda d: d["substances"]["tea"].update(form="solid"),
                          ["actions[1] (pour tea).target", "a prop that supplies a liquid"]),
    "a_source_with_no_spout": (lambda d: d["props"][1].update(model="coffee_can.urdf"),
                               ["props[1] (jug).model", "the links a source of a liquid needs (spout)",
                                "coffee_can.urdf has no spout"]),
    "a_container_with_no_mouth": (lambda d: d["props"][2].update(model="cube.urdf"),
                                  ["props[2] (cup).model", "a container needs (content, opening)"]),
    "content_value_undeclared": (lambda d: d["model"]["features"]["content"]["values"].append("soup"),
                                 ["model.features.content.values", "'soup'"]),
}


FAULTS = {"coffee_making": COFFEE_FAULTS, "cube_stacking": CUBE_FAULTS, "milk_tea": MILK_TEA_FAULTS}


@pytest.mark.parametrize("task, case", [(task, c) for task, faults in FAULTS.items() for c in sorted(faults)])
def test_a_faulty_model_is_one_message_naming_the_file_and_each_field(task_copy, task, case):
    path = task_copy(task)
    change, fragments = FAULTS[task][case]
    _edit(path, change)
    with pytest.raises(BadInput) as err:
        models_of(load_task(path))
    message = err.value.message
    assert str(path) in message
    for fragment in fragments:
        assert fragment in message, f"{fragment!r} not in:\n{message}"


def test_every_fault_of_a_file_is_listed_at_once(task_copy):
    path = task_copy("coffee_making")

    def several(d):
        _action(d, "grasp cup")["when"].update(hand="kettle")
        d["model"]["features"]["cup"]["values"].append("on_shelf")

    _edit(path, several)
    with pytest.raises(BadInput) as err:
        models_of(load_task(path))
    assert len(err.value.problems) == 2
    assert "'kettle'" in err.value.message and "'on_shelf'" in err.value.message


def test_a_faulty_model_exits_2_from_the_command_line(task_copy):
    path = task_copy("coffee_making")
    _edit(path, COFFEE_FAULTS["goal_unreachable"][0])
    out = subprocess.run([sys.executable, "-m", "testbed.cli", "policy", str(path)], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 2, out.stdout + out.stderr
    assert str(path) in out.stderr and "model.goal" in out.stderr and "Traceback" not in out.stderr


def test_an_included_tasks_model_is_compiled_with_its_own_actions():
    task = load_task("tabletop")
    coffee, cubes = (compile_model(task, declared) for declared in task.models)
    assert coffee.task.wording["stop"] == "stop: the task is done"
    assert cubes.task.wording["stop"] == "stop: the stack is done"
    assert coffee.folder.name == "coffee_making" and cubes.folder.name == "cube_stacking"
