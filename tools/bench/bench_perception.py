"""Benchmark perception: the per-frame cost of each step beside the render it reads, the full
GMM against its lookup table, perception's accuracy clean and under image faults, and the
close-up's accuracy against its render time.

    python tools/bench/bench_perception.py [--frames 30] [--seeds 1] [--gesture-n 150]
        [--faults light,camera,sensor,occlusion,frames] [--levels 0.25,0.5,1] [--jobs 2]
        [--gesture-seed 7] [--curve] [--curve-n 1500]

Prints one JSON object. `object_layer`: every 10 Hz frame of whole scripted runs (RUNS, `--seeds`
runs per task) scored against ground truth. `faults`: the same runs, and both gesture CNNs on
`--gesture-n` rendered hands, clean and under each image fault (perception/faults.py) at each
level, the faults applied to the frames before perception sees them (about 4 minutes on two
cores by default; `--seeds 3 --gesture-n 500` for tighter figures). `--curve` also trains a small modified CNN for each close-up sensor
resolution (256: no close-up, the overhead frame itself; then 384, 512, 768) on the same
seeded frames and scores it on fresh ones: the accuracy-against-render-time curve from which
the sensor resolution was chosen (takes a few minutes).
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np
import torch

from testbed.app.perception_agent import PerceptionAgent
from testbed.cli.gestures import TRAIN_SEED
from testbed.machine import describe_machine
from testbed.perception.calibration import calibrate_hand
from testbed.perception.faults import FAULTS, parse_faults
from testbed.perception.gesture_cnn import predict
from testbed.perception.hands import working_hand
from testbed.perception.images import balanced_luma, grey_world_gains, to_crcb
from testbed.sim.world import World


def _ms(fn, repeat: int) -> float:
    t = time.perf_counter()
    for _ in range(repeat):
        fn()
    return (time.perf_counter() - t) / repeat * 1000


def pipeline(frames: int) -> dict:
    torch.set_num_threads(1)
    world = World.build("tabletop", seed=0)
    agent = PerceptionAgent()
    agent.reset(world)
    world.human.start("grasp cup")
    world.step(420)
    reader, perception = agent.reader, agent.perception
    overview = world.render()
    location = perception.locate(overview)
    sensor = (reader.sensor, reader.sensor)
    close = world.camera.render_window(0, location.window_centre, location.window_size, sensor)
    mpp = reader.distance / overview.intrinsics.focal_px
    gains = grey_world_gains(overview.rgb)
    skin = reader.skin.segment(close.rgb, reader.window_mpp, gains)
    fix = working_hand(skin, reader.window_mpp, (close.rgb.shape[1] / 2, close.rgb.shape[0] / 2))
    luma = balanced_luma(close.rgb, gains)
    crop, _ = calibrate_hand(luma, fix.mask, reader.window_mpp)
    big = np.ascontiguousarray(np.tile(overview.rgb, (2, 3, 1))[:480, :640])
    crcb = to_crcb(big).reshape(-1, 2).astype(np.float64)
    result = {
        "render_overview_ms": _ms(world.render, frames),
        "render_close_up_ms": _ms(lambda: world.camera.render_window(0, location.window_centre,
                                                                     location.window_size, sensor), frames),
        "locate_hand_ms": _ms(lambda: perception.locate(overview), frames),
        "close_up_skin_ms": _ms(lambda: reader.skin.segment(close.rgb, reader.window_mpp, gains), frames),
        "calibrate_ms": _ms(lambda: calibrate_hand(balanced_luma(close.rgb, gains), fix.mask, reader.window_mpp),
                            frames),
        "cnn_both_ms": _ms(lambda: (predict(reader.modified, crop), predict(reader.traditional, crop)), frames),
        "object_layer_ms": _ms(lambda: perception.objects.update(overview.rgb, overview.depth, overview.intrinsics,
                                                                 location.fix.mask, True, location.fix.mask), frames),
        "whole_perception_ms": _ms(lambda: perception.observe(overview, perception.locate(overview), close), frames),
        "gmm_per_pixel_640x480_ms": _ms(lambda: reader.skin.log_density(crcb), 3),
        "gmm_lookup_640x480_ms": _ms(lambda: reader.skin.classify(big), frames),
        "metres_per_pixel": {"overview": mpp, "close_up": reader.window_mpp},
        "close_up_pixels": list(location.window_size),
    }
    result["perception_over_render"] = round(result["whole_perception_ms"] /
                                             (result["render_overview_ms"] + result["render_close_up_ms"]), 3)
    result["gmm_over_lookup"] = round(result["gmm_per_pixel_640x480_ms"] / result["gmm_lookup_640x480_ms"], 1)
    world.close()
    return {k: (round(v, 2) if isinstance(v, float) else v) for k, v in result.items()}


def curve(n: int, sensors=(256, 384, 512, 768)) -> list[dict]:
    from testbed.training.gesture_data import GestureFrames
    from testbed.training.gesture_training import Dataset, score, train

    rows = []
    for sensor in sensors:
        frames = GestureFrames(sensor=sensor)
        started = time.perf_counter()
        data = Dataset.from_samples(frames.samples(n, seed=1000))
        per_frame = (time.perf_counter() - started) / n * 1000
        check = Dataset.from_samples(frames.samples(300, seed=7))
        world = frames.world
        overview = world.render()
        location = working_hand(frames.skin.segment(overview.rgb, frames.overview_mpp, None, frames.region),
                                frames.overview_mpp)
        from testbed.perception.hands import window_for

        centre, size = window_for(location, (256, 256), (sensor, sensor), frames.sensor_focal, world.camera.spec.distance)
        render_ms = _ms(lambda: world.camera.render_window(0, centre, size, (sensor, sensor)), 10)
        model = train(data, fixed_c2=True, seed=0, epochs=25)
        rows.append({"sensor": sensor, "close_up_pixels": size[0], "close_up_render_ms": round(render_ms, 1),
                     "mm_per_pixel": round(frames.window_mpp * 1000, 2), "sample_ms": round(per_frame, 1),
                     "accuracy": round(score(model, check).accuracy, 4), "train_n": n})
        frames.close()
    return rows


RUNS = {"cube_stacking": ["place blue", "place red", "remove red", "place green", "place red", "stop"],
        "coffee_making": ["grasp cup", "place cup", "grasp spoon", "spoon up coffee", "place spoon", "grasp pot",
                          "pour water", "place pot", "stop"]}
SCORES = ("stack", "cup_content", "held", "gesture")
LEVELS = (0.25, 0.5, 1.0)
GESTURE_SEED = 7  # not one of TRAINING_SEEDS (below): `testbed gestures eval --seed 7`'s frames
#: `testbed gestures train`'s seeds: the training hands (chunks of SeedSequence([seed, chunk])) and
#: the held-out ones (seed + 1); the bench's hands are drawn from none of them.
TRAINING_SEEDS = (TRAIN_SEED, TRAIN_SEED + 1)
#: A hand is in full view when the overhead camera sees at least this share of its palm and
#: fingers (`hand_in_view`): the gesture CNNs are also scored on those hands alone.
FULL_VIEW_SHARE = 0.95
#: The hand model's links that are not palm or fingers: the forearm, and the drive's (drive_x ...),
#: which carry no shape. `hand_in_view` counts the pixels of every other link.
_FOREARM, _DRIVE = "forearm", "drive_"


def _condition(fault: str | None, level: float) -> dict[str, float]:
    return {} if fault is None else {fault: level}


def object_layer_run(task: str, seed: int, fault: str | None = None, level: float = 0.0, reader=None,
                     wrong: list | None = None) -> dict:
    """Every camera frame (10 Hz) of one whole scripted run through `PerceptionAgent`, with the
    image faults at their level (seeded by the run's seed), each frame's latest reading scored
    against ground truth (`reading_from_truth`): the stack in order, the cup's content, the
    prop in the hand, the gesture. A dropped frame leaves the last reading standing, as in
    the loop. `wrong`: a list to which each frame whose stack, content or held prop is wrong
    is appended, as a dict (tools/trace_object_layer.py)."""
    from testbed.app.readings import reading_from, reading_from_truth
    from testbed.perception.faults import ImageFaults

    levels = _condition(fault, level)
    world = World.build(task, seed=seed)
    agent = PerceptionAgent(reader, faults=ImageFaults(levels, seed) if levels else None)
    agent.reset(world)
    ok = dict.fromkeys(SCORES, 0)
    frames = 0
    try:
        for name in RUNS[task]:
            world.human.start(name)
            while world.human.busy:
                world.step()
                if not world.camera.due(world.time):
                    continue
                agent.on_frame(world.render())
                frames += 1
                if agent.latest is None:
                    continue
                o, t = reading_from(agent.latest), reading_from_truth(world)
                ok["stack"] += o.stack == t.stack
                ok["cup_content"] += o.contents.get("cup") == t.contents.get("cup")
                ok["held"] += o.held == t.held
                ok["gesture"] += o.gesture == t.gesture
                if wrong is not None and (o.stack, o.contents.get("cup"), o.held) != (
                        t.stack, t.contents.get("cup"), t.held):
                    wrong.append({"time": round(world.time, 2), "action": name,
                                  **{k: [getattr(o, k), getattr(t, k)] for k in ("stack", "held", "gesture")},
                                  "cup": [o.contents.get("cup"), t.contents.get("cup")]})
    finally:
        world.close()
    return {"frames": frames, **ok}


def _shares(runs: list[dict], seeds: list[int]) -> dict:
    frames = sum(r["frames"] for r in runs)
    return {"frames": frames, "seeds": seeds, **{k: round(sum(r[k] for r in runs) / frames, 4) for k in SCORES}}


def hand_in_view(n: int, seed: int = GESTURE_SEED, weights=None, only=None) -> list[float | None]:
    """For each of the `n` hands `gestures_under_faults` stages from `seed`, the share of its
    palm and fingers the overhead camera sees (ground truth, for scoring only: the palm's and the
    fingers' pixels in PyBullet's segmentation with every body in the scene, over those with only
    the hand and the prop it holds). Staged in a scene of its own, so the renders it adds leave
    the scored scene's images as they were (TinyRenderer keeps state in a client: README,
    "The committed network"). `only`: the hands to measure (the others are staged, to keep the
    draws, and get None). The staged set reaches from the table's near edge to under the
    robot's gripper at its home and beside the props, where part of a hand is hidden."""
    import pybullet as p

    from testbed.perception.weights_store import load_models
    from testbed.sim.world import STATIC
    from testbed.perception.gesture_cnn import GESTURES
    from testbed.training.gesture_data import HOLDS, GestureFrames

    _, skin, _ = load_models(*([weights] if weights else []))
    frames = GestureFrames(skin=skin)
    world, camera = frames.world, frames.world.camera
    hand = frames.hand.body
    names = {i: p.getJointInfo(hand.uid, i, physicsClientId=world.client)[12].decode()
             for i in range(p.getNumJoints(hand.uid, physicsClientId=world.client))}
    links = [i for i, name in names.items() if name != _FOREARM and not name.startswith(_DRIVE)]

    def hand_pixels() -> int:
        w, h = camera.spec.width, camera.spec.height
        seg = np.asarray(p.getCameraImage(w, h, camera.view, camera.projection, renderer=p.ER_TINY_RENDERER,
                                          flags=p.ER_SEGMENTATION_MASK_OBJECT_AND_LINKINDEX,
                                          physicsClientId=world.client)[4], np.int64)
        ours = (seg >= 0) & ((seg & ((1 << 24) - 1)) == hand.uid)
        return int((ours & np.isin((seg >> 24) - 1, links)).sum())

    others = [uid for name, uid in camera.body_ids.items() if name not in STATIC and uid != hand.uid]
    rng = np.random.default_rng(seed)
    shares = []
    try:
        for k in range(n):
            frames.stage(rng)
            if only is not None and k not in only:
                shares.append(None)
                continue
            held = HOLDS[GESTURES[frames.staged_label]]
            kept = {world.props[held].uid} if held else set()
            seen = hand_pixels()
            moved = [(uid, *p.getBasePositionAndOrientation(uid, physicsClientId=world.client))
                     for uid in others if uid not in kept]
            for uid, position, orientation in moved:
                p.resetBasePositionAndOrientation(uid, [position[0] + 50.0, position[1], position[2] - 50.0],
                                                  orientation, physicsClientId=world.client)
            alone = hand_pixels()
            for uid, position, orientation in moved:
                p.resetBasePositionAndOrientation(uid, position, orientation, physicsClientId=world.client)
            shares.append(seen / alone if alone else 0.0)
    finally:
        frames.close()
    return shares


