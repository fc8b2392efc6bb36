"""Where the project's data folders live (urdf/, tasks/).

The package is installed editable from the repository, so the folders sit beside it.
`TESTBED_TASKS` overrides the task folder (an author's own tasks elsewhere).
"""

from __future__ import annotations

import os
from pathlib import Path

PROJECT_ROOT = Path(__file__).resolve().parent.parent
URDF_DIR = PROJECT_ROOT / "urdf"


def tasks_dir() -> Path:
    """The folder that holds one sub-folder per task."""
    override = os.environ.get("TESTBED_TASKS")
    return Path(override) if override else PROJECT_ROOT / "tasks"
