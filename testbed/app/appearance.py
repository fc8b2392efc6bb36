"""Setting the object layer up from the scene: what each prop and each content looks like.

Like showing a camera system the objects before a session: one frame of the scene at rest,
labelled by the segmentation buffer, gives each prop's colour, height and size; each container
painted once with each content the task declares (`substances:`) gives the content colours,
as the camera sees them in that container. Nothing here runs during a task.
"""

from __future__ import annotations

import numpy as np

from testbed.perception.objects import (
    AppearanceModel,
    SceneGeometry,
    calibrate_appearance,
    content_colour,
)
from testbed.sim.world import World


def scene_geometry(world: World) -> SceneGeometry:
    task = world.task
    return SceneGeometry(task.table.height, (task.areas.inside.min, task.areas.inside.max),
                         (task.areas.outside.min, task.areas.outside.max))


def content_colours(world: World) -> dict[str, dict[str, tuple[float, float, float]]]:
    """For each container of this world, each content's colour as the camera sees it there
    (each container is put back as it was)."""
    physics = world.containers
    out: dict[str, dict[str, tuple[float, float, float]]] = {}
    for name, before in physics.contents().items():
        body = world.props[name]
        out[name] = {}
        for content in world.task.substances.contents:
            physics.show(name, content)
            frame = world.render()
            col, row = frame.intrinsics.project(np.array(body.link_pose("content").position))[0]
            rows, cols = np.mgrid[0:frame.rgb.shape[0], 0:frame.rgb.shape[1]]
            radius = max(1.5, 0.02 * frame.intrinsics.focal_px / world.task.camera.distance)
            disc = (rows - row) ** 2 + (cols - col) ** 2 <= radius ** 2
            out[name][content] = content_colour(frame.rgb, disc & (frame.segmentation == frame.body_ids[name]))
        physics.show(name, before)
    return out


def appearance_for(world: World) -> AppearanceModel:
    """The object layer's model of this world's props, from one labelled frame at rest."""
    frame = world.render()
    props = [(p.name, p.stackable, p.content is not None) for p in world.task.props]
    return calibrate_appearance(frame.rgb, frame.depth, frame.segmentation, frame.body_ids, props,
                                frame.intrinsics, world.task.table.height, content_colours(world))
