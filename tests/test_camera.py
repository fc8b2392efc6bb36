"""The overhead camera: projecting known world points lands on pixels of the expected colour,
body and depth; the camera keeps its own rate."""

from __future__ import annotations

import numpy as np
import pytest

from testbed.tasks.loader import load_task, with_camera_size


@pytest.fixture(scope="module")
def stacking_frame():
    from testbed.sim.world import World

    with World.build("cube_stacking", seed=0) as world:
        frame = world.render()
        tops = {name: np.array(body.pose().position) + [0, 0, 0.025] for name, body in world.props.items()}
        yield world.task, frame, tops


@pytest.mark.parametrize("cube,channel", [("cube_blue", 2), ("cube_green", 1), ("cube_red", 0)])
def test_cube_tops_project_onto_pixels_of_their_colour(stacking_frame, cube, channel):
    task, frame, tops = stacking_frame
    col, row = np.round(frame.intrinsics.project(tops[cube])[0]).astype(int)
    assert 0 <= row < frame.rgb.shape[0] and 0 <= col < frame.rgb.shape[1]
    patch = frame.rgb[row - 1:row + 2, col - 1:col + 2].reshape(-1, 3).astype(int)
    others = [c for c in range(3) if c != channel]
    assert (patch[:, channel] > patch[:, others].max(axis=1) + 40).all(), patch
    assert (frame.segmentation[row, col]) == frame.body_ids[cube]
    camera_z = task.table.height + task.camera.distance
    assert frame.depth[row, col] == pytest.approx(camera_z - tops[cube][2], abs=0.01)


def test_table_corners_and_image_axes(stacking_frame):
    task, frame, _ = stacking_frame
    z = task.table.height
    left, right = frame.intrinsics.project([[-0.5, 0.0, z], [0.5, 0.0, z]])
    near, far = frame.intrinsics.project([[0.0, -0.4, z], [0.0, 0.4, z]])
    assert left[0] < right[0]  # +x to the right of the image
    assert far[1] < near[1]  # +y (away from the human) towards the top
    col, row = np.round(frame.intrinsics.project([0.0, 0.45, z])[0]).astype(int)
    assert frame.segmentation[row, col] in (frame.body_ids["table"], frame.body_ids["robot"])


def test_resolution_and_rate_are_configurable(build_world):
    task = with_camera_size(load_task("cube_stacking"), 128, 96)
    world = build_world(task)
    frame = world.render()
    assert frame.rgb.shape == (96, 128, 3) and frame.depth.shape == (96, 128)
    period = world.camera.period
    due = [t for t in np.arange(0, 1.0, 1 / 240) if world.camera.due(t)]
    assert len(due) == pytest.approx(1.0 / period, abs=1)  # 10 Hz from a 240 Hz clock


def test_every_body_of_the_tabletop_is_visible(build_world):
    world = build_world("tabletop")
    visible = world.render().visible_pixels()
    for name in ("robot", "cup", "pot", "spoon", "coffee_can", "cube_blue", "cube_green", "cube_red",
                 "hand_right", "hand_left", "bear", "ball", "toy_car", "table"):
        assert visible[name] > 20, (name, visible[name])


def _one_pass(world, width, height, projection):
    """Everything drawn in one TinyRenderer call: the world's own copies of the static bodies
    given back their colours (the camera's scene of its own has them), then hidden again."""
    import pybullet as p

    cam = world.camera
    restore = []
    for body in world.static_bodies.values():
        shapes: dict[int, int] = {}  # a link's shapes are numbered in order (the table's top and legs)
        for shape in p.getVisualShapeData(body.uid, physicsClientId=cam.static_client):
            index = shapes[shape[1]] = shapes.get(shape[1], -1) + 1
            restore.append((body.uid, shape[1]))
            p.changeVisualShape(body.uid, shape[1], shapeIndex=index, rgbaColor=list(shape[7]),
                                physicsClientId=world.client)
    try:
        rgba, zbuf, seg = cam._draw(world.client, width, height, projection)
    finally:
        for uid, link in restore:
            p.changeVisualShape(uid, link, rgbaColor=[1, 1, 1, 0], physicsClientId=world.client)
    return rgba[:, :, :3], seg


def test_the_layered_frame_is_one_render_of_everything():
    """The static bodies are drawn once from a scene of their own and the moving ones each frame,
    merged by depth: the frame a perception reads is the single render's, but for the rim of
    an edge where the two renderers' depths tie (measured: none but a handful of pixels)."""
    from testbed.sim.world import World

    with World.build("tabletop", seed=0) as world:
        world.human.start("grasp cup")
        world.step(300)
        spec = world.camera.spec
        frame = world.render()
        rgb, seg = _one_pass(world, spec.width, spec.height, world.camera.projection)
        differs = np.abs(frame.rgb.astype(int) - rgb.astype(int)).max(axis=2) > 8
        assert differs.mean() < 0.002, differs.sum()
        assert (frame.segmentation != seg).mean() < 0.002
        # and it is a scene, not an empty image: the table and the moving bodies both show
        assert {world.bodies["table"].uid, world.bodies["cup"].uid, world.bodies["hand_right"].uid} <= set(
            np.unique(frame.segmentation).tolist())


def test_a_close_up_cut_from_the_whole_sensor_is_its_own_render():
    """A close-up's static layer is cut out of the whole sensor's (a window is a whole-pixel
    region of it), so the window equals rendering that window directly, pixel for pixel, and
    the moving bodies left out of it lie wholly outside its view."""
    from testbed.sim.world import World

    with World.build("tabletop", seed=0) as world:
        world.human.start("grasp cup")
        world.step(300)
        cam = world.camera
        for centre, size in (((256, 256), (116, 116)), ((100.3, 400.7), (87, 87)), ((490, 20), (200, 150))):
            close = cam.render_window(0.0, centre, size, (512, 512))
            rgb, seg = _one_pass(world, size[0], size[1], close.intrinsics.projection)
            assert close.rgb.shape == (size[1], size[0], 3)
            assert (np.abs(close.rgb.astype(int) - rgb.astype(int)).max(axis=2) > 8).mean() < 0.002, centre
            assert (close.segmentation != seg).mean() < 0.002, centre
