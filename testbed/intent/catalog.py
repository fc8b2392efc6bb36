"""The intention models the testbed ships, by name, and the scene tasks they watch.

Each entry ties a symbolic task model (`coffee`, `stacking`) to its demonstration script, the
encoder that reads its states from perception, the scene task its demonstrations are
recorded in, and the positions its cues need. A scene task is watched by the models listed
for it in `FOR_SCENE` (the tabletop scene by both).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from types import MappingProxyType

from testbed.intent import coffee, stacking
from testbed.intent.demonstrator import DemonstrationScript
from testbed.intent.encoders import CoffeeEncoder, StackingEncoder, StateEncoder


@dataclass(frozen=True)
class IntentSpec:
    name: str
    script: DemonstrationScript
    encoder: Callable[[], StateEncoder]
    scene: str  # the task file its demonstrations are recorded in
    keep: tuple[str, ...] = ()  # positions the recorder keeps (besides the held prop's)

    @property
    def task(self):
        return self.script.task


def _coffee(n: int) -> IntentSpec:
    return IntentSpec(f"coffee_task_{n}", coffee.SCRIPTS[n], lambda: CoffeeEncoder(coffee.TASKS[n]),
                      "coffee_making", ("cup", "coffee_can"))


MODELS = MappingProxyType({
    "coffee_task_1": _coffee(1),
    "coffee_task_2": _coffee(2),
    "coffee_task_3": _coffee(3),
    "cube_stacking": IntentSpec("cube_stacking", stacking.SCRIPT, StackingEncoder, "cube_stacking"),
})

FOR_SCENE = MappingProxyType({
    "coffee_making": ("coffee_task_3",),
    "cube_stacking": ("cube_stacking",),
    "tabletop": ("coffee_task_3", "cube_stacking"),
})
"""Which models watch each scene task (coffee making: the paper's task 3, Fig. 8)."""
