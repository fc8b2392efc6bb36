"""The version of the environments and the digest of a task's rules, for env ids and `info`.

Light on purpose: `import testbed.envs` registers the shipped tasks' ids with their digests
without loading the simulator.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from testbed.intent.task_model import models_of
from testbed.tasks.digest import scene_digest
from testbed.tasks.spec import Task

ENV_VERSION = 0
"""The `-vN` of every env id: bump it when the dynamics, rewards or observations change."""


def rules_digest(task: Task) -> str:
    """16 hex digits of the task file and those it includes (every model's `when:` and `then:`,
    its populations), the scene it builds and ENV_VERSION."""
    h = hashlib.sha256(f"testbed.envs v{ENV_VERSION}\n".encode())
    files = {Path(task.path).resolve()}
    for model in models_of(task):
        files |= {Path(f).resolve() for f in (model.files or (model.file,))}
    for file in sorted(files):
        h.update(str(file.name).encode())
        h.update(file.read_bytes())
    h.update(scene_digest(task).encode())
    return h.hexdigest()[:16]
