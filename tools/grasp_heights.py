"""How far above a prop's top the hand is when the object layer sees it take the prop (the
height the rule judges: the hand's lowest near there since it was last read open,
`ObjectLayer._reach_height`): the margin behind `perception/objects.py`'s REACH_ABOVE (12 cm;
the occlusion fault's second hand passes 30 cm over the table). Runs scenarios without faults,
the perception of the scripted runs, and prints one JSON object: every take, and the largest
height above the top.

    python tools/grasp_heights.py [SCENARIO.yaml ...]   (default: one scenario of each kind of take)
"""

from __future__ import annotations

import argparse
import json

from testbed.app.perception_agent import PerceptionAgent
from testbed.app.scenario_runner import run_scenario
from testbed.perception.objects import ObjectLayer
from testbed.tasks.scenario import load_scenario

DEFAULT = ("tasks/cube_stacking/scenarios/fig10.yaml", "tasks/coffee_making/scenarios/task3.yaml",
           "tasks/milk_tea/scenarios/milk_first.yaml", "tasks/table_setting/scenarios/as_laid.yaml",
           "tasks/cube_sorting/scenarios/arm_sorts_one.yaml")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenarios", nargs="*", default=list(DEFAULT))
    args = parser.parse_args()
    takes: list[dict] = []
    current = None  # the scenario being run (set in the loop below, read by `watched`)
    original = ObjectLayer._update_held

    def watched(layer, sightings, hand_point, hand_closed, gesture):
        held, stack = layer.held, list(layer.stack)
        original(layer, sightings, hand_point, hand_closed, gesture)
        if held is None and layer.held is not None and hand_point is not None:
            after, layer.stack = layer.stack, stack  # the prop's top as the rule judged it
            top = layer._top(layer.held, sightings.get(layer.held))
            layer.stack = after
            takes.append({"scenario": current, "prop": layer.held, "gesture": gesture,
                          "above_top_m": round(layer._reach_height(hand_point) - top, 3)})

    ObjectLayer._update_held = watched
    passed = {}
    for path in args.scenarios:
        current = path
        result = run_scenario(load_scenario(path), perception=PerceptionAgent())
        passed[path] = all(step.ok for step in result.steps)
    print(json.dumps({"takes": takes, "passed": passed,
                      "highest_above_top_m": max((t["above_top_m"] for t in takes), default=None)}, indent=1))


if __name__ == "__main__":
    main()
