"""`testbed gestures`: train, evaluate and use the gesture CNNs (IRL paper, section 3.1).

    testbed gestures train [--n 4000] [--seed 1000] [--epochs 40] [--workers 2]
    testbed gestures eval --n 500 --seed 7 [--json]
    testbed gestures classify FRAME.png [--metres-per-pixel M] [--json]

Training renders labelled frames from the scene (testbed/training/gesture_data.py), fits the
skin model, trains the modified CNN and the traditional one, and writes their weights (small)
to testbed/perception/weights/, with the command and seed that made them.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from testbed.cli._common import add_json, emit
from testbed.errors import EXIT_OK, BadInput, Problem
from testbed.perception.weights_store import WEIGHTS, load_models, save_models

TRAIN_SEED = 1000
HOLDOUT = 500
CHECK_SET = "check_set.npz"  # held-out crops committed beside the weights
CHECK_SIZE = 200


def register(subparsers) -> None:
    parser = subparsers.add_parser("gestures", help="gesture CNNs: train, eval, classify")
    sub = parser.add_subparsers(dest="gestures_verb", metavar="SUBVERB")
    sub.required = True
    train = sub.add_parser("train", help="render labelled frames and train both networks")
    train.add_argument("--n", type=int, default=4000, help="training frames (default 4000)")
    train.add_argument("--seed", type=int, default=TRAIN_SEED, help=f"seed (default {TRAIN_SEED})")
    train.add_argument("--epochs", type=int, default=40)
    train.add_argument("--workers", type=int, default=2, help="rendering processes (default 2)")
    train.add_argument("--out", default=str(WEIGHTS), help="folder for the weights")
    add_json(train)
    train.set_defaults(func=_train)
    ev = sub.add_parser("eval", help="accuracy of both networks on fresh rendered frames")
    ev.add_argument("--n", type=int, required=True)
    ev.add_argument("--seed", type=int, required=True, help="a seed other than the training seeds")
    ev.add_argument("--workers", type=int, default=2)
    ev.add_argument("--weights", default=str(WEIGHTS))
    add_json(ev)
    ev.set_defaults(func=_eval)
    cl = sub.add_parser("classify", help="the gesture in one image (an overhead close-up of the hand)")
    cl.add_argument("image")
    cl.add_argument("--metres-per-pixel", type=float, default=None,
                    help="image scale at the table (default: the close-up sensor's)")
    cl.add_argument("--weights", default=str(WEIGHTS))
    add_json(cl)
    cl.set_defaults(func=_classify)


def _bar(total: int, label: str):
    from tqdm import tqdm

    return tqdm(total=total, desc=label, unit="frame", file=sys.stderr, leave=False)


def _check_n(n: int) -> None:
    if n < 1:
        raise BadInput("--n", Problem("", "a positive number of frames", str(n)))


def _train(args: argparse.Namespace) -> int:
    from testbed.training.gesture_data import SENSOR, GestureFrames, render_samples
    from testbed.training.gesture_training import Dataset, score, train

    _check_n(args.n)
    started = time.time()
    with _bar(args.n + HOLDOUT, "rendering") as bar:
        samples = render_samples(args.n, args.seed, args.workers, progress=bar.update)
        holdout = render_samples(HOLDOUT, args.seed + 1, args.workers, progress=bar.update)
    data, check = Dataset.from_samples(samples), Dataset.from_samples(holdout)
    models, scores = {}, {}
    for name, fixed in (("modified", True), ("traditional", False)):
        with _bar(args.epochs, f"training {name}") as bar:
            models[name] = train(data, fixed, seed=args.seed, epochs=args.epochs, progress=bar.update)
        scores[name] = score(models[name], check)
    frames = GestureFrames(sensor=SENSOR)
    try:
        skin, camera = frames.skin, frames.world.camera.spec
    finally:
        frames.close()
    meta = {"command": " ".join(["testbed", "gestures", "train", "--n", str(args.n), "--seed", str(args.seed),
                                 "--epochs", str(args.epochs)]),
            "seed": args.seed, "n": args.n, "holdout_seed": args.seed + 1, "sensor": SENSOR,
            "camera_distance": camera.distance, "camera_fov": camera.fov,
            "holdout_accuracy": {k: s.accuracy for k, s in scores.items()}}
    meta["check_set_accuracy"] = {k: _check_set_accuracy(models[k], check) for k in models}
    save_models(args.out, models, skin, meta)
    np.savez_compressed(Path(args.out) / CHECK_SET, crops=check.crops[:CHECK_SIZE].astype(np.float16).astype(np.float32),
                        labels=check.labels[:CHECK_SIZE])
    doc = {"n": args.n, "seed": args.seed, "epochs": args.epochs, "missing": data.missing,
           "holdout": {k: s.as_dict() for k, s in scores.items()}, "seconds": round(time.time() - started, 1),
           "out": args.out}
    emit(args, doc, [f"trained on {len(data.labels)} frames ({data.missing} without a hand found) in "
                     f"{doc['seconds']} s", *(f"{k}: {s.accuracy:.2%} on {s.n} held-out frames"
                                             for k, s in scores.items()), f"weights in {args.out}"])
    return EXIT_OK


def _check_set_accuracy(model, check) -> float:
    """Accuracy on the first CHECK_SIZE held-out crops, as stored (float16): the committed
    number a test reproduces from the committed weights."""
    from testbed.perception.gesture_cnn import predict

    crops = check.crops[:CHECK_SIZE].astype(np.float16).astype(np.float32)
    predicted, _ = predict(model, crops)
    return float(np.mean(predicted == check.labels[:CHECK_SIZE]))


def _eval(args: argparse.Namespace) -> int:
    from testbed.training.gesture_data import render_samples
    from testbed.training.gesture_training import Dataset, score

    _check_n(args.n)
    models, _, meta = load_models(args.weights)
    used = {meta.get("seed"), meta.get("holdout_seed")}
    if args.seed in used:
        raise BadInput("--seed", Problem("", "a seed the weights were not trained or checked on "
                                         f"(not {sorted(s for s in used if s is not None)})", str(args.seed)))
    with _bar(args.n, "rendering") as bar:
        data = Dataset.from_samples(render_samples(args.n, args.seed, args.workers, progress=bar.update))
    modified, traditional = score(models["modified"], data), score(models["traditional"], data)
    doc = {"accuracy": modified.accuracy, "baseline_accuracy": traditional.accuracy,
           "per_class": modified.per_class, "confusion": modified.confusion,
           "baseline_per_class": traditional.per_class, "baseline_confusion": traditional.confusion,
           "n": args.n, "seed": args.seed, "missing": data.missing}
    lines = [f"modified CNN {modified.accuracy:.2%}, traditional CNN {traditional.accuracy:.2%} "
             f"on {args.n} fresh frames (seed {args.seed}; {data.missing} without a hand found)",
             "per class (modified): " + ", ".join(f"{k} {v:.1%}" for k, v in modified.per_class.items())]
    emit(args, doc, lines)
    return EXIT_OK


def _classify(args: argparse.Namespace) -> int:
    from testbed.perception.images import read_rgb
    from testbed.perception.pipeline import GestureReader

    image = read_rgb(args.image)
    reader = GestureReader.from_weights(args.weights)
    mpp = args.metres_per_pixel or reader.window_mpp
    if mpp <= 0:
        raise BadInput("--metres-per-pixel", Problem("", "a positive scale", str(mpp)))
    result = reader.read_close_up(image, mpp)
    if result is None:
        raise BadInput(args.image, Problem("", "an image with a hand in it", "no hand-sized skin found"))
    doc = {"image": args.image, "gesture": result.gesture, "confidence": result.confidence,
           "baseline_gesture": result.baseline_gesture}
    emit(args, doc, [f"{args.image}: {result.gesture} ({result.confidence:.0%}); "
                     f"traditional CNN: {result.baseline_gesture}"])
    return EXIT_OK
