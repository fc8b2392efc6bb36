"""The perception agent: each overhead frame through the motion and object layers.

On each camera frame it finds the hand, reads the hand's close-up from the high-resolution
sensor (the only thing it asks of the world: a window of the camera), and keeps the latest
`Observation` for the intention model and the viewer. When a scene starts it learns what the
props look like from one labelled frame (set-up, like showing the camera the objects).
"""

from __future__ import annotations

import dataclasses
from collections import deque

from testbed.app.appearance import appearance_for, scene_geometry
from testbed.app.loop import Agent
from testbed.perception.faults import ImageFaults
from testbed.perception.objects import ObjectLayer
from testbed.perception.observation import Observation, Perception
from testbed.perception.pipeline import GestureReader
from testbed.sim.world import World
from testbed.tasks.motions import motion
from testbed.tasks.spec import Task


def grasp_hints(task: Task) -> dict[str, tuple[str, ...]]:
    """The IRL paper's Table 1 read as which props each gesture takes: the props a task's
    taking actions (grasp, stack, unstack: their motion's `takes`) close the hand on with it
    (Hold: the cup, GripTrans: the pot, Spoon: the spoon; a teapot and a jug share GripTrans;
    the cubes' actions name no gesture and say nothing)."""
    props: dict[str, list[str]] = {}
    for action in task.actions.values():
        if motion(action.motion).takes and action.gesture and action.target:
            held = props.setdefault(action.gesture, [])
            if action.target not in held:
                held.append(action.target)
    return {gesture: tuple(held) for gesture, held in props.items()}


class PerceptionAgent(Agent):
    name = "perception"

    def __init__(self, reader: GestureReader | None = None, history: int = 600,
                 faults: ImageFaults | None = None):
        self.reader = reader or GestureReader.from_weights()
        self.faults = faults  # what the camera does wrong (perception/faults.py), if anything
        self.latest: Observation | None = None
        self.history: deque[Observation] = deque(maxlen=history)
        self.world: World | None = None

    def reset(self, world: World) -> None:
        self.world = world
        table = world.task.table
        layer = ObjectLayer(appearance_for(world), scene_geometry(world), grasp_hints=grasp_hints(world.task))
        self.perception = Perception(self.reader, layer, table.height, (table.size[0] / 2, table.size[1] / 2))
        self.latest = None
        self.history.clear()

    def on_frame(self, frame) -> None:
        if self.faults is not None:
            frame = self.faults.overview(frame)
            if frame is None:
                return  # dropped: perception keeps its last observation
        location = self.perception.locate(frame)
        close_up = None
        if location is not None:
            sensor = (self.reader.sensor, self.reader.sensor)
            close_up = self.world.camera.render_window(frame.time, location.window_centre, location.window_size, sensor)
            if self.faults is not None:
                close_up = dataclasses.replace(close_up, rgb=self.faults.close_up(close_up.rgb, self.reader.window_mpp))
        self.latest = self.perception.observe(frame, location, close_up)
        self.history.append(self.latest)

    def extras(self) -> dict:
        o = self.latest
        if o is None:
            return {}
        return {"perception": {"gesture": o.gesture, "confidence": o.confidence, "baseline": o.baseline_gesture,
                               "stack": list(o.objects.stack), "contents": o.objects.contents,
                               "held": o.objects.held, "areas": dict(o.objects.areas), "time": o.time}}
