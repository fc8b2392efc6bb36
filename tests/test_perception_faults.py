"""Image-level camera faults (perception/faults.py) and perception under them.

Each fault acts on a rendered frame of the cube-stacking scene: seeded and deterministic, the
identity at level 0, more at a higher level, each the change it names. Then what the perception
layers keep at the moderate level (0.5) of the two faults that broke it: the IRL paper's skin
model and the object layer's colours under a lamp that clips a channel, and under sensor noise,
blur and JPEG (the Fig. 10 run's first stack read right, which failed before).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from testbed.errors import BadInput
from testbed.perception.faults import (
    FAULTS,
    MODERATE,
    PASS_PERIOD_S,
    ImageFaults,
    fault_label,
    occluder,
    parse_faults,
    parse_label,
)

IMAGE_FAULTS = ("light", "camera", "sensor", "occlusion")


@pytest.fixture(scope="module")
def scene():
    from testbed.sim.world import World
    from testbed.tasks.loader import load_task

    with World.build(load_task("cube_stacking"), seed=0) as world:
        yield world, world.render()


def _in_view(seed: int, level: float = MODERATE) -> float:
    """A moment at which the occluder of `seed` is half-way through its pass (in view)."""
    return next(float(t) for t in np.arange(0.0, 3 * PASS_PERIOD_S, 0.05)
                if (o := occluder(t, level, seed)) is not None and 0.4 < o[1] < 0.6)


def _faulty(fault: str, level: float, seed: int, frame):
    if fault == "occlusion":
        frame = dataclasses.replace(frame, time=_in_view(seed, level))
    return ImageFaults({fault: level}, seed).overview(frame)


def _change(a, b) -> float:
    return float(np.abs(a.rgb.astype(np.int16) - b.rgb.astype(np.int16)).mean())


# ---------------------------------------------------------------------- each fault on a frame


@pytest.mark.parametrize("fault", FAULTS)
def test_level_zero_is_the_identity(scene, fault):
    _, frame = scene
    faults = ImageFaults({fault: 0.0}, seed=3)
    assert not faults.active
    assert faults.overview(frame) is frame
    assert faults.close_up(frame.rgb, 0.003) is frame.rgb


@pytest.mark.parametrize("fault", IMAGE_FAULTS)
def test_same_seed_same_pixels_other_seed_other_pixels(scene, fault):
    _, frame = scene
    time = _in_view(1)
    at = dataclasses.replace(frame, time=time)
    one, again = (ImageFaults({fault: MODERATE}, seed=1).overview(at) for _ in range(2))
    other = ImageFaults({fault: MODERATE}, seed=2).overview(at)
    assert np.array_equal(one.rgb, again.rgb) and np.array_equal(one.depth, again.depth)
    assert not np.array_equal(one.rgb, frame.rgb), "the fault changed nothing"
    assert not np.array_equal(one.rgb, other.rgb), "another seed drew the same fault"


@pytest.mark.parametrize("fault", ("light", "camera", "sensor"))
def test_a_higher_level_changes_the_frame_more(scene, fault):
    _, frame = scene
    changes = [_change(_faulty(fault, level, 5, frame), frame) for level in (0.25, 0.5, 1.0)]
    assert 0 < changes[0] < changes[1] < changes[2], changes


def test_a_higher_occlusion_level_hides_the_props_for_longer(scene):
    _, frame = scene
    times = np.arange(0.0, 4 * PASS_PERIOD_S, 0.1)
    shares = []
    for level in (0.25, 0.5, 1.0):
        faults = ImageFaults({"occlusion": level}, seed=4)
        hidden = [not np.array_equal(faults.overview(dataclasses.replace(frame, time=float(t))).depth, frame.depth)
                  for t in times]
        shares.append(np.mean(hidden))
    assert 0 < shares[0] < shares[1] < shares[2] <= 0.5, shares
    assert shares[1] == pytest.approx(0.45 * MODERATE, abs=0.06)  # 1.8 s x level in every 4 s


def test_light_scales_the_colours_and_leaves_depth_alone(scene):
    _, frame = scene
    out = ImageFaults({"light": 1.0}, seed=0).overview(frame)
    ratio = out.rgb.reshape(-1, 3).mean(axis=0) / frame.rgb.reshape(-1, 3).mean(axis=0)
    assert np.ptp(ratio) > 0.3, "a warm or cold cast: red and blue gains apart"
    assert abs(ratio.mean() - 1.0) > 0.15, "brighter or dimmer"
    assert out.depth is frame.depth and out.segmentation is frame.segmentation


def test_lamp_is_the_light_faults_draw_and_none_without_it():
    faults = ImageFaults({"light": 1.0}, seed=3)
    assert np.array_equal(faults.lamp, ImageFaults({"light": 1.0}, seed=3).lamp)
    assert not np.array_equal(faults.lamp, ImageFaults({"light": 1.0}, seed=4).lamp)
    faults.lamp[:] = 0.0  # a copy: the run's lamp is not changed through it
    assert faults.lamp.min() > 0
    assert ImageFaults({"sensor": 0.5}, seed=3).lamp is None


def test_camera_knock_shifts_image_depth_and_labels_together(scene):
    world, frame = scene
    out = ImageFaults({"camera": 1.0}, seed=0).overview(frame)
    cube = frame.body_ids["cube_blue"]
    before = np.argwhere(frame.segmentation == cube).mean(axis=0)
    after = np.argwhere(out.segmentation == cube).mean(axis=0)
    mpp = world.camera.parameters()["metres_per_pixel_at_table"]
    moved = float(np.hypot(*(after - before))) * mpp
    assert 0.001 < moved < 0.012  # up to 5 mm and a degree about the middle, at level 1
    assert not np.array_equal(out.depth, frame.depth)


def test_sensor_adds_noise_and_blur_to_colour_not_depth(scene):
    _, frame = scene
    out = ImageFaults({"sensor": 1.0}, seed=0).overview(frame)
    assert out.depth is frame.depth
    table = frame.segmentation == frame.body_ids["table"]
    flat = table & np.roll(table, 1, 0) & np.roll(table, -1, 0) & np.roll(table, 1, 1) & np.roll(table, -1, 1)
    assert out.rgb[flat].astype(float).std(axis=0).mean() > frame.rgb[flat].astype(float).std(axis=0).mean() + 3
    edges = lambda rgb: np.abs(np.diff(rgb.astype(float), axis=1))[~flat[:, 1:]].mean()
    assert edges(out.rgb) != edges(frame.rgb)


def test_jpeg_halves_the_chroma_unless_asked_for_full_chroma():
    """`images.jpeg`: a camera's JPEG keeps the chroma at half resolution (4:2:0), so a
    one-pixel red stripe on grey loses most of its redness; at 4:4:4 it keeps it."""
    from testbed.perception.images import jpeg, rgb_to_ycrcb

    rgb = np.full((32, 32, 3), 128, np.uint8)
    rgb[:, 15] = (220, 60, 60)
    redness = lambda out: float(rgb_to_ycrcb(out[:, 15])[..., 1].mean() - 128.0)
    assert redness(jpeg(rgb, 95, full_chroma=True)) > 0.8 * redness(rgb)
    assert redness(jpeg(rgb, 95)) < 0.7 * redness(rgb)


def test_occluder_is_in_colour_and_in_depth(scene):
    _, frame = scene
    at = dataclasses.replace(frame, time=_in_view(6, 1.0))
    out = ImageFaults({"occlusion": 1.0}, seed=6).overview(at)
    over = out.depth < frame.depth - 0.2
    assert over.mean() > 0.02, "an arm or a hand 30 cm above the table"
    assert not np.array_equal(out.rgb[over], frame.rgb[over])
    assert np.array_equal(out.rgb[~over], frame.rgb[~over])


def test_frames_are_dropped_and_repeated(scene):
    _, frame = scene
    faults = ImageFaults({"frames": 1.0}, seed=0)
    delivered = []
    for k in range(300):
        frame_k = dataclasses.replace(frame, time=k * 0.1, rgb=np.full_like(frame.rgb, k % 250))
        delivered.append((k, faults.overview(frame_k)))
    dropped = [k for k, f in delivered if f is None]
    late = [(k, f) for k, f in delivered if f is not None and f.rgb[0, 0, 0] != k % 250]
    assert faults.dropped == len(dropped) and faults.late == len(late)
    assert 0.2 < len(dropped) / 300 < 0.4 and 0.2 < len(late) / 300 < 0.4  # p = 0.3 each at level 1
    for k, f in late:  # a late frame is the last one delivered again, stamped now
        last = next(g for j, g in reversed(delivered[:k]) if g is not None)
        assert f.time == pytest.approx(k * 0.1) and np.array_equal(f.rgb, last.rgb)
    again = ImageFaults({"frames": 1.0}, seed=0)
    assert [again.overview(dataclasses.replace(frame, time=k * 0.1)) is None for k in range(300)] == \
        [f is None for _, f in delivered]
    half = ImageFaults({"frames": 0.5}, seed=0)
    assert sum(half.overview(frame) is None for _ in range(300)) < len(dropped)


def test_adding_a_fault_leaves_the_others_draws_alone(scene):
    _, frame = scene
    alone = ImageFaults({"light": MODERATE}, seed=2).overview(frame)
    with_frames = ImageFaults({"light": MODERATE, "frames": 1e-9}, seed=2).overview(frame)
    assert np.array_equal(alone.rgb, with_frames.rgb)


# ---------------------------------------------------------------------- the command line's form


def test_parse_faults_reads_one_or_several():
    assert parse_faults("light=0.5") == {"light": 0.5}
    assert parse_faults(["light=0.5,sensor=0.2", "frames=1"]) == {"light": 0.5, "sensor": 0.2, "frames": 1.0}
    assert parse_faults(None) == {} and parse_faults("") == {}
    assert fault_label({"sensor": 0.2, "light": 0.5}) == "light=0.5+sensor=0.2"
    assert parse_label("light=0.5+sensor=0.2") == {"light": 0.5, "sensor": 0.2}


@pytest.mark.parametrize("spec", ["fog=0.5", "light=1.5", "light=-0.1", "light", "light=abc", "light=nan"])
def test_parse_faults_refuses_naming_the_option(spec):
    with pytest.raises(BadInput) as err:
        parse_faults(spec)
    assert "--fault" in str(err.value)


def test_unknown_fault_in_code_is_refused():
    with pytest.raises(ValueError, match="fog"):
        ImageFaults({"fog": 0.5})


# ---------------------------------------------------------------------- perception under faults


@pytest.fixture(scope="module")
def reader():
    from testbed.perception.pipeline import GestureReader

    return GestureReader.from_weights()


def _hands(frame) -> np.ndarray:
    return np.isin(frame.segmentation, [u for n, u in frame.body_ids.items() if n.startswith("hand_")])


def test_skin_model_follows_a_lamp_that_clips_skin(scene, reader):
    """A warm, brighter lamp (seed 0 at 0.5: red x 1.44) saturates the skin's red: the skin
    capped at 255 x gain is still skin (skin.SkinModel.sure)."""
    from testbed.perception.skin import iou

    world, frame = scene
    mpp = world.camera.parameters()["metres_per_pixel_at_table"]
    faults = ImageFaults({"light": MODERATE}, seed=0)
    assert faults.lamp[0] > 1.4  # the warm, brighter lamp
    out = faults.overview(frame)
    assert (out.rgb[_hands(frame)][:, 0] == 255).mean() > 0.3, "the lamp clips the skin's red"
    assert iou(reader.skin.segment(out.rgb, mpp).raw, _hands(frame)) > 0.85


def test_skin_model_holds_under_sensor_noise_blur_and_jpeg(scene, reader):
    """JPEG's coarse chroma leaves a third of the hands just outside the model: joined to sure
    skin (hysteresis), they are kept, and what else joins is the blurred rim of the hand."""
    import cv2

    world, frame = scene
    mpp = world.camera.parameters()["metres_per_pixel_at_table"]
    truth = _hands(frame)
    rim = cv2.dilate(truth.astype(np.uint8), np.ones((9, 9), np.uint8)).astype(bool)
    for seed in range(3):
        raw = reader.skin.segment(ImageFaults({"sensor": MODERATE}, seed=seed).overview(frame).rgb, mpp).raw
        assert (raw & truth).sum() / truth.sum() > 0.9, seed
        assert (raw & ~rim).sum() < 0.02 * truth.sum(), seed  # within 4 px of a hand, but for a few


@pytest.mark.parametrize("fault", ["light", "sensor"])
def test_fig10_first_stack_is_read_under_moderate_faults(fault):
    """Fig. 10 (a): the human puts the blue cube down; at light or sensor 0.5 (seeded as
    `testbed scenario run fig10.yaml --fault light=0.5` seeds them) the object layer reads the
    stack as blue, the cubes each where they are."""
    from testbed.app.headless import Headless
    from testbed.app.perception_agent import PerceptionAgent
    from testbed.tasks.scenario import load_scenario

    scenario = load_scenario("tasks/cube_stacking/scenarios/fig10.yaml")
    agent = PerceptionAgent(faults=ImageFaults({fault: MODERATE}, scenario.seed))
    with Headless(scenario.task, scenario.seed, [agent]) as run:
        run.advance(0.6)
        seen_at_start = dict(agent.latest.objects.sightings)
        run.perform("place blue", settle=0.6)
        objects = agent.latest.objects
        assert set(seen_at_start) == {"cube_blue", "cube_green", "cube_red"}
        assert objects.stack == ("cube_blue",)
        assert objects.areas["cube_blue"] == "inside" and objects.held is None
        assert set(objects.sightings) == {"cube_blue", "cube_green", "cube_red"}


def _scene_with(task_dir: str, seed: int, faults: dict):
    from testbed.app.headless import Headless
    from testbed.app.perception_agent import PerceptionAgent
    from testbed.tasks.loader import load_task

    agent = PerceptionAgent(faults=ImageFaults(faults, seed))
    return agent, Headless(load_task(task_dir), seed, [agent])


def test_the_prop_at_the_fingers_is_taken_not_the_one_under_the_wrist_under_a_poor_sensor():
    """milk_tea, seed 0 at sensor 0.5 (as `testbed sweep --seeds 0 --fault sensor=0.5` seeds
    it): the hand closes on the jug with GripTrans, which the teapot shares. Blur leaves a
    gap of mixed pixels between hand and jug (a grip reaches TOUCH_REACH), and the wrist lies
    over the teapot (only the fingers and palm take, GRIP_LENGTH): the jug is in the hand."""
    agent, scene = _scene_with("tasks/milk_tea", 0, {"sensor": MODERATE})
    with scene as run:
        run.advance(0.6)
        run.perform("grasp jug", settle=0.6)
        assert agent.latest.objects.held == "jug"


def test_a_sliver_of_the_plate_under_the_bowl_does_not_move_it():
    """table_setting, seed 1 at sensor 0.5: with the bowl on the plate, only a sliver of the
    plate's rim is read under blur and JPEG, off to one side; the plate stays where it was
    seen whole (at the setting), so the bowl is still on it and the cup's grasp is a step."""
    agent, scene = _scene_with("tasks/table_setting", 1, {"sensor": MODERATE})
    with scene as run:
        run.advance(0.6)
        for action in ("grasp plate", "set plate", "grasp bowl", "set bowl", "grasp cup"):
            run.perform(action, settle=0.6)
        objects = agent.latest.objects
        task = run.world.task
        setting = np.array(task.places["setting"][:2])
        assert objects.held == "cup"
        # at the setting as the model reads it: within an area feature's radius (FeatureSpec's
        # default, 6 cm, which table_setting keeps); the sliver's middle was 6.7 cm off
        assert np.hypot(*(np.array(objects.positions["plate"][:2]) - setting)) < 0.06


