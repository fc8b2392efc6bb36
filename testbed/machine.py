"""What machine a benchmark ran on (printed with every benchmark's JSON)."""

from __future__ import annotations

import os
import platform
import sys


def describe_machine() -> dict:
    """Platform, processor, CPU count and the versions that matter for the timings."""
    out = {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
           "cpus": os.cpu_count(), "python": platform.python_version()}
    for name in ("numpy", "torch", "pybullet", "viser", "cvxpy"):
        module = sys.modules.get(name)
        if module is not None and hasattr(module, "__version__"):
            out[name] = module.__version__
    return out
