"""Hashes of what a recording or a compiled model was made from.

A recording depends on the scene (table, areas, places, camera, hands, robot, bear, props and
their model files, the substances and what they mix into, and what each action makes the human
do), not on the intention model's `when` / `then`: `scene_digest`. A compiled model depends on
the task file that declares the model (and those it includes), the scene they build, the
recording it learned from, and the compiler's version: `compile_digest`. Edit what matters and
the digest changes; touch nothing and it does not.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import re
from pathlib import Path

from testbed.tasks.loader import resolve_model
from testbed.tasks.spec import Task

#: Bump when the compiled model's content changes for the same inputs.
COMPILER_VERSION = 2


def scene_digest(task: Task) -> str:
    """What the simulator and the camera are given: everything of the task but its models."""
    scene = {
        "table": dataclasses.asdict(task.table), "areas": dataclasses.asdict(task.areas), "places": task.places,
        "camera": dataclasses.asdict(task.camera), "human": dataclasses.asdict(task.human),
        "robot": dataclasses.asdict(task.robot) if task.robot else None,
        "bear": dataclasses.asdict(task.bear) if task.bear else None,
        "props": [dataclasses.asdict(p) for p in task.props],
        "actions": {name: [a.motion, a.target, a.to, a.into, a.source, a.behaviour, a.gesture]
                    for name, a in sorted(task.actions.items())},
        "models": sorted({task.table.model, *(p.model for p in task.props),
                          *(f"hand_{side}.urdf" for side in task.human.hands),
                          *(a.model for a in (task.robot, task.bear) if a is not None)}),
    }
    if task.substances:  # what the containers hold shows in the frames, and how it mixes
        scene["substances"] = dataclasses.asdict(task.substances)
    h = hashlib.sha256(json.dumps(scene, sort_keys=True, default=str).encode())
    for model in scene["models"]:
        path = resolve_model(model)
        if path is not None:
            for file in [path, *_meshes(path)]:
                h.update(file.read_bytes())
    return h.hexdigest()


def _meshes(urdf: Path) -> list[Path]:
    """The mesh files a URDF names (a changed mesh changes what the camera sees)."""
    text = urdf.read_text(errors="replace")
    names = sorted(set(re.findall(r'filename="([^"]+)"', text)))
    return [f for f in (urdf.parent / n for n in names) if f.is_file()]


def compile_digest(files: list[Path], recording: Path | None, source: str, scene: str,
                   sessions: Path | None = None) -> str:
    """The inputs of one compiled model: the task files that declare it (and those they
    include), the scene they build (`scene_digest`: a changed model file changes it), the
    recording it learned from, the people's sessions mixed in (if any), how it learned."""
    h = hashlib.sha256(f"compiler {COMPILER_VERSION} source {source} scene {scene}".encode())
    for f in files:
        h.update(Path(f).read_bytes())
    if recording is not None and recording.exists():
        h.update(recording.read_bytes())
    if sessions is not None:
        h.update(b"sessions " + (sessions.read_bytes() if sessions.exists() else b"none"))
    return h.hexdigest()
