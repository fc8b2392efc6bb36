"""Many independent jobs on one machine or a Ray cluster: nothing lost, nothing run twice.

`scheduler.run_jobs(pool, fn, jobs)` maps a module-level function over plain-data jobs and
yields one `Outcome` per job as it finishes: its value, or the error that stopped it (it
raised, it ran past the job timeout and its worker was killed, or its worker died twice: a job
whose worker dies is retried once on another). The pools (`local.SerialPool`,
`local.ProcessPool`, `ray_pool.RayPool`) only start jobs, report what happened to them and
kill them; the bookkeeping is the scheduler's, the same for every backend. `testbed sweep`
and `testbed task record` run on it. Only the function's name and the job travel to a worker,
never live objects: each worker builds its own scene.
"""
