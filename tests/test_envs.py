"""The Gymnasium and PettingZoo environments (`testbed.envs`, issue 22).

The conventions are checked by the libraries' own checkers on every registered env in both
modes and on a task made by `testbed task new` with an arm; the same seed gives the same
trajectory (bit for bit in symbolic mode; the same steps and outcome in the physical scene);
the dynamics are checked where they could go wrong: the human goes on from the arm's step, a
race for one prop is a conflict, an impossible action is a penalised no-op, the scores add up.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml
from gymnasium.utils.env_checker import check_env

import testbed.envs as envs
from testbed.envs.assist_env import AssistEnv
from testbed.envs.baselines import FollowSuggestion, NoHelp, RandomMasked, episode
from testbed.envs.rewards import GOAL_REWARD, REFUSED_COST, TIME_COST
from testbed.envs.rules_digest import rules_digest
from testbed.errors import BadInput
from testbed.paths import tasks_dir
from testbed.tasks.loader import load_task

SHIPPED_WITH_AN_ARM = {"cube_sorting", "cube_stacking", "tabletop"}
BROKEN = Path(__file__).with_name("broken_tasks")


def _names(env) -> tuple[str, ...]:
    return env.unwrapped.action_names


def _scripted(env, plan: list[str]):
    """A policy that does `plan`'s assist actions in turn, each as soon as the mask allows it."""
    names, queue = _names(env), list(plan)

    def act(info) -> int:
        if queue and info["action_mask"][names.index(queue[0])]:
            return names.index(queue.pop(0))
        return len(names) - 1
    return act


def _run(env, seed: int, act) -> tuple[list, dict, float]:
    obs, info = env.reset(seed=seed)
    trail, total, done = [obs], 0.0, False
    while not done:
        obs, reward, term, trunc, info = env.step(act(info))
        trail.append((obs, reward))
        total += reward
        done = term or trunc
    return trail, info, total


# ----------------------------------------------------------------------------- registration


def test_every_shipped_task_with_an_arm_is_registered_with_its_version_and_digest():
    ids = envs.registered_ids()
    assert set(ids) == {f"testbed/{name}-v{envs.ENV_VERSION}" for name in SHIPPED_WITH_AN_ARM}
    spec = gym.spec("testbed/cube_stacking-v0")
    assert spec.kwargs["digest"] == rules_digest(load_task("cube_stacking"))
    env = gym.make("testbed/cube_stacking-v0", mode="symbolic")
    _, info = env.reset(seed=0)
    assert info["digest"] == spec.kwargs["digest"] and info["version"] == envs.ENV_VERSION
    env.close()


@pytest.mark.parametrize("env_id", sorted(f"testbed/{n}-v0" for n in SHIPPED_WITH_AN_ARM))
def test_check_env_passes_in_symbolic_mode(env_id):
    env = gym.make(env_id, mode="symbolic", render_mode="rgb_array")
    check_env(env.unwrapped)
    env.reset(seed=0)
    frame = env.render()
    assert frame.ndim == 3 and frame.dtype == np.uint8
    env.close()


@pytest.mark.parametrize("env_id", sorted(f"testbed/{n}-v0" for n in SHIPPED_WITH_AN_ARM))
def test_check_env_passes_in_physical_mode(env_id):
    env = gym.make(env_id, mode="physical", render_mode="rgb_array")
    check_env(env.unwrapped)
    obs, _ = env.reset(seed=1)
    assert obs["rgb"].shape == env.observation_space["rgb"].shape and obs["rgb"].max() > 0  # the overhead frame
    env.close()


def test_a_task_made_by_task_new_with_an_arm_and_an_assist_action_passes_the_checkers(tmp_path):
    from pettingzoo.test import parallel_api_test

    from testbed.authoring.scaffold import new_task

    folder = new_task("helped", folder=tmp_path).parent
    with pytest.raises(BadInput, match="robot"):  # the template has no arm yet
        envs.make(folder)
    file = folder / "task.yaml"
    doc = yaml.safe_load(file.read_text())
    doc["robot"] = {"model": "franka_panda/panda.urdf", "base": [0.0, 0.40], "yaw": -90}
    doc["props"][1]["stackable"] = True
    doc["actions"].insert(0, {"name": "bring cube", "motion": "stack", "target": "cube", "to": "cube_spot",
                              "assist": True, "says": "bring the cube inside",
                              "when": {"cube": "outside", "hand": "free"}, "then": {"cube": "inside"}})
    file.write_text(yaml.safe_dump(doc, sort_keys=False))
    env = envs.make(folder, mode="symbolic")
    assert _names(env) == ("bring cube", "wait")
    check_env(env.unwrapped)
    env.close()
    parallel_api_test(envs.parallel_env(folder), num_cycles=50)


