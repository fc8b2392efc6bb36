"""Labelled hand frames rendered from the scene, for training and evaluating the gesture CNNs.

Each sample puts the simulated right hand somewhere over the table in one of the five
gestures (with finger jitter), holding the prop that goes with it (IRL paper, Table 1: the
cup for Hold and Grip, the pot for GripTrans, the spoon for Spoon, nothing for Empty), at a
random place (from its rest at the table's edge, where the runs keep it between actions, to
far in), heading and tilt, under a random light, with camera noise. A quarter of the
samples are transitive: the fingers part-way between two gestures that follow each other in
the tasks, labelled with the closer one (the paper: "assigned to the gesture type in the
closest preceding or successive frame").

Domain randomisation: half the samples (LOOK_SHARE) are seen through a randomised camera
(`CameraLook`: an exposure and a colour cast applied before the 8-bit clip, read noise, lens
blur and JPEG compression, drawn per sample from ranges of their own, not from
perception/faults.py's, each of the last three present with probability LOOK_EACH), so the
networks learn the ragged, holed, noisy hands a worse camera gives; the other half through the
clean camera the scene renders. The bench scores the networks on clean frames and under the
fault module's faults (tools/bench/bench_perception.py).

The frame then goes through the perception pipeline exactly as at run time: skin in the
overhead frame, the working hand found, its close-up read out of the high-resolution sensor,
skin again, pose calibration, the 50 x 50 crop of the hand's luma inside its mask. The grips
(how each prop sits in the hand) come from the simulated human really grasping each prop
once.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import cv2
import numpy as np
import pybullet as p

from testbed.perception.calibration import calibrate_hand
from testbed.perception.gesture_cnn import GESTURES
from testbed.perception.hands import HandFix, table_region, window_for, working_hand
from testbed.perception.images import balanced_luma, grey_world_gains, jpeg
from testbed.perception.skin import SkinModel, skin_samples
from testbed.sim.camera import Light
from testbed.sim.gestures import HAND_JOINTS, gesture_vector
from testbed.sim.hand import DRIVE_JOINTS, YAW_FORWARD
from testbed.sim.poses import compose
from testbed.sim.world import World
from testbed.tasks.loader import load_task

HOLDS = {"Empty": None, "Hold": "cup", "Grip": "cup", "GripTrans": "pot", "Spoon": "spoon"}
#: Gestures that follow each other in the tasks: where transitive frames come from.
TRANSITIONS = (("Empty", "Hold"), ("Hold", "Grip"), ("Grip", "Empty"), ("Empty", "GripTrans"),
               ("GripTrans", "Empty"), ("Empty", "Spoon"), ("Spoon", "Empty"))
SENSOR = 512  # the overhead sensor's side in pixels for close-ups (see tools/bench/bench_perception.py)
TRANSITIVE_SHARE = 0.25
REACH_Y = (-0.42, 0.15)  # across the table (metres): from the hand's rest at its edge (-0.4) to far in
NOISE_SIGMA = 2.5  # camera noise, grey levels
LOOK_SHARE = 0.5  # samples seen through a randomised camera (CameraLook)
LOOK_EACH = 0.8  # ... each of its blur, read noise and JPEG present in such a sample
EXPOSURE = (0.75, 1.35)  # the randomised camera: exposure gain
CAST = (0.87, 1.15)  # ... each channel's gain besides
LOOK_NOISE = (0.0, 9.0)  # ... read noise s.d., grey levels
LOOK_BLUR = (0.0, 1.1)  # ... lens blur s.d., pixels
LOOK_QUALITY = (30, 96)  # ... JPEG quality


@dataclass(frozen=True)
class Sample:
    crop: np.ndarray | None  # 50 x 50 in 0..1, None if the pipeline found no hand
    label: int
    gesture: str
    transitive: bool


@dataclass(frozen=True)
class CloseUp:
    """What a hand's crop is read from: its close-up as the camera delivered it, the overview's
    white-balance gains (the close-up is balanced with them) and the forearm-to-fingers axis
    the overview saw (`calibration.hand_pose`'s `towards`)."""

    rgb: np.ndarray
    gains: np.ndarray
    axis: tuple[float, float]


@dataclass(frozen=True)
class CameraLook:
    """A randomised camera for one training sample (the module doc): per-channel gains applied
    before the 8-bit clip (exposure times cast), then blur, read noise and JPEG, each of the
    last three present or not."""

    gains: tuple[float, float, float]
    blur: float  # s.d., pixels (0: none)
    noise: float  # s.d., grey levels (0: none)
    quality: int  # JPEG quality (0: not compressed)

    @classmethod
    def draw(cls, rng: np.random.Generator) -> CameraLook:
        exposure = rng.uniform(*EXPOSURE)
        gains = tuple(float(exposure * g) for g in rng.uniform(*CAST, 3))
        on = rng.random(3) < LOOK_EACH
        return cls(gains, float(rng.uniform(*LOOK_BLUR)) * on[0], float(rng.uniform(*LOOK_NOISE)) * on[1],
                   int(rng.integers(LOOK_QUALITY[0], LOOK_QUALITY[1] + 1)) * int(on[2]))

    def apply(self, rgb: np.ndarray, rng: np.random.Generator | None) -> np.ndarray:
        out = np.clip(rgb.astype(np.float32) * np.asarray(self.gains, np.float32), 0, 255)
        if self.blur > 0.05:
            out = cv2.GaussianBlur(out, (0, 0), self.blur)
        if self.noise > 0 and rng is not None:
            out = out + rng.normal(0.0, self.noise, out.shape).astype(np.float32)
        out = np.clip(out, 0, 255).astype(np.uint8)
        return jpeg(out, self.quality) if self.quality else out


def random_light(rng: np.random.Generator) -> Light:
    """Light from anywhere above, dimmer or brighter and tinted, but not overexposed (a
    camera's exposure control keeps the brightest surface, ambient plus diffuse, under 1.1)."""
    direction = (float(rng.uniform(-0.6, 0.6)), float(rng.uniform(-0.6, 0.6)), 1.0)
    ambient = float(rng.uniform(0.35, 0.6))
    diffuse = float(min(rng.uniform(0.3, 0.55), 1.1 - ambient))
    return Light(direction=direction, ambient=ambient, diffuse=diffuse,
                 tint=tuple(float(v) for v in rng.uniform(0.85, 1.1, 3)))


class GestureFrames:
    """A scene to render labelled hand frames from; `samples(n, seed)` is deterministic."""

    def __init__(self, sensor: int = SENSOR, overview: int = 256, skin: SkinModel | None = None):
        task = load_task("coffee_making")
        task = replace(task, camera=replace(task.camera, width=overview, height=overview))
        self.sensor = sensor
        self.world = World.build(task, seed=0)
        self.grips = self._record_grips()
        self.skin = skin or fit_skin(self.world)
        cam = self.world.camera
        self.overview_mpp = cam.spec.distance / cam.intrinsics.focal_px
        self.sensor_focal = cam.intrinsics.focal_px * sensor / overview
        self.window_mpp = cam.spec.distance / self.sensor_focal
        self.hand = self.world.human.hand
        self.homes = dict(self.world.homes)
        table = self.world.task.table
        self.region = table_region(cam.intrinsics, table.height, (table.size[0] / 2, table.size[1] / 2))

    def close(self) -> None:
        self.world.close()

    def _record_grips(self):
        """Where each prop sits in the palm when the simulated human really holds it."""
        grips = {}
        for prop in ("cup", "pot", "spoon"):
            self.world.perform(f"grasp {prop}")
            grips[prop] = self.world.human.hand.grip
            self.world.perform(f"place {prop}")
        return grips

    # ------------------------------------------------------------------ one sample

    def _pose(self, gesture: str, rng: np.random.Generator) -> np.ndarray:
        table = self.world.task.table.height
        x, y = rng.uniform(-0.45, 0.35), rng.uniform(*REACH_Y)
        z = table + rng.uniform(0.10, 0.24) + (0.10 if HOLDS[gesture] else 0.0)
        yaw = YAW_FORWARD + rng.uniform(-0.6, 0.6)
        pitch, roll = rng.uniform(-0.15, 0.15), rng.uniform(-0.2, 0.2)
        tilt = rng.random() < 0.2
        if tilt and gesture == "GripTrans":
            pitch = rng.uniform(0.4, 1.3)  # pouring
        if tilt and gesture == "Spoon":
            roll = -rng.uniform(0.8, 1.7)  # turning the spoon over
        return np.array([x, y, z, yaw, pitch, roll])

    def _place(self, drive: np.ndarray, fingers: np.ndarray, holding: str | None) -> None:
        body = self.hand.body
        for name, value in zip(DRIVE_JOINTS + HAND_JOINTS, np.concatenate([drive, fingers])):
            p.resetJointState(body.uid, body.joint_index(name), float(value), physicsClientId=body.client)
        for name, home in self.homes.items():
            prop = self.world.props[name]
            pose = compose(self.hand.palm(), self.grips[name]) if name == holding else home
            p.resetBasePositionAndOrientation(prop.uid, pose.position, pose.orientation,
                                              physicsClientId=prop.client)

    def sample(self, rng: np.random.Generator, faults=None) -> Sample:
        """One labelled sample; `faults` (`perception.faults.ImageFaults`): what the camera
        does wrong to this sample's frames (see `close_up_from_scene`)."""
        self.stage(rng)
        return self.read(rng, faults)

    def stage(self, rng: np.random.Generator) -> None:
        """Pose the hand (a gesture, a prop in it) and light the scene for the next sample;
        `read` then reads it, as often as wanted (under different faults, say)."""
        gesture = GESTURES[rng.integers(len(GESTURES))]
        transitive = rng.random() < TRANSITIVE_SHARE
        fingers = gesture_vector(gesture, 0.08, rng)
        if transitive:
            pairs = [t for t in TRANSITIONS if gesture in t]
            a, b = pairs[rng.integers(len(pairs))]
            other = b if a == gesture else a
            s = rng.uniform(0.0, 0.49)  # the labelled gesture stays the closer one
            fingers = (1 - s) * fingers + s * gesture_vector(other, 0.08, rng)
        holding = HOLDS[gesture]
        self._place(self._pose(gesture, rng), fingers, holding)
        self.world.camera.light = random_light(rng)
        look = CameraLook.draw(rng)
        self._staged = (gesture, transitive, look if rng.random() < LOOK_SHARE else None)

    def read(self, rng: np.random.Generator | None, faults=None, time: float | None = None,
             randomised: bool = True, follow: tuple[float, float] | None = None) -> Sample:
        """The staged sample through the run-time pipeline: overview, hand, close-up
        (`read_close_up`), crop (`crop_of`); `randomised`: through its randomised camera, if it
        drew one (False: the clean camera, for scoring); `follow`: the last frame's working
        hand, as the run-time pipeline follows it (`hand_centre`; `hands.working_hand`)."""
        gesture, transitive, _ = self._staged
        close = self.read_close_up(rng, faults, time, randomised, follow)
        return Sample(None if close is None else self.crop_of(close), GESTURES.index(gesture), gesture, transitive)

    def read_close_up(self, rng: np.random.Generator | None, faults=None, time: float | None = None,
                      randomised: bool = True, follow: tuple[float, float] | None = None) -> CloseUp | None:
        """The staged sample's close-up (`close_up_from_scene`), as `read` takes its crop from."""
        return self.close_up_from_scene(rng, faults, time, self._staged[2] if randomised else None, follow)

    def hand_centre(self) -> tuple[float, float] | None:
        """The staged hand's middle in the clean overview (`HandFix.centre`, pixels), as the
        frame before would have shown it: what the run-time pipeline follows into a frame where
        a second hand is in view (`read`'s `follow`). None: no hand in view."""
        fix = working_hand(self.skin.segment(self.world.render().rgb, self.overview_mpp, None, self.region),
                           self.overview_mpp)
        return None if fix is None else fix.centre

    @property
    def staged_label(self) -> int:
        """The staged sample's gesture, as its index in GESTURES."""
        return GESTURES.index(self._staged[0])

    def close_up_from_scene(self, rng: np.random.Generator | None = None, faults=None,
                            time: float | None = None, look: CameraLook | None = None,
                            follow: tuple[float, float] | None = None) -> CloseUp | None:
        """The overview, the working hand in it and its close-up, as the camera delivers them.
        `look`: a randomised camera (training); `faults` (`ImageFaults`), if given, acts on the
        overview and the close-up after the camera's own noise, as `PerceptionAgent.on_frame`
        applies them (a dropped frame, or no hand in the overview: None); `time`: the frame's
        time for them (an occluder passes by the clock); `follow`: the last frame's working
        hand (`hands.working_hand`)."""
        world = self.world
        overview = world.render()
        if time is not None:
            overview = replace(overview, time=time)
        seen = _noisy(overview.rgb, rng)
        if look is not None:
            seen = look.apply(seen, rng)
        if faults is not None:
            faulty = faults.overview(replace(overview, rgb=seen))
            if faulty is None:
                return None
            seen = faulty.rgb
        gains = grey_world_gains(seen)
        fix = working_hand(self.skin.segment(seen, self.overview_mpp, gains, self.region), self.overview_mpp,
                           follow=follow)
        if fix is None:
            return None
        centre, size = window_for(fix, (overview.rgb.shape[1], overview.rgb.shape[0]),
                                  (self.sensor, self.sensor), self.sensor_focal, world.camera.spec.distance)
        close = world.camera.render_window(world.time, centre, size, (self.sensor, self.sensor))
        close_rgb = _noisy(close.rgb, rng)
        if look is not None:
            close_rgb = look.apply(close_rgb, rng)
        if faults is not None:
            close_rgb = faults.close_up(close_rgb, self.window_mpp)
        return CloseUp(close_rgb, gains, fix.pose.axis)

    def hand_of(self, close: CloseUp, segment=None) -> HandFix | None:
        """The working hand in a close-up, as `GestureReader.read_close_up` finds it (None: no
        hand in it); `segment`: another skin segmentation than the model's
        (`SkinModel.segment`'s signature), for trying a remedy on the same close-ups
        (tools/gesture_remedies.py)."""
        segment = segment or self.skin.segment
        middle = (close.rgb.shape[1] / 2, close.rgb.shape[0] / 2)
        return working_hand(segment(close.rgb, self.window_mpp, close.gains), self.window_mpp, middle, close.axis)

    def crop_of(self, close: CloseUp, segment=None) -> np.ndarray | None:
        """The close-up's hand, calibrated and cut to 50 x 50 as `GestureReader.read_close_up`
        cuts it (`calibrate_hand`: its luma inside the mask; None: no hand in it); `segment`:
        as for `hand_of`."""
        near = self.hand_of(close, segment)
        if near is None:
            return None
        crop, _ = calibrate_hand(balanced_luma(close.rgb, close.gains), near.mask, self.window_mpp,
                                 towards=near.pose.axis)
        return crop

    def samples(self, n: int, seed: int, progress=None) -> list[Sample]:
        rng = np.random.default_rng(seed)
        out = []
        for _ in range(n):
            out.append(self.sample(rng))
            if progress is not None:
                progress(1)
        return out


def _noisy(rgb: np.ndarray, rng: np.random.Generator | None) -> np.ndarray:
    if rng is None:
        return rgb
    noise = rng.normal(0.0, NOISE_SIGMA, rgb.shape)
    return np.clip(rgb + noise, 0, 255).astype(np.uint8)


def fit_skin(world: World, frames: int = 6, seed: int = 0) -> SkinModel:
    """Fit the skin model on frames of one light setting (the default), the hands' pixels
    picked by the segmentation buffer: ground truth is used to train, never to run."""
    rng = np.random.default_rng(seed)
    world.camera.light = Light()
    samples = []
    hand = world.human.hand
    for k in range(frames):
        drive = np.array([rng.uniform(-0.4, 0.3), rng.uniform(-0.3, 0.1), world.task.table.height + 0.15,
                          YAW_FORWARD + rng.uniform(-0.5, 0.5), 0.0, 0.0])
        fingers = gesture_vector(GESTURES[k % len(GESTURES)])
        body = hand.body
        for name, value in zip(DRIVE_JOINTS + HAND_JOINTS, np.concatenate([drive, fingers])):
            p.resetJointState(body.uid, body.joint_index(name), float(value), physicsClientId=body.client)
        frame = world.render()
        truth = np.isin(frame.segmentation, [uid for name, uid in frame.body_ids.items() if name.startswith("hand_")])
        samples.append(skin_samples(frame.rgb, truth, limit=4000, rng=rng))
    return SkinModel.fit(np.concatenate(samples), seed=seed)


# ---------------------------------------------------------------------------- in parallel

CHUNK = 100  # samples per chunk: the unit of seeding, so any number of workers gives the same set


def _chunk(args) -> list[Sample]:
    seed, index, size, sensor = args
    frames = chunk_frames(sensor)
    try:
        rng = np.random.default_rng(np.random.SeedSequence([seed, index]))
        return [frames.sample(rng) for _ in range(size)]
    finally:
        frames.close()


def chunk_close_ups(frames: GestureFrames, seed: int, index: int, size: int) -> list[tuple[int, CloseUp | None]]:
    """Chunk `index` of `seed`'s hands in `frames`, drawn as `_chunk` draws them, before
    their crops are cut: (label, close-up or None) for each."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, index]))
    out = []
    for _ in range(size):
        frames.stage(rng)
        out.append((frames.staged_label, frames.read_close_up(rng)))
    return out


_SKIN: list[SkinModel] = []  # the skin model this process fitted, once


def chunk_frames(sensor: int = SENSOR) -> GestureFrames:
    """A fresh scene (its own PyBullet clients) for one chunk of samples; close it after.

    PyBullet's TinyRenderer keeps state in a client from one image to the next: a close-up can
    differ by a grey level in a pixel with what its client drew before (seed 1000, chunk 160,
    hand 34, after one overview more: `tools/render_history.py`). A worker that rendered its
    chunks in one scene gave each chunk the history of the chunks it happened to be handed
    before, so two runs of `gestures train` on two workers could train on crops that differ in
    a few hands, and SGD makes two networks of them. In a scene of its own, a chunk's samples
    depend on its seed alone. The skin model is fitted once per process, in a scene of its own
    (the same model in every process), and shared."""
    if not _SKIN:
        first = GestureFrames(sensor=sensor)
        _SKIN.append(first.skin)
        first.close()
    return GestureFrames(sensor=sensor, skin=_SKIN[0])


def render_samples(n: int, seed: int, workers: int = 1, sensor: int = SENSOR, progress=None) -> list[Sample]:
    """`n` labelled samples from `seed`, rendered by `workers` processes; the same set
    whatever the number of workers (each chunk of CHUNK samples has its own seed and its own
    scene, `chunk_frames`)."""
    jobs = [(seed, i, min(CHUNK, n - i * CHUNK), sensor) for i in range((n + CHUNK - 1) // CHUNK)]
    out: list[Sample] = []
    if workers <= 1:
        for job in jobs:
            out += _chunk(job)
            if progress:
                progress(job[2])
        return out
    import multiprocessing as mp

    with mp.get_context("spawn").Pool(workers) as pool:
        for job, chunk in zip(jobs, pool.imap(_chunk, jobs)):
            out += chunk
            if progress:
                progress(job[2])
    return out