def gestures_under_faults(n: int, conditions, seed: int = GESTURE_SEED, weights=None) -> dict:
    """Both gesture CNNs' accuracy on `n` rendered hands (testbed/training/gesture_data.py: a
    random gesture, pose, prop and light each) under each condition: the same scene read once
    per condition, the faults applied to its overview (where the hand is found) and to its
    close-up, after the camera's own noise (the same noise for every condition). Light, camera,
    sensor and occlusion draw their lamp, knock and pass from the sample's own seed (so the
    four lamps, warm or cold, brighter or dimmer, are all in the set), an occluder's pass from a
    random moment of its period. The pipeline follows the working hand from the frame before
    (`hands.FOLLOW_M`): each hand is found first in the clean overview (`hand_centre`) and
    followed into every condition, so a second hand passing by is judged as in the loop, not
    read afresh. A hand not found counts as wrong. (Dropped and late frames
    act on time, not on a frame's pixels: they are measured over the runs, `object_layer_run`,
    gesture included.)"""
    from testbed.perception.faults import PASS_PERIOD_S, ImageFaults
    from testbed.perception.gesture_cnn import predict
    from testbed.perception.weights_store import load_models
    from testbed.training.gesture_data import GestureFrames

    torch.set_num_threads(1)
    models, skin, _ = load_models(*([weights] if weights else []))
    frames = GestureFrames(skin=skin)
    rng = np.random.default_rng(seed)
    tally = {c: {"modified": 0, "traditional": 0, "missing": 0} for c in conditions}
    hands = {c: [] for c in conditions}  # per hand: (modified right, traditional right), None: not found
    try:
        for k in range(n):
            frames.stage(rng)
            moment = float(np.random.default_rng([seed, k]).uniform(0.0, PASS_PERIOD_S))
            follow = frames.hand_centre()
            for c in conditions:
                levels = _condition(*c)
                faults = ImageFaults(levels, seed * 100_003 + k) if levels else None
                sample = frames.read(np.random.default_rng([seed, k, 1]), faults, moment, randomised=False,
                                     follow=follow)
                if sample.crop is None:
                    tally[c]["missing"] += 1
                    hands[c].append(None)
                    continue
                crop = np.asarray(sample.crop, np.float32)[None]
                right = tuple(bool(predict(models[name], crop)[0][0] == sample.label)
                              for name in ("modified", "traditional"))
                for name, ok in zip(("modified", "traditional"), right):
                    tally[c][name] += int(ok)
                hands[c].append(right)
    finally:
        frames.close()
    return {c: {"modified": round(t["modified"] / n, 4), "traditional": round(t["traditional"] / n, 4),
                "missing": t["missing"], "n": n, "hands": hands[c]} for c, t in tally.items()}


