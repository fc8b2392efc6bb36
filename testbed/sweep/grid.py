"""The jobs of a sweep: every (scenario file, seed, noise level, image fault) once, as plain data.

`--seeds 0-99` (ranges and single seeds, comma separated: `0-4,10,20-22`),
`--perception-noise 0,0.05,0.1,0.2` (rates in [0, 1]) and `--fault light=0,0.25,0.5` (a fault
of `perception/faults.py` and its levels; one `--fault` per fault) are parsed here; a bad one
is a `BadInput` naming the argument. Faults are axes of their own, one at a time: each level of
each fault is a condition, beside the one without faults (a level of 0), and each condition
runs at every noise rate. A job's seed seeds both the world (the human's speed, aim and
timing vary with it) and the perception noise, in place of the scenario file's own `seed`;
without `--seeds` a scenario runs at its file's seed, as `testbed scenario run` does. A job
names its file relative to the project (as every machine of a cluster has it) and carries a
digest of the scenario and task files, which the worker checks against its own copy.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from pathlib import Path

from testbed.errors import BadInput, Problem
from testbed.paths import PROJECT_ROOT


#: At most this many seeds in one --seeds argument: a typo like 0-1000000 is refused, not run.
MAX_SEEDS = 100_000


@dataclass(frozen=True, order=True)
class SweepJob:
    """One run of one scenario: what a worker needs, as plain data. Jobs sort by their key
    (file, method, noise, fault, seed): the order of the results file."""

    file: str  # relative to the project root where it lies inside it, else absolute
    method: str
    noise: float
    seed: int
    digest: str  # of the scenario file and its task file, as the sweep read them
    fault: str = ""  # image faults, `light=0.5` ('' for none: perception/faults.fault_label)

    @property
    def key(self) -> tuple[str, str, float, str, int]:
        return (self.file, self.method, self.noise, self.fault, self.seed)

    def path(self) -> Path:
        """The file on this machine (a relative name is the project's own)."""
        path = Path(self.file)
        return path if path.is_absolute() else PROJECT_ROOT / path


def key_of(row: dict) -> tuple[str, str, float, str, int]:
    return (row["file"], row["method"], float(row["noise"]), row.get("fault") or "", int(row["seed"]))


def parse_seeds(seeds: str) -> tuple[int, ...]:
    """`0-99`, `3`, `0-4,10`: the seeds in the order given, each once."""
    out: list[int] = []
    for part in (p.strip() for p in seeds.split(",")):
        low, dash, high = part.partition("-")
        if not part or not low.strip().isdigit() or (dash and not high.strip().isdigit()):
            raise BadInput("seeds", Problem("", "seeds and ranges of seeds, like 0-99 or 0-4,10 "
                                                "(whole numbers from 0)", repr(seeds)))
        first, last = int(low), int(high) if dash else int(low)
        if last < first:
            raise BadInput("seeds", Problem("", f"a range from low to high ({last}-{first}?)", repr(part)))
        if last - first + 1 + len(out) > MAX_SEEDS:
            raise BadInput("seeds", Problem("", f"at most {MAX_SEEDS} seeds", repr(seeds)))
        out.extend(range(first, last + 1))
    return tuple(dict.fromkeys(out))


def parse_noise(perception_noise: str) -> tuple[float, ...]:
    """`0,0.05,0.1`: the rates at which perception's readings are replaced by wrong ones."""
    rates: list[float] = []
    for part in (p.strip() for p in perception_noise.split(",")):
        try:
            rate = float(part)
        except ValueError:
            rate = math.nan
        if not 0.0 <= rate <= 1.0:
            raise BadInput("perception_noise", Problem("", "rates in [0, 1], comma separated, like 0,0.05,0.1",
                                                       repr(part)))
        rates.append(rate)
    return tuple(dict.fromkeys(rates))


def parse_fault_axes(specs: list[str] | None) -> tuple[str, ...]:
    """`["light=0,0.25,0.5", "sensor=0.5"]`: the conditions, each a fault label ('' for none,
    the level 0 of any fault), in the order given, each once."""
    from testbed.perception.faults import fault_label, parse_faults

    conditions: list[str] = []
    for spec in specs or ():
        name, eq, levels = spec.partition("=")
        if not eq or not levels.strip():
            raise BadInput("--fault", Problem("", "a fault and its levels, like light=0,0.25,0.5", repr(spec)))
        for level in levels.split(","):
            conditions.append(fault_label(parse_faults(f"{name.strip()}={level.strip()}")))
    return tuple(dict.fromkeys(conditions)) or ("",)


def name_of(path: Path) -> str:
    """How a job names its file: relative to the project root where it lies inside it."""
    resolved = path.resolve()
    try:
        return resolved.relative_to(PROJECT_ROOT).as_posix()
    except ValueError:
        return str(resolved)


def digest(scenario_file: Path, task_file: Path, method: str) -> str:
    """What a job's row was made from: the scenario and task files, and the predictor (for one
    that does not ship, its source too: an edited predictor file is another predictor)."""
    from testbed.predict.loading import load_predictor

    spec = load_predictor(method)
    h = hashlib.sha256(f"{method}\n".encode() if spec.shipped else f"{method} {spec.digest}\n".encode())
    for path in (scenario_file, task_file):
        h.update(Path(path).read_bytes())
    return h.hexdigest()[:16]


def plan(files: list[Path], seeds: tuple[int, ...] | None, noises: tuple[float, ...],
         method: str = "irl", faults: tuple[str, ...] = ("",)) -> list[SweepJob]:
    """Every job of the sweep, sorted. Each file is loaded and checked first (BadInput for a
    bad one: nothing has run yet)."""
    from testbed.tasks.scenario import load_scenario

    from testbed.predict.loading import load_predictor

    load_predictor(method)  # a predictor that does not load: BadInput before any job
    if not files:
        raise BadInput("files", Problem("", "at least one scenario file", "none"))
    jobs = []
    for path in dict.fromkeys(Path(f) for f in files):
        scenario = load_scenario(path)
        if not scenario.steps:
            raise BadInput(path, Problem("steps", "a scenario with steps (an intention scenario)", "none"))
        name, sig = name_of(path), digest(path, Path(scenario.task.path), method)
        for noise in noises:
            for fault in faults:
                for seed in seeds if seeds is not None else (scenario.seed,):
                    jobs.append(SweepJob(name, method, noise, seed, sig, fault))
    return sorted(set(jobs), key=lambda j: j.key)
