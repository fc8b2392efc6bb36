"""Many independent jobs on one machine or a Ray cluster: nothing lost, nothing run twice.

`scheduler.run_jobs(pool, fn, jobs)` maps a module-level function over plain-data jobs and
yields one `Outcome` per job as it finishes: its value, or the error that stopped it (it
raised, it ran past the job timeout and its worker was killed, or its worker died twice: a job
whose worker dies is retried once on another). The pools (`local.SerialPool`,
`local.ProcessPool`, `ray_pool.RayPool`, made by name by `backends.make_pool`) meet
`pool.Pool`: they only start jobs, report what happened to them (`pool.Event`) and kill them;
the bookkeeping is the scheduler's, the same for every backend. `testbed sweep`,
`testbed task record` and `testbed task validate --physical` run on it. Only the function's
name and the job travel to a worker, never live objects: each worker builds its own scene.

What a batch run's folder keeps honest lives here too: `code_digest` (the digest of the code
that made a row, which every row of a sweep, an evaluation and a recording carries) and
`folder_lock` (one process writes a results folder at a time).

Infrastructure under sweep and authoring: it imports nothing of the project but its errors,
and names its own parameters in them (`workers`, `backend`, `address`), never a flag.
"""