# ---------------------------------------------------------------------- what passes over a stack


@pytest.fixture(scope="module")
def blue_green():
    """cube_stacking, seed 11 (the world whose stack the occlusion sweep lost): green on blue,
    the hand back at rest; the perception agent that watched it and its last clean frame."""
    from testbed.app.headless import Headless
    from testbed.app.perception_agent import PerceptionAgent
    from testbed.tasks.loader import load_task

    agent = PerceptionAgent()
    with Headless(load_task("cube_stacking"), 11, [agent]) as run:
        run.advance(0.6)
        run.perform("place blue", settle=0.6)
        run.perform("place green", settle=1.0)
        assert agent.latest.objects.stack == ("cube_blue", "cube_green")
        yield agent, run.world.render()


def _passing_over(agent, frame, colour) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The frame with a disc of `colour` 30 cm over the table (faults.OCCLUDER_HEIGHT) hiding
    the stack, as the occlusion fault paints its arm or hand: (rgb, depth, the disc)."""
    import cv2

    from testbed.perception.faults import OCCLUDER_HEIGHT, metres_per_pixel

    layer = agent.perception.objects
    col, row = frame.intrinsics.project(np.array([layer.positions["cube_blue"]]))[0]
    disc = np.zeros(frame.rgb.shape[:2], np.uint8)
    cv2.circle(disc, (int(round(col)), int(round(row))), int(0.07 / metres_per_pixel(frame)), 1, -1)
    inside = disc.astype(bool)
    rgb, depth = frame.rgb.copy(), frame.depth.copy()
    rgb[inside] = colour
    depth[inside] = np.median(frame.depth) - OCCLUDER_HEIGHT  # the table is most of the frame
    return rgb, depth, inside


def test_an_arm_passing_over_the_stack_hides_it_and_does_not_empty_it(blue_green):
    """The grey arm hides both cubes for a few frames: what is hidden is no evidence that the
    stack is gone (objects.ObjectLayer._update_stack); it was read as empty before, and the
    suggestion went back to 'place blue'. When the arm has passed, the stack is read again."""
    import copy

    from testbed.perception.faults import ARM_RGB

    agent, frame = blue_green
    layer = copy.deepcopy(agent.perception.objects)
    rgb, depth, _ = _passing_over(agent, frame, ARM_RGB)
    for _ in range(5):
        state = layer.update(rgb, depth, frame.intrinsics)
        assert {"cube_blue", "cube_green"}.isdisjoint(state.sightings)
        assert state.stack == ("cube_blue", "cube_green")
    state = layer.update(frame.rgb, frame.depth, frame.intrinsics)
    assert "cube_green" in state.sightings and state.stack == ("cube_blue", "cube_green")


@pytest.mark.parametrize("height, taken", [(None, False), (0.17, True)])
def test_a_hand_high_over_the_stack_takes_nothing(blue_green, height, taken):
    """A skin-toned hand passing 30 cm over the table, read as closing (the gesture the real
    hand below it was read in), is too high over the green cube to take it (REACH_ABOVE);
    the same hand at 17 cm, where the scripts' hand closes on a stack's top, takes it."""
    import copy

    from testbed.perception.faults import SKIN_RGB

    agent, frame = blue_green
    layer = copy.deepcopy(agent.perception.objects)
    rgb, depth, disc = _passing_over(agent, frame, SKIN_RGB)
    if height is not None:
        depth[disc] = np.median(frame.depth) - height
    layer.update(rgb, depth, frame.intrinsics, skin=disc, hand_closed=False, hand=disc, gesture="Empty")
    state = layer.update(rgb, depth, frame.intrinsics, skin=disc, hand_closed=True, hand=disc, gesture="Grip")
    assert (state.held == "cube_green") is taken
    assert state.stack == (("cube_blue",) if taken else ("cube_blue", "cube_green"))


def test_the_working_hand_is_followed_past_a_second_hand_further_in(scene, reader):
    """A skin-toned second hand (the occlusion fault's, painted as it paints it) reaches
    further in than the resting hand: found afresh, it would be the working hand (the one
    reaching furthest in); followed from the last frame (hands.FOLLOW_M), the resting hand is."""
    import cv2

    from testbed.perception.faults import SKIN_RGB

    world, frame = scene
    table = world.task.table
    half = (table.size[0] / 2, table.size[1] / 2)
    rest = reader.locate(frame.rgb, frame.intrinsics, table.height, half)
    assert rest is not None
    rgb = frame.rgb.copy()
    h, w = rgb.shape[:2]
    second = np.zeros((h, w), np.uint8)
    cv2.ellipse(second, (w // 2, h // 3), (30, 14), 30, 0, 360, 1, -1)  # 19 x 9 cm, mid-table
    rgb[second.astype(bool)] = SKIN_RGB
    fresh = reader.locate(rgb, frame.intrinsics, table.height, half)
    followed = reader.locate(rgb, frame.intrinsics, table.height, half, follow=rest.fix.centre)
    assert fresh is not None and second[int(fresh.fix.centre[1]), int(fresh.fix.centre[0])]
    assert followed is not None and np.allclose(followed.fix.centre, rest.fix.centre, atol=1.0)


def test_a_rest_while_a_second_hand_passes_is_still_a_stop():
    """coffee_making/stop_early, seed 16 at occlusion 0.5 (as the sweep seeds it): the human
    stops with the open hand at rest while a second hand sweeps across the table for 0.9 s;
    it was taken for the working hand (reaching further in), the rest was broken, and the
    reminder that the stop came too early (a correction) was lost. Followed, it is not."""
    from testbed.app.scenario_runner import run_scenario
    from testbed.tasks.scenario import load_scenario

    scenario = dataclasses.replace(load_scenario("tasks/coffee_making/scenarios/stop_early.yaml"), seed=16)
    assert occluder(9.8, MODERATE, 16)[0] == "hand"  # it passes during the rest
    result = run_scenario(scenario, "irl", 0.0, 16, faults={"occlusion": MODERATE})
    assert [s.ok for s in result.steps] == [True, True, True]
    assert result.steps[-1].correction


def test_a_prop_let_go_for_one_misread_frame_in_the_air_is_taken_back(blue_green):
    """coffee_making/task3, seeds 4, 10 and 14 at sensor 0.5: the spoon held over the cup, one
    frame read Empty lets it go in the air, and the next frame's Spoon must take it back; with
    the prop's top taken as where it rests, the hand was too high over it (REACH_ABOVE) and the
    spoon was lost. Here the green cube, taken off the stack and lifted 25 cm: one frame open,
    then closed again, and it is held again (not put back on the stack)."""
    import copy

    from testbed.perception.faults import SKIN_RGB

    agent, frame = blue_green
    layer = copy.deepcopy(agent.perception.objects)
    rgb, depth, disc = _passing_over(agent, frame, SKIN_RGB)
    table = np.median(frame.depth)

    def hand_at(height, closed, gesture):
        d = depth.copy()
        d[disc] = table - height
        return layer.update(rgb, d, frame.intrinsics, skin=disc, hand_closed=closed, hand=disc, gesture=gesture)

    hand_at(0.17, False, "Empty")
    assert hand_at(0.17, True, "Grip").held == "cube_green"
    assert hand_at(0.25, True, "Grip").held == "cube_green"
    assert hand_at(0.25, False, "Empty").held is None  # the misread frame
    state = hand_at(0.25, True, "Grip")
    assert state.held == "cube_green" and state.stack == ("cube_blue",)


@pytest.mark.parametrize("low, taken", [("over the stack", True), ("25 cm away", False)])
def test_a_grasp_read_unsure_while_the_hand_rose_is_judged_where_it_closed(blue_green, low, taken):
    """table_setting/bowl_first, seed 12 at sensor 0.5: the hand closed on the plate while its
    gesture was read unsure (below observation.CONFIDENT), and the first frame read as a grasp
    came with the plate lifted 15 cm, over REACH_ABOVE from where the plate rests; the plate was
    not taken. The reach is judged from the hand's lowest point near it since it was last read
    open (objects.ObjectLayer._reach_height). Here: read open and unsure at 17 cm over the
    stack, then read closed at 32 cm over it, and the green cube is taken; low only 25 cm away
    (a hand that swept in high from elsewhere), it is not."""
    import copy

    from testbed.perception.faults import SKIN_RGB, metres_per_pixel

    agent, frame = blue_green
    layer = copy.deepcopy(agent.perception.objects)
    rgb, depth, disc = _passing_over(agent, frame, SKIN_RGB)
    table = np.median(frame.depth)
    away = np.roll(disc, int(round(0.25 / metres_per_pixel(frame))), axis=1)

    def hand_at(mask, height, closed, gesture):
        d, colours = frame.depth.copy(), frame.rgb.copy()
        colours[mask] = SKIN_RGB
        d[mask] = table - height
        return layer.update(colours, d, frame.intrinsics, skin=mask, hand_closed=closed, hand=mask, gesture=gesture)

    first = disc if low == "over the stack" else away
    hand_at(first, 0.17, False, "Empty")
    assert hand_at(first, 0.17, None, "Hold").held is None  # unsure: neither open nor closed
    assert hand_at(disc, 0.32, None, "Hold").held is None
    state = hand_at(disc, 0.32, True, "Grip")
    assert (state.held == "cube_green") is taken
    assert state.stack == (("cube_blue",) if taken else ("cube_blue", "cube_green"))


@pytest.mark.parametrize("moved, taken", [(0.0, True), (0.06, False)])
def test_a_hand_closed_on_nothing_keeps_looking_while_it_stays_where_it_closed(blue_green, moved, taken):
    """table_setting/bowl_first and cup_first, seed 14 at sensor 0.5: the pinch on the plate
    (Spoon, the plate's gesture) was read GripTrans for five frames, which takes nothing in
    plain view, and Spoon only then: past RETRY_FRAMES, so the plate was never taken. A hand
    closed on nothing keeps looking while it stays within objects.STILL_REACH of where it
    closed. Here a hand closes 10 cm beside the stack, read Grip (no prop's own) for six frames,
    then Hold, made the green cube's gesture: still there, it takes the cube; moved 6 cm along,
    it does not (passing, not grasping)."""
    import copy

    import cv2

    from testbed.perception.faults import SKIN_RGB, metres_per_pixel

    agent, frame = blue_green
    layer = copy.deepcopy(agent.perception.objects)
    layer.grasp_hints = {"Hold": ("cube_green",)}
    mpp = metres_per_pixel(frame)
    col, row = frame.intrinsics.project(np.array([layer.positions["cube_blue"]]))[0]
    table = np.median(frame.depth)

    def hand(offset):
        mask = np.zeros(frame.rgb.shape[:2], np.uint8)
        cv2.circle(mask, (int(round(col + offset / mpp)), int(round(row))), int(0.03 / mpp), 1, -1)
        return mask.astype(bool)

    def hand_at(mask, closed, gesture):
        d, colours = frame.depth.copy(), frame.rgb.copy()
        colours[mask] = SKIN_RGB
        d[mask] = table - 0.08
        return layer.update(colours, d, frame.intrinsics, skin=mask, hand_closed=closed, hand=mask, gesture=gesture)

    beside = hand(0.10)
    hand_at(beside, False, "Empty")
    for _ in range(6):
        assert hand_at(beside, True, "Grip").held is None  # the cubes are in plain view, apart from it
    state = hand_at(hand(0.10 + moved), True, "Hold")
    assert (state.held == "cube_green") is taken
    assert state.stack == (("cube_blue",) if taken else ("cube_blue", "cube_green"))
