"""`testbed evaluate`'s jobs: one predictor, one task's model, one noise level, one fold or the suite.

A job is plain data (what travels to a worker: names, numbers, the predictor's spec), and
`run_job` is the module-level function a pool maps over the jobs. It loads the task and its
recorded episodes (once per worker process for each task and noise level), fits the predictor
on the job's training episodes, and scores:

- a `next` job: the held-out fold, episode by episode (`next_action.py`);
- a `suite` job: the generated wrong steps and the plain plan (`wrong_steps.py`), the
  predictor fitted on every episode at the job's noise level.

With populations (`train` and `test` set), the episodes are the symbolic demonstrator's for
those populations (the task file's `populations:`): the predictor is fitted on `train`'s and
scored on held-out folds of `train` and on every episode of `test`.

A predictor that raises, or answers anything but a distribution over the actions, makes the
job's one row an error naming it, with the message; the run goes on.
"""

from __future__ import annotations

import functools
from dataclasses import asdict, dataclass

from testbed.intent.task_model import TaskModel, models_of
from testbed.predict.interface import Episode
from testbed.predict.loading import load_predictor
from testbed.predict.session import PredictorFault, Session, call
from testbed.predict.task_view import predictor_task, recorded_episodes, symbolic_episodes
from testbed.tasks.loader import load_task

from testbed.evaluate.next_action import folds_of, score_episodes
from testbed.evaluate.wrong_steps import run_suite, suite

KINDS = ("next", "suite", "scene")


@dataclass(frozen=True, order=True)
class EvalJob:
    predictor: str  # as asked for: a name, module:Class or file.py:Class
    digest: str  # of the predictor's source (a changed file is another predictor)
    task: str  # the task file
    model: str
    demonstration: str
    noise: float
    kind: str  # next, suite, or scene (one wrong step of the suite played in the scene)
    fold: int  # the held-out fold of a next job; a scene job's case of the suite (-1: the plain plan)
    folds: int
    seed: int
    train: str | None = None  # populations (None: the recorded demonstrations)
    test: str | None = None

    @property
    def key(self) -> tuple:
        return (self.predictor, self.digest, self.model, self.demonstration, self.noise, self.kind, self.fold,
                self.folds, self.seed, self.train, self.test)

    def head(self) -> dict:
        return asdict(self)


def plan_jobs(predictors: list[str], tasks: list[str], noises: tuple[float, ...], folds: int, seed: int,
              train: str | None = None, test: str | None = None, in_scene: bool = False) -> list[EvalJob]:
    """Every job, sorted: per predictor, each model of each task (its live demonstration), each
    noise level, every fold and the suite (and with `in_scene`, the plain plan and each case
    of the suite played in the scene). Predictors and tasks are loaded first (BadInput)."""
    specs = [load_predictor(p) for p in predictors]
    jobs = []
    for name in tasks:
        task = load_task(name)
        for model in models_of(task):
            demo = model.demonstration().name
            for population in (p for p in (train, test) if p is not None):
                model.population(population)  # BadInput naming the populations there are
            for spec in specs:
                for noise in noises:
                    for fold in range(folds):
                        jobs.append(EvalJob(spec.spec, spec.digest, task.path, model.name, demo, noise, "next", fold,
                                            folds, seed, train, test))
                    jobs.append(EvalJob(spec.spec, spec.digest, task.path, model.name, demo, noise, "suite", -1,
                                        folds, seed, train, test))
                    if in_scene:
                        cases = len(suite(predictor_task(model, demo)))
                        jobs += [EvalJob(spec.spec, spec.digest, task.path, model.name, demo, noise, "scene", k,
                                         folds, seed, train, test) for k in range(-1, cases)]
    return sorted(jobs)


@functools.lru_cache(maxsize=16)
def _model(task_file: str, model: str) -> TaskModel:
    return next(m for m in models_of(load_task(task_file)) if m.name == model)


@functools.lru_cache(maxsize=32)
def _episodes(task_file: str, model: str, demonstration: str, noise: float, seed: int,
              population: str | None) -> tuple[Episode, ...]:
    m = _model(task_file, model)
    if population is not None:
        return tuple(symbolic_episodes(m, demonstration, seed=seed, imperfections=m.population(population)))
    return tuple(recorded_episodes(m, demonstration, noise, seed))


def run_job(job: EvalJob) -> list[dict]:
    """The job's rows (an error row where the predictor fails)."""
    import torch

    torch.set_num_threads(1)  # the workers share the cores; one thread gives every backend the same numbers
    model = _model(job.task, job.model)
    spec = load_predictor(job.predictor)
    head = {"predictor": spec.name, "spec": job.predictor, "digest": job.digest, "task": model.name,
            "demonstration": job.demonstration, "noise": job.noise, "kind": job.kind, "fold": job.fold,
            "train": job.train, "test": job.test}
    episodes = () if job.kind == "scene" else _episodes(job.task, job.model, job.demonstration, job.noise,
                                                         job.seed, job.train)
    held_out = folds_of(len(episodes), job.folds, job.seed)[job.fold] if job.kind == "next" else []
    out = set(held_out)
    training = [e for k, e in enumerate(episodes) if k not in out]
    task = predictor_task(model, job.demonstration, seed=job.seed)
    try:
        if job.kind == "scene":
            from testbed.evaluate.in_scene import play

            return [{**head, **row} for row in play(job, model, load_task(job.task))]
        predictor = call(spec.name, spec.make)
        call(spec.name, predictor.fit, task, training)
        session = Session(predictor, task.n_actions, spec.name)
        if job.kind == "suite":
            rows = run_suite(session, task)
        else:
            rows = [{"kind": "next", "population": job.train, **r} for r in score_episodes(session, episodes, held_out)]
            if job.test is not None and job.fold == 0:  # the unseen partners, scored once
                unseen = _episodes(job.task, job.model, job.demonstration, job.noise, job.seed + 1, job.test)
                rows += [{"kind": "next", "population": job.test, **r}
                         for r in score_episodes(session, unseen, range(len(unseen)))]
    except PredictorFault as fault:
        return [{**head, "kind": job.kind, "error": str(fault)}]
    return [{**head, **row} for row in rows]
