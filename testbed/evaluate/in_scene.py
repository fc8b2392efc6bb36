"""The wrong steps played in the scene (`testbed evaluate --in-scene`): through the camera and perception.

The same suite as `wrong_steps.py`, each case a run of the real scene: the simulated human
performs the plan up to the case's state and then the wrong action; the intention agent reads
the frames, its predictor suggests (fitted for the scene as `testbed run` fits it), and the
suggestion's correction flag is what the browser would show. Then the human does whatever is
suggested, action after action (an action the model refuses ends the run), until the
suggestion is to stop; the run recovered if the scene, read through the model's predicates on
the simulator's ground truth (for scoring only), is then in the goal. The plain plan, played
the same way, counts the corrections shown where nothing went wrong. One job a case, on the
sweep backends; at the job's noise level each frame's reading is corrupted as
`--perception-noise` does.
"""

from __future__ import annotations

import functools

from testbed.errors import BadInput
from testbed.evaluate.wrong_steps import STEP_LIMIT, suite
from testbed.predict.task_view import predictor_task, symbolic_task


@functools.cache
def _perception():
    """One perception agent per worker process, on one thread (as the sweep's)."""
    import torch

    from testbed.app.perception_agent import PerceptionAgent

    torch.set_num_threads(1)
    return PerceptionAgent()


def play(job, model, scene_task) -> list[dict]:
    """The rows of one in-scene job: the plain plan (fold -1) or the suite's case `fold`."""
    from testbed.app.headless import Headless
    from testbed.app.intent_agent import IntentAgent
    from testbed.app.readings import reading_from_truth
    from testbed.intent.reading_noise import ReadingNoise

    task = predictor_task(model, job.demonstration, seed=job.seed)
    names = task.actions
    perception = _perception()
    noise = ReadingNoise(job.noise, job.seed + job.fold) if job.noise > 0 else None
    intent = IntentAgent(perception, job.predictor, noise, models=(model.name,))
    plan = [names[a] for a in task.plan]
    with Headless(scene_task, job.seed + max(job.fold, 0), [perception, intent]) as run:
        run.advance(0.6)
        if job.fold < 0:
            alarms = 0
            for name in plan:
                run.perform(name)
                shown = intent.current()
                alarms += int(shown is not None and shown.off_plan)
            if intent.fault is not None:
                raise intent.fault
            return [{"kind": "plain", "scene": True, "steps": len(plan), "false_alarms": alarms}]
        case = suite(task)[job.fold]
        for name in plan[:case.done]:
            run.perform(name)
        run.perform(names[case.action])
        shown = intent.current()
        flagged = bool(shown is not None and shown.off_plan)
        encoder = model.encoder(job.demonstration)
        after = encoder.encode(reading_from_truth(run.world))
        to_goal = symbolic_task(task).distances(task.goal)
        row = {"kind": "wrong", "scene": True, "case": case.key, "flagged": flagged}
        if after is None or not to_goal[after] < float("inf"):
            return [{**row, "recoverable": False, "recovered": None, "extra_steps": None}]
        shortest, taken, recovered = int(to_goal[after]) + 1, 0, False
        while taken < shortest + STEP_LIMIT:
            shown = intent.current()
            if shown is None:
                break
            taken += 1
            try:
                run.perform(shown.action_name)
            except BadInput:
                break  # a suggestion the model refuses here
            if shown.action == task.stop:
                recovered = encoder.encode(reading_from_truth(run.world)) in task.goal
                break
        if intent.fault is not None:
            raise intent.fault
        return [{**row, "recoverable": True, "recovered": recovered,
                 "extra_steps": taken - shortest if recovered else None}]