def test_a_task_without_an_arm_or_that_does_not_validate_is_refused_with_the_validators_message():
    from testbed.authoring.validate import validate

    with pytest.raises(BadInput, match="assist: true"):
        envs.make("coffee_making")  # a robot, but no action it may do
    broken = BROKEN / "goal_unreachable"
    first = next(f for stage in validate(broken).stages[:2] for f in stage.findings)
    with pytest.raises(BadInput) as err:
        envs.make(broken)
    assert first.problem.expected in str(err.value)


def test_an_id_whose_task_file_changed_is_refused_naming_both_digests(tmp_path):
    folder = tmp_path / "cube_stacking"
    shutil.copytree(tasks_dir() / "cube_stacking", folder)
    before = rules_digest(load_task(folder))
    file = folder / "task.yaml"
    file.write_text(file.read_text().replace("rate: 0.2}", "rate: 0.25}", 1))
    with pytest.raises(BadInput, match=before) as err:
        AssistEnv(folder, digest=before)
    assert rules_digest(load_task(folder)) in str(err.value)


# ----------------------------------------------------------------------------- conventions


def test_the_parallel_env_passes_pettingzoos_api_test():
    from pettingzoo.test import parallel_api_test

    team = envs.parallel_env("cube_sorting")
    assert team.possible_agents == ["human", "robot"]
    parallel_api_test(team, num_cycles=200)


def test_two_copies_run_in_an_async_vector_env():
    vec = gym.vector.AsyncVectorEnv([lambda: gym.make("testbed/cube_sorting-v0", mode="symbolic")] * 2)
    try:
        obs, info = vec.reset(seed=[3, 4])
        assert obs["state"].shape[0] == 2
        for _ in range(30):
            obs, reward, term, trunc, info = vec.step(np.array([np.flatnonzero(m)[0] for m in info["action_mask"]]))
        assert np.isfinite(reward).all()
    finally:
        vec.close()


def test_the_same_seed_gives_the_same_trajectory_bit_for_bit_in_symbolic_mode():
    env = AssistEnv("cube_stacking", population="hasty")

    def trajectory(seed):
        policy = RandomMasked(seed)
        trail, info, _ = _run(env, seed, lambda info: policy.act(None, info))
        return trail, info["scores"]

    (a, sa), (b, sb), (c, _) = trajectory(7), trajectory(7), trajectory(8)
    assert sa == sb and len(a) == len(b)
    for x, y in zip(a[1:], b[1:]):
        assert x[1] == y[1] and all(np.array_equal(x[0][k], y[0][k]) for k in x[0])
    assert len(a) != len(c) or any(not np.array_equal(x[0]["state"], y[0]["state"]) for x, y in zip(a[1:], c[1:]))


def test_a_masked_random_episode_in_physical_mode_gives_the_same_steps_and_outcome_twice():
    env = gym.make("testbed/cube_sorting-v0", mode="physical", observations=("state", "reading"))
    outcomes = []
    for _ in range(2):
        policy = RandomMasked(5)
        _, info, total = _run(env, 5, lambda info: policy.act(None, info))
        outcomes.append((list(env.unwrapped.loop.backend.steps), info["scores"]["success"], round(total, 6)))
    env.close()
    assert outcomes[0] == outcomes[1]
    assert len(outcomes[0][0]) >= 4  # three sorts (by either) and the stop, at least


# ----------------------------------------------------------------------------- dynamics and scores


def test_no_help_is_the_human_alone_and_the_reward_adds_up():
    env = AssistEnv("cube_sorting")
    _, info, total = _run(env, 11, lambda info: len(info["action_mask"]) - 1)
    s = info["scores"]
    assert s["success"] and s["relative_efficiency"] == 1.0 and s["arm_share"] == 0.0 and s["conflicts"] == 0
    assert total == pytest.approx(-TIME_COST * s["time_s"] + GOAL_REWARD)


