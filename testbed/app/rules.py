"""The rule book of a scene: the task's intention models decide which human action is allowed.

A task is data (DESIGN.md): the simulator refuses only what is physically impossible, and
whether an action is allowed is the model's `when:` alone, so the scene and the model can never
hold two different rule books. `ModelRules(world)` is what the app gives the world as its
`rules`: before a human action starts, every model of the task that has the action reads the
state the scene is in (its features read on the simulator's ground truth, as a referee would:
this decides what may happen, it never feeds a suggestion) and refuses the action, with the
model's own message, where its precondition does not hold.
"""

from __future__ import annotations

from testbed.app.readings import reading_from_truth
from testbed.errors import BadInput
from testbed.intent.task_model import TaskModel, models_of
from testbed.sim.world import World


class ModelRules:
    """`rules(name)` raises BadInput when a model of the world's task forbids action `name` now."""

    def __init__(self, world: World, models: tuple[TaskModel, ...] | None = None):
        self.world = world
        self.models = models_of(world.task) if models is None else models
        self._encoders = [(m, m.encoder()) for m in self.models]

    def __call__(self, name: str) -> None:
        reading = None
        for model, encoder in self._encoders:
            if name not in model.task.wording:
                continue
            reading = reading or reading_from_truth(self.world)
            state = encoder.encode(reading)
            if state is None:
                continue  # the scene is in no state of this model (a prop fell): physics decides
            problem = model.refusal(state, name)
            if problem is not None:
                raise BadInput(f"action {name!r}", problem)


def with_rules(world: World) -> World:
    """The world, with its task's models as its rule book."""
    world.rules = ModelRules(world)
    return world