def in_full_view(by_condition: dict, shares: list[float]) -> dict:
    """`gestures_under_faults`' figures with, beside them, the same over the hands in full view
    (`hand_in_view` at least FULL_VIEW_SHARE), a hand not found counting as wrong; its
    per-hand reads dropped."""
    view = np.asarray(shares) >= FULL_VIEW_SHARE
    out = {}
    for c, r in by_condition.items():
        hands = r["hands"]
        kept = [h for h, v in zip(hands, view) if v]
        right = {name: sum(1 for h in kept if h is not None and h[i]) for i, name in enumerate(("modified", "traditional"))}
        n = len(kept)
        out[c] = {**{k: v for k, v in r.items() if k != "hands"},
                  "in_full_view": {"modified": round(right["modified"] / n, 4) if n else None,
                                   "traditional": round(right["traditional"] / n, 4) if n else None,
                                   "missing": sum(1 for h in kept if h is None), "n": n}}
    return out


def _job(job):
    kind, args, weights = job
    if kind == "gestures":
        return job, gestures_under_faults(*args, weights=weights)
    if kind == "visibility":
        return job, hand_in_view(*args, weights=weights)
    task, seed, fault, level = args
    return job, object_layer_run(task, seed, fault, level, _reader(weights))


_READERS = {}