@pytest.mark.parametrize("mode", ["symbolic", "physical"])
def test_the_human_goes_on_from_the_arms_step_and_the_team_is_done_sooner(mode):
    """The careful human sorts red, green, blue; the arm sorts green at once: the human sorts red,
    goes on to blue (the arm is doing its next step) and stops, no step is flagged a correction,
    and the team beats the human alone."""
    env = AssistEnv("cube_sorting", mode=mode, population="careful",
                    observations=("state",) if mode == "physical" else None)
    _, info, _ = _run(env, 2, _scripted(env, ["sort green"]))
    env.close()
    s = info["scores"]
    assert s["success"] and s["arm_steps"] == 1 and s["human_steps"] == 2, s
    assert s["conflicts"] == 0 and s["corrections"] == 0 and s["relative_efficiency"] > 1.1, s


def test_an_arm_that_races_the_human_for_its_cube_is_a_conflict():
    env = AssistEnv("cube_sorting", population="careful")
    _, info, _ = _run(env, 2, _scripted(env, ["sort red"]))  # the cube the human is reaching for
    s = info["scores"]
    assert s["conflicts"] >= 1 and s["arm_steps"] == 0 and s["success"]


def test_an_impossible_action_is_a_no_op_with_a_penalty_never_an_exception():
    env = AssistEnv("cube_stacking", population="careful")
    obs, info = env.reset(seed=0)
    names = _names(env)
    impossible = names.index("remove red")  # nothing on the stack
    assert not info["action_mask"][impossible] and not obs["action_mask"][impossible]
    state = obs["state"].copy()
    _, reward, *_ , info = env.step(impossible)
    assert info["scores"]["refused"] == 1 and info["scores"]["arm_steps"] == 0
    assert reward <= -REFUSED_COST
    _, reward, *_, info = env.step(99)  # not an action at all
    assert info["scores"]["refused"] == 2
    assert state.shape == env.observation_space["state"].shape


def test_the_suggestion_following_arm_and_the_random_one_are_scored():
    env = AssistEnv("cube_sorting")
    rows = {p.name: [episode(env, p, s) for s in range(10)] for p in (NoHelp(), FollowSuggestion(), RandomMasked(1))}
    assert all(r["relative_efficiency"] == 1.0 for r in rows["no help"])
    follow = rows["suggestion-following"]
    assert sum(r["conflicts"] for r in follow) > 0  # it goes for the step the human is already doing
    assert any(r["arm_steps"] > 0 for r in rows["random (masked)"])


def test_maskable_ppo_takes_the_env_and_respects_its_mask():
    from sb3_contrib import MaskablePPO

    env = AssistEnv("cube_sorting", observations=("state",))
    model = MaskablePPO("MultiInputPolicy", env, n_steps=64, batch_size=32, seed=0, device="cpu")
    model.learn(total_timesteps=128)
    obs, info = env.reset(seed=3)
    for _ in range(20):
        action, _ = model.predict(obs, action_masks=env.action_masks())
        assert env.action_masks()[int(action)]
        obs, _, term, trunc, info = env.step(int(action))
        if term or trunc:
            obs, info = env.reset()


def test_the_arm_never_takes_a_cube_out_of_the_humans_hand():
    """The arm sets off for the cube the human is reaching for; the hand gets there first: the
    Panda finds it in the hand and goes home empty, as in the symbolic model (sooner than a full
    move), and the human's step is done."""
    from testbed.app.headless import Headless
    from testbed.sim.robot import ABORTED_TOTAL, MOVE_TOTAL
    from testbed.sim.world import HumanCommand, RobotAssist

    task = load_task("cube_sorting")
    with Headless(task, 1, []) as run:
        world = run.world
        world.submit(HumanCommand("sort red"))
        run.advance(0.3)  # the hand is on its way, the cube not yet in it
        assert world.task_state().areas["cube_red"] != "held"
        world.submit(RobotAssist.for_action(task, "sort red"))
        started = world.time
        run.step()
        while world.robot.busy:
            run.step()
        took = world.time - started
        while not world.idle:
            run.step()
        assert world.robot.held is None and abs(took - ABORTED_TOTAL) < 0.2 < MOVE_TOTAL - took
        red = world.task_state().areas["cube_red"]
    assert red == "inside"  # the human's cube, on its spot
