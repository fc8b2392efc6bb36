"""Benchmark perception: the per-frame cost of each step beside the render it reads, the full
GMM against its lookup table, and the close-up's accuracy against its render time.

    python tools/bench/bench_perception.py [--frames 30] [--curve] [--curve-n 1500]

Prints one JSON object. `--curve` also trains a small modified CNN for each close-up sensor
resolution (256: no close-up, the overhead frame itself; then 384, 512, 768) on the same
seeded frames and scores it on fresh ones: the accuracy-against-render-time curve from which
the sensor resolution was chosen (takes a few minutes).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import torch

from testbed.app.perception_agent import PerceptionAgent
from testbed.machine import describe_machine
from testbed.perception.calibration import calibrate
from testbed.perception.gesture_cnn import predict
from testbed.perception.hands import working_hand
from testbed.perception.images import grey_world_gains, to_crcb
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
    crop, _ = calibrate(fix.mask, reader.window_mpp)
    big = np.ascontiguousarray(np.tile(overview.rgb, (2, 3, 1))[:480, :640])
    crcb = to_crcb(big).reshape(-1, 2).astype(np.float64)
    result = {
        "render_overview_ms": _ms(world.render, frames),
        "render_close_up_ms": _ms(lambda: world.camera.render_window(0, location.window_centre,
                                                                     location.window_size, sensor), frames),
        "locate_hand_ms": _ms(lambda: perception.locate(overview), frames),
        "close_up_skin_ms": _ms(lambda: reader.skin.segment(close.rgb, reader.window_mpp, gains), frames),
        "calibrate_ms": _ms(lambda: calibrate(fix.mask, reader.window_mpp), frames),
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


def object_layer_accuracy(seeds) -> dict:
    """Every camera frame (10 Hz) of whole scripted runs, scored against ground truth."""
    out = {}
    for task, actions in RUNS.items():
        ok = {"stack": 0, "cup_content": 0, "held": 0, "gesture": 0}
        frames = 0
        for seed in seeds:
            world = World.build(task, seed=seed)
            agent = PerceptionAgent()
            agent.reset(world)
            for name in actions:
                world.human.start(name)
                while world.human.busy:
                    world.step()
                    if world.camera.due(world.time):
                        agent.on_frame(world.render())
                        o, t = agent.latest, world.task_state()
                        frames += 1
                        ok["stack"] += o.objects.stack == t.stack
                        ok["cup_content"] += o.objects.contents.get("cup") == t.contents.get("cup")
                        ok["held"] += o.objects.held == t.held["hand_right"]
                        ok["gesture"] += o.gesture == t.gestures["hand_right"]
            world.close()
        out[task] = {"frames": frames, "seeds": list(seeds), **{k: round(v / frames, 4) for k, v in ok.items()}}
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=30)
    parser.add_argument("--curve", action="store_true")
    parser.add_argument("--curve-n", type=int, default=1500)
    parser.add_argument("--seeds", type=int, default=3, help="runs per task for the object layer's accuracy")
    args = parser.parse_args()
    out = {"benchmark": "perception", "machine": describe_machine(),
           "per_frame": pipeline(args.frames), "object_layer": object_layer_accuracy(range(args.seeds))}
    if args.curve:
        out["accuracy_against_render_time"] = curve(args.curve_n)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
