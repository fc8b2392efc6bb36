"""One sweep job in a worker: the scenario in a fresh scene, and its result row.

The row (one JSON object) holds what the job was, what came of it and, under `run`, what was
measured on the machine that ran it:

    file, scenario, task, method, seed, noise, fault,
    digest                 the job (fault: the image faults, `light=0.5`, '' for none)
    passed                 true / false; null when the job could not finish (see error)
    steps, steps_passed    how many steps were checked, how many passed
    first_failure          the first step that failed: its index, the action, what was expected
                           and what was suggested instead, the states perception read and the
                           scene was in, the message; null when every step passed
    suggested              the suggestion at each step
    lag_s                  per step: simulated seconds from the scene's change to the
                           suggestion settling (`app/suggestion_log.py`)
    frames, corrupted      camera frames read, and how many of their readings noise replaced
    frame_faults           frames the `frames` fault dropped and delivered late ({} without it)
    error                  why the job did not finish (it raised, timed out, its worker died)
    run                    wall_s (the job's wall time), latency_ms (per step, the median wall
                           milliseconds from a frame to its suggestion), worker, attempts

Everything outside `run` depends only on the job: the same on any backend, in any order.
"""

from __future__ import annotations

import dataclasses
import functools
import time
import traceback

from testbed.sweep.grid import SweepJob

#: The part of a row that depends on the machine and the scheduling, not on the job.
MEASURED = "run"


def run_job(job: SweepJob) -> dict:
    """The job's row; a job that raises gives a row with its error (the sweep goes on)."""
    started = time.perf_counter()
    try:
        result = _run(job)
    except Exception as err:  # noqa: BLE001 - one job's failure is its row, not the sweep's end
        where = traceback.extract_tb(err.__traceback__)[-1]
        return error_row(job, f"{type(err).__name__}: {err} (at {where.filename}:{where.lineno})",
                         time.perf_counter() - started)
    return result_row(job, result, time.perf_counter() - started)


def _run(job: SweepJob):
    from testbed.app.scenario_runner import run_scenario
    from testbed.perception.faults import parse_label
    from testbed.sweep.grid import digest
    from testbed.tasks.scenario import load_scenario

    path = job.path()
    scenario = load_scenario(path)
    here = digest(path, scenario.task.path, job.method)
    if here != job.digest:
        raise RuntimeError(f"this worker's copy of {job.file} or its task file differs from the one the "
                           f"sweep read (digest {here}, not {job.digest}): run every machine from the same commit")
    scenario = dataclasses.replace(scenario, seed=job.seed)
    return run_scenario(scenario, job.method, job.noise, job.seed, _perception(), faults=parse_label(job.fault))


@functools.cache
def _perception():
    """One perception agent per worker process, on one thread (the workers share the cores,
    and one thread gives every backend the same arithmetic)."""
    import torch

    from testbed.app.perception_agent import PerceptionAgent

    torch.set_num_threads(1)
    return PerceptionAgent()


def _head(job: SweepJob) -> dict:
    return {"file": job.file, "method": job.method, "noise": job.noise, "fault": job.fault, "seed": job.seed,
            "digest": job.digest}


def result_row(job: SweepJob, result, wall_s: float) -> dict:
    failed = next((s for s in result.steps if not s.ok), None)
    first = None if failed is None else {
        "step": failed.index, "human": failed.human, "robot": failed.robot, "expected": failed.expected,
        "suggested": failed.suggested, "correction": failed.correction,
        "expected_correction": failed.expected_correction, "state": failed.state,
        "true_state": failed.true_state, "message": failed.message}
    return {**_head(job), "scenario": result.name, "task": result.task, "passed": result.passed,
            "steps": len(result.steps), "steps_passed": sum(s.ok for s in result.steps), "first_failure": first,
            "suggested": [s.suggested for s in result.steps], "lag_s": [s.lag_s for s in result.steps],
            "frames": result.frames, "corrupted": result.corrupted, "frame_faults": result.frame_faults,
            "error": None,
            MEASURED: {"wall_s": round(wall_s, 3), "latency_ms": [s.latency_ms for s in result.steps]}}


def error_row(job: SweepJob, error: str, wall_s: float) -> dict:
    scenario = job.file.rsplit("/", 1)[-1].removesuffix(".yaml")
    return {**_head(job), "scenario": scenario, "task": None, "passed": None, "steps": None, "steps_passed": None,
            "first_failure": None, "suggested": None, "lag_s": None, "frames": None, "corrupted": None,
            "frame_faults": None,
            "error": error, MEASURED: {"wall_s": round(wall_s, 3), "latency_ms": None}}


def deterministic(row: dict) -> dict:
    """The row without what was measured: equal for equal jobs, whatever ran them."""
    return {k: v for k, v in row.items() if k != MEASURED}
