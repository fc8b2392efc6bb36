"""Setting the object layer up from the scene: what each prop and each cup content looks like.

Like showing a camera system the objects before a session: one frame of the scene at rest,
labelled by the segmentation buffer, gives each prop's colour, height and size; the cup
rendered once with each content gives the content colours. Nothing here runs during a task.
"""

from __future__ import annotations

import numpy as np

from testbed.perception.objects import (
    CONTENTS,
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


def content_colours(world: World) -> dict[str, tuple[float, float, float]]:
    """Each content's colour as the camera sees it, from the cup of this world (its content
    is put back as it was)."""
    physics = world.containers
    out = {}
    for name, container in physics.containers.items():
        before = container.content
        for content in CONTENTS:
            container.content = content
            physics._show(container)
            frame = world.render()
            col, row = frame.intrinsics.project(np.array(container.body.link_pose("content").position))[0]
            rows, cols = np.mgrid[0:frame.rgb.shape[0], 0:frame.rgb.shape[1]]
            radius = max(1.5, 0.02 * frame.intrinsics.focal_px / world.task.camera.distance)
            disc = (rows - row) ** 2 + (cols - col) ** 2 <= radius ** 2
            out[content] = content_colour(frame.rgb, disc & (frame.segmentation == frame.body_ids[name]))
        container.content = before
        physics._show(container)
        break  # one cup is enough: contents look the same in any cup
    return out


def appearance_for(world: World) -> AppearanceModel:
    """The object layer's model of this world's props, from one labelled frame at rest."""
    frame = world.render()
    props = [(p.name, p.stackable, p.content is not None) for p in world.task.props]
    return calibrate_appearance(frame.rgb, frame.depth, frame.segmentation, frame.body_ids, props,
                                frame.intrinsics, world.task.table.height,
                                content_colours(world) if world.containers.containers else None)
