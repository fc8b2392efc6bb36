"""The bear with a person in the seat, tried by hand (README, a person in the seat): in
`bear_play` with the ball, a person's palm goes 22 cm in front of the ball, 10 cm over its top,
turned towards it and tilted as the scripts' point (sim/behaviours.py `_point`), and is held
there; then P sends it home. Prints one JSON object: what the bear's mind recognised and did.

    python tools/try_bear_person.py [--seed 11]
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from testbed.app.bear_agent import BearAgent
from testbed.app.bear_scenario_runner import scenario_task
from testbed.sim.behaviours import _top
from testbed.sim.world import World
from testbed.tasks.loader import load_task

PHYSICS_PER_TICK = 4  # physics steps (1/240 s) between the bear's ticks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=11)
    args = parser.parse_args()
    with World.build(scenario_task(load_task("bear_play"), ["ball"]), seed=args.seed) as world:
        agent = BearAgent("experimenter", objects=["ball"])
        agent.reset(world)

        def advance(seconds: float) -> None:
            for _ in range(int(seconds * 240 / PHYSICS_PER_TICK)):
                world.step(PHYSICS_PER_TICK)
                agent.tick(world)

        advance(1.0)
        world.take_seat()
        advance(0.3)
        centre, hi = _top(world.props["ball"])
        start = np.array([centre[0] - 0.02, centre[1] - 0.22, hi[2] + 0.10])
        yaw = float(np.arctan2(centre[1] - start[1], centre[0] - start[0]))
        world.drive_hand(goal=[*start, yaw, 0.25, 0.0])  # the point, held
        advance(3.0)
        world.rest_hand()  # P: home
        advance(4.0)
        mind = agent.mind
        print(json.dumps({"seed": args.seed, "recognised": [r.to_dict() for r in mind.recognised],
                          "bear": [a.to_dict() for a in mind.acts]}, indent=1))


if __name__ == "__main__":
    main()
