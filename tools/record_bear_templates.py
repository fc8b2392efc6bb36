"""Record the bear's own eight arm behaviours as the DTW recogniser's templates.

    .venv/bin/python tools/record_bear_templates.py [--out testbed/hbkn/data/bear_templates.npz] [--seed 0]

The HBKN paper recognises a human arm behaviour as the robot behaviour with the least final
DTW distance (Section III): the templates are the robot's own motions. Here each of WB WO Po
Tch Pu Gr Re Th is run by the bear in a fresh `bear_play` scene (`BearBehaviour`), on the ball
(its right paw acts) and on the toy car (its left paw acts); Re and Th also from the paw
already holding the object (after a Gr), as the human releases or throws what it holds. The
paws are logged at the tracker's rate from the bear's own joint readings (proprioception, no
noise), the still head-turn at the start and the rest at the end trimmed off, and mapped
into the actor's frame (`features.to_body_frame`: x towards the human, left paw mirrored to
read as a right one). The file holds those body-frame paw trajectories; the recogniser turns
them into features when it loads them (`testbed/hbkn/templates.py`).

Deterministic: the same seed and code give the same file (checked by a test).
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from testbed.hbkn.constants import BEHAVIOURS
from testbed.hbkn.features import to_body_frame
from testbed.hbkn.templates import DEFAULT_TEMPLATES
from testbed.sim.tracker import RATE_HZ
from testbed.sim.world import PHYSICS_HZ, BearBehaviour, World

OBJECTS = ("ball", "toy_car")
STILL = 0.02  # m/s: paw speed below which a sample at either end counts as rest


@dataclass(frozen=True)
class BearTemplate:
    label: str
    target: str
    held: bool
    side: str  # the acting paw
    paws: np.ndarray  # (n, 6): acting paw xyz, other paw xyz, bear's body frame (mirrored if left)
    obj: np.ndarray  # (n, 3): the object's position, same frame


def record_one(label: str, target: str, held: bool, seed: int = 0, task: str = "bear_play") -> BearTemplate:
    every = int(round(PHYSICS_HZ / RATE_HZ))
    with World.build(task, seed=seed) as world:
        bear = world.bear
        world.advance(0.5)
        if held:
            world.submit(BearBehaviour("Gr", target))
            world.run_until_idle()
            if bear.held != target:
                raise RuntimeError(f"the bear could not grasp {target} for the held {label} template")
            world.advance(0.5)
        world.submit(BearBehaviour(label, target))
        world.step()
        log, obj_log = [], []
        prop = world.props[target]
        while bear.busy:
            log.append([bear.body.link_pose(f"{s}_paw").position for s in ("right", "left")])
            obj_log.append(prop.pose().position)
            world.step(every)
        log.append([bear.body.link_pose(f"{s}_paw").position for s in ("right", "left")])
        obj_log.append(prop.pose().position)
        outcome = bear.outcome
        base = bear.body.pose().position
        heading = float(np.arctan2(bear.forward[1], bear.forward[0]))
    side = "right" if label == "WB" else (outcome.side or "right")  # WB: both paws act; the right one leads
    log = np.array(log)  # n x 2 (right, left) x 3
    acting = log[:, 0] if side == "right" else log[:, 1]
    other = log[:, 1] if side == "right" else log[:, 0]
    mirror = side == "left"
    acting = to_body_frame(acting, base, heading, mirror)
    other = to_body_frame(other, base, heading, mirror)
    obj = to_body_frame(np.array(obj_log), base, heading, mirror)
    both = np.hstack([acting, other])
    speed = np.zeros(len(both))
    speed[1:] = np.maximum(np.linalg.norm(np.diff(acting, axis=0), axis=1),
                           np.linalg.norm(np.diff(other, axis=0), axis=1)) * RATE_HZ
    moving = np.flatnonzero(speed > STILL)
    first, last = (max(0, moving[0] - 1), min(len(both), moving[-1] + 1)) if len(moving) else (0, len(both))
    return BearTemplate(label, target, held, side, both[first:last], obj[first:last])


def plan() -> list[tuple[str, str, bool]]:
    out = []
    for target in OBJECTS:
        for label in BEHAVIOURS:
            out.append((label, target, False))
            if label in ("Re", "Th"):
                out.append((label, target, True))
    return out


def record_all(seed: int = 0) -> list[BearTemplate]:
    return [record_one(label, target, held, seed) for label, target, held in plan()]


def save(path: Path, templates: list[BearTemplate], seed: int) -> None:
    lengths = np.array([len(t.paws) for t in templates])
    np.savez_compressed(
        path,
        labels=np.array([t.label for t in templates]),
        targets=np.array([t.target for t in templates]),
        held=np.array([t.held for t in templates]),
        sides=np.array([t.side for t in templates]),
        lengths=lengths,
        paws=np.concatenate([t.paws for t in templates]).astype(np.float32),
        objects=np.concatenate([t.obj for t in templates]).astype(np.float32),
        rate_hz=np.array(RATE_HZ),
        seed=np.array(seed),
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=DEFAULT_TEMPLATES)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    templates = record_all(args.seed)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    save(args.out, templates, args.seed)
    print(json.dumps({"templates": len(templates), "out": str(args.out),
                      "lengths": {f"{t.label}/{t.target}{'/held' if t.held else ''}": len(t.paws) for t in templates}}))


if __name__ == "__main__":
    main()