def _reader(weights):
    from testbed.perception.pipeline import GestureReader

    if weights not in _READERS:
        torch.set_num_threads(1)
        _READERS[weights] = GestureReader.from_weights(*([weights] if weights else []))
    return _READERS[weights]


def under_faults(faults, levels, seeds, gesture_n: int, jobs: int, weights: str | None = None,
                 gesture_seed: int = GESTURE_SEED) -> dict:
    """The gesture CNNs and the object layer, clean and under each fault at each level
    (perception/faults.py), in `jobs` processes: {"gestures": {fault: {level: ...}}, ...};
    `weights`: a folder of other weights than the committed ones; `gesture_seed`: the seed of
    the rendered hands (never a training seed)."""
    conditions = [(None, 0.0)] + [(f, lv) for f in faults for lv in levels]
    work = [("objects", (task, seed, f, lv), weights) for f, lv in conditions for task in RUNS for seed in seeds]
    if gesture_n:
        on_pixels = tuple(c for c in conditions if c[0] != "frames")
        work[:0] = [("gestures", (gesture_n, on_pixels, gesture_seed), weights),
                    ("visibility", (gesture_n, gesture_seed), weights)]
    results = {}
    if jobs <= 1:
        results = dict(_job(w) for w in work)
    else:
        import multiprocessing as mp

        with mp.get_context("spawn").Pool(jobs) as pool:
            results = dict(pool.imap_unordered(_job, work))
    out = {"levels": list(levels), "gestures": {}, "object_layer": {}}
    if gesture_n:
        shares = results[work[1]]
        out["gestures"] = _by_fault(in_full_view(results[work[0]], shares))
        out["hands_in_full_view"] = {"share": FULL_VIEW_SHARE, "n": int(sum(v >= FULL_VIEW_SHARE for v in shares)),
                                     "of": gesture_n}
    runs = {}
    for (kind, args, _), r in results.items():
        if kind == "objects":
            task, _, f, lv = args
            runs.setdefault((f, lv), {}).setdefault(task, []).append(r)
    out["object_layer"] = _by_fault({c: {task: _shares(rs, list(seeds)) for task, rs in sorted(by_task.items())}
                                     for c, by_task in runs.items()})
    return out


