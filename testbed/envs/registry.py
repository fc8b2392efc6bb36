"""The env ids: `testbed/<task>-v<ENV_VERSION>` for every shipped task with an arm and an assist
action, registered with Gymnasium on import; `make(PATH)` for any task folder; `parallel_env`.

A task qualifies when its file has a robot and an action with `assist: true`; whether it
validates and whether the arm can really do the action is checked when an env is made (the
validator's message, `team_task.load_team_task`). Each registration's kwargs hold the task's
file and its rules digest: an env made from an id whose task file has changed since is
refused, naming both digests.
"""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym

from testbed.envs.rules_digest import ENV_VERSION, rules_digest
from testbed.errors import BadInput
from testbed.tasks.loader import available_tasks, load_task, task_path

NAMESPACE = "testbed"
ENTRY_POINT = "testbed.envs.assist_env:AssistEnv"


def env_id(task_name: str, namespace: str = NAMESPACE) -> str:
    return f"{namespace}/{task_name}-v{ENV_VERSION}"


def register_shipped() -> list[str]:
    """Register every shipped task with a robot and an assist action; the ids registered."""
    ids = []
    for name in available_tasks():
        try:
            task = load_task(name)
        except BadInput:
            continue  # `testbed task validate` says why; an env of it is refused when made
        if task.robot is None or not any(a.assist for a in task.actions.values()):
            continue
        ids.append(_register(env_id(task.name), task.path, rules_digest(task)))
    return ids


def registered_ids() -> list[str]:
    return sorted(k for k in gym.registry if k.startswith(f"{NAMESPACE}/"))


def _register(id_: str, path: str, digest: str) -> str:
    if id_ not in gym.registry:
        gym.register(id=id_, entry_point=ENTRY_POINT, kwargs={"task": path, "digest": digest},
                     disable_env_checker=False, order_enforce=True)
    return id_


def make(task: str | Path, mode: str = "symbolic", **kwargs) -> gym.Env:
    """The arm's env for any task folder (or task.yaml, or a shipped task's name), through
    `gymnasium.make` (its checks and wrappers), under an id that carries the rules digest:
    `testbed-local/<task>.<digest>-v<ENV_VERSION>`. BadInput with the validator's findings for a
    task that does not validate, or names what an env needs that the task lacks."""
    from testbed.envs.team_task import load_team_task

    team = load_team_task(task_path(task), kwargs.pop("population", None))
    id_ = env_id(f"{team.name}.{team.digest}", namespace="testbed-local")
    _register(id_, team.task.path, team.digest)
    return gym.make(id_, mode=mode, population=team.population, **kwargs)


def parallel_env(task: str | Path = "cube_stacking", mode: str = "symbolic", **kwargs):
    """The PettingZoo ParallelEnv (agents human and robot) for a task name or folder."""
    from testbed.envs.team_parallel import TeamParallelEnv
    from testbed.envs.team_task import load_team_task

    return TeamParallelEnv(load_team_task(task_path(task), kwargs.pop("population", None)), mode=mode, **kwargs)
