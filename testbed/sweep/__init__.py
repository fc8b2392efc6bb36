"""`testbed sweep`: how often a scenario passes, over seeds and perception noise.

Every (scenario, seed, noise) is one job (`grid.py`), run in a fresh scene of its own
(`job.py`: the world and the noise seeded by the job's seed alone, so a row does not depend on
which worker ran it or when) on any backend of `testbed.batch`. Each finished job appends one
row to `results.jsonl` in the output folder (`results.py`): a sweep resumed with the same
folder runs only the jobs that have no row yet, and the finished file is sorted by job. Then
`summary.py` gives the pass rate per scenario and noise level with its 95 % interval, and
`plot.py` draws pass rate against noise, one line per scenario.
"""