def _by_fault(by_condition: dict) -> dict:
    out = {}
    for (fault, level), value in by_condition.items():
        if fault is None:
            out["clean"] = value
        else:
            out.setdefault(fault, {})[f"{level:g}"] = value
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=30)
    parser.add_argument("--curve", action="store_true")
    parser.add_argument("--curve-n", type=int, default=1500)
    parser.add_argument("--seeds", type=int, default=1,
                        help="runs per task for the object layer's accuracy (seeds 0..N-1; 0: skip the runs)")
    parser.add_argument("--faults", default=",".join(FAULTS),
                        help=f"image faults to measure under (default all: {','.join(FAULTS)}; '' for none)")
    parser.add_argument("--levels", default=",".join(f"{v:g}" for v in LEVELS), help="fault levels (0..1)")
    parser.add_argument("--gesture-n", type=int, default=150,
                        help="rendered hands per condition for the CNNs' accuracy (0: skip)")
    parser.add_argument("--gesture-seed", type=int, default=GESTURE_SEED,
                        help=f"seed of the rendered hands (default {GESTURE_SEED}; not a training seed: "
                             f"{', '.join(map(str, TRAINING_SEEDS))})")
    parser.add_argument("--jobs", type=int, default=2, help="processes for the runs under faults")
    parser.add_argument("--weights", default=None, help="a folder of weights to score (default: the committed)")
    args = parser.parse_args()
    if args.gesture_seed in TRAINING_SEEDS:
        parser.error(f"--gesture-seed {args.gesture_seed} is a training seed: its hands are ones the CNNs learnt from")
    faults = [f for f in args.faults.split(",") if f]
    for f in faults:
        parse_faults(f"{f}=0")  # BadInput naming --fault for an unknown one
    levels = [float(v) for v in args.levels.split(",") if v]
    started = time.perf_counter()
    out = {"benchmark": "perception", "machine": describe_machine(),
           "command": " ".join(["python tools/bench/bench_perception.py", *sys.argv[1:]]),
           "per_frame": pipeline(args.frames)}
    measured = under_faults(faults, levels, range(args.seeds), args.gesture_n, args.jobs, args.weights,
                            args.gesture_seed)
    out["gesture_seed"] = args.gesture_seed
    out["object_layer"] = measured["object_layer"].get("clean", {})
    out["faults"] = measured
    out["faults_seconds"] = round(time.perf_counter() - started, 1)
    if args.curve:
        out["accuracy_against_render_time"] = curve(args.curve_n)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
