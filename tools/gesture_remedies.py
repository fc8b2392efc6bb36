"""Remedies for the modified CNN under the sensor fault, each tried on the same hands.

    python tools/gesture_remedies.py [--n 18000] [--seed 1000] [--train-seed S] [--score-n 1000] [--jobs 2]
                                     [--remedies baseline,double_n,...] [--cache DIR] [--parts [PART,...]]

Issue 23 asks the modified CNN for the paper's 97.24 % at the moderate sensor fault (blur,
read noise, JPEG at quality 60: perception/faults.py). This tool measures what each remedy
buys there. The training close-ups of `testbed gestures train --n N --seed S` (the same
hands, lamps and randomised cameras, `gesture_data.render_samples`' chunks) and the bench's
hands (`bench_perception.py`'s seed 7, clean and at sensor 0.5, as its gesture columns
read them) are rendered once and kept in `--cache`, in folders named by the code that
rendered them (the training chunks each in a scene of its own, as `render_samples` renders
them; the scoring chunks one after another in the process's one scene, with `--jobs 1`:
the bench's own scene is another, so a rare pixel may differ from its reads); each remedy then cuts its training crops
from those close-ups, trains a modified CNN (seed S or `--train-seed`, the committed epochs)
and scores it on the bench's hands, a hand not found counting as wrong: clean, at sensor
0.5, and with the light fault at 0.5 applied to the clean close-up (`light_applied`: the
bench's lamp for each hand, the white balance's gains divided by it, as the overview's grey
world would give them when nothing clips there). Prints one JSON object.
`--parts` also scores the committed weights on the bench's clean close-ups with each part of
the sensor fault alone, at level 0.5 (blur, read noise, both, JPEG, and JPEG keeping the chroma
at full resolution, 4:4:4, where the fault's is 4:2:0, as nearly every camera's): which part
takes the hands.

    baseline     the committed recipe (n 18000, seed 1000; the committed weights, which
                 `gestures train` made from the same recipe and seed, read otherwise: README,
                 "The committed network")
    double_n     twice the hands (`--n 2N`: the first N are the baseline's)
    closing      a 3 x 3 closing of a quarter of the training crops, as JPEG's coarse chroma
                 merges fingers
    capacity     C4 32 maps and H8 128 units (the paper fixes neither)
    guided_mask  each channel of the close-up made a local linear function of its luma (a
                 guided filter, He et al. 2010) before the skin model: JPEG keeps luma at
                 full resolution and chroma at half
    luma_snap    pixels within a pixel of the mask's edge assigned to skin or background by the
                 nearer of the local skin and background luma
    sensor_768   the close-up from a 768-pixel sensor (2.1 mm a pixel, not 3.1), trained and
                 scored there
    sensor_copies  each training close-up twice: as rendered, and through the fault module's
                 own sensor fault (`faults.degrade`) at a level drawn from [0, 1]
    sensor_matched each training close-up twice: as rendered, and through the sensor fault at
                 exactly the scored level 0.5 (not a recipe: a ceiling on what training on the
                 fault can buy, with the crops as the pipeline cuts them)
    crease_cut   the luma's dark creases (a 5 x 5 black-hat deeper than 30 grey levels: the
                 gaps between fingertips, kept in luma at full resolution) taken out of the
                 skin model's raw mask
    binary_mask  the network reads the calibrated binary mask, the paper's input (section 3.1),
                 not the hand's luma inside it (`calibration.calibrate_hand`, the pipeline's
                 input since the luma was found to keep what JPEG's chroma loses; until then
                 this tool's `luma_inside`)

Two remedies joined with `+` are applied together (`binary_mask+double_n`: the paper's input
on twice the hands), where they do not each replace the same step (two segmentations, or
both kinds of sensor copies).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import multiprocessing as mp
import pickle
import sys
import time
from pathlib import Path

import cv2
import numpy as np
import torch
from torch import nn

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from testbed.batch.code_digest import code_digest  # noqa: E402
from testbed.perception.calibration import calibrate  # noqa: E402
from testbed.perception.faults import (  # noqa: E402
    PASS_PERIOD_S, ImageFaults, blur, degrade, jpeg_quality, read_noise)
from testbed.perception.gesture_cnn import GestureCNN, predict  # noqa: E402
from testbed.perception.images import apply_gains, jpeg, rgb_to_ycrcb  # noqa: E402
from testbed.perception.weights_store import load_models  # noqa: E402
from testbed.training import gesture_data  # noqa: E402
from testbed.training.gesture_training import Dataset, shift_and_turn, train  # noqa: E402

REMEDIES = ("baseline", "double_n", "closing", "capacity", "guided_mask", "luma_snap", "sensor_768",
            "sensor_copies", "sensor_matched", "crease_cut", "binary_mask")
SCORE_SEED = 7  # bench_perception.GESTURE_SEED
SENSOR_FAULT = {"sensor": 0.5}
CLOSING_SHARE = 0.25
GUIDED_RADIUS, GUIDED_EPS = 2, 4.0  # 5 x 5 windows; eps in grey levels squared
SNAP_RADIUS, SNAP_WINDOW, SNAP_CONTRAST = 1, 7, 12.0
CREASE_SIZE, CREASE_DEPTH = 5, 30.0  # pixels; grey levels


# ---------------------------------------------------------------------------- close-ups

_FRAMES: dict[int, gesture_data.GestureFrames] = {}


def _frames(sensor: int) -> gesture_data.GestureFrames:
    if sensor not in _FRAMES:
        _FRAMES[sensor] = gesture_data.GestureFrames(sensor=sensor)
    return _FRAMES[sensor]


def _training_chunk(args):
    """One chunk of `render_samples`' training set, as close-ups: (label, CloseUp | None)."""
    seed, index, size, sensor = args
    frames = gesture_data.chunk_frames(sensor)  # a scene of its own, as `render_samples` renders it
    try:
        return gesture_data.chunk_close_ups(frames, seed, index, size)
    finally:
        frames.close()


def _scoring_chunk(args):
    """Hands lo..hi of the bench's set, clean and at sensor 0.5, as `gestures_under_faults`
    reads them (the earlier hands are staged to keep the draws, not read)."""
    lo, hi, sensor = args
    frames = _frames(sensor)
    rng = np.random.default_rng(SCORE_SEED)
    out = []
    for k in range(hi):
        frames.stage(rng)
        if k < lo:
            continue
        moment = float(np.random.default_rng([SCORE_SEED, k]).uniform(0.0, PASS_PERIOD_S))
        reads = {}
        for name, levels in (("clean", None), ("sensor", SENSOR_FAULT)):
            faults = ImageFaults(levels, SCORE_SEED * 100_003 + k) if levels else None
            reads[name] = frames.read_close_up(np.random.default_rng([SCORE_SEED, k, 1]), faults, moment,
                                               randomised=False)
        out.append((frames.staged_label, reads))
    return out


def _render(work, jobs: int, fn):
    """Each piece of `work` rendered by `fn`, yielded in order as it is done, in `jobs` processes."""
    if jobs <= 1:
        yield from map(fn, work)
        return
    with mp.get_context("spawn").Pool(jobs) as pool:
        yield from pool.imap(fn, work)


def close_ups(cache: Path, kind: str, n: int, seed: int, sensor: int, jobs: int) -> list:
    """The first `n` training close-ups (`kind` "train") or scoring ones ("score"), each chunk
    of CHUNK rendered once and kept in `cache` (so `double_n` renders only its second half),
    in a folder named by the code that rendered them (`code_digest`: close-ups of other code
    are not read)."""
    folder = cache / f"{kind}_seed{seed}_sensor{sensor}_code{code_digest()}"
    step = gesture_data.CHUNK
    chunks = [(i, min(step, n - i * step)) for i in range((n + step - 1) // step)]
    if kind == "train":
        work = {i: (seed, i, size, sensor) for i, size in chunks}
        fn = _training_chunk
    else:
        work = {i: (i * step, i * step + size, sensor) for i, size in chunks}
        fn = _scoring_chunk
    files = {i: folder / f"{i}_{size}.pkl" for i, size in chunks}
    missing = [i for i, _ in chunks if not files[i].exists()]
    if missing:
        folder.mkdir(parents=True, exist_ok=True)
        for i, data in zip(missing, _render([work[i] for i in missing], jobs, fn)):
            files[i].write_bytes(pickle.dumps(data))  # each chunk kept as it is done
    out = []
    for i, _ in chunks:
        out += pickle.loads(files[i].read_bytes())
    return out


# ---------------------------------------------------------------------------- remedies


def guided_rgb(rgb: np.ndarray, radius: int = GUIDED_RADIUS, eps: float = GUIDED_EPS) -> np.ndarray:
    """Each channel as a local linear function of the luma (the guided filter's a Y + b,
    fitted in (2 radius + 1)^2 windows and averaged)."""
    x = rgb.astype(np.float32)
    luma = rgb_to_ycrcb(x)[..., 0]
    size = (2 * radius + 1,) * 2
    mean_y = cv2.boxFilter(luma, -1, size)
    var_y = cv2.boxFilter(luma * luma, -1, size) - mean_y * mean_y
    out = np.empty_like(x)
    for c in range(3):
        channel = x[:, :, c]
        mean_c = cv2.boxFilter(channel, -1, size)
        a = (cv2.boxFilter(luma * channel, -1, size) - mean_y * mean_c) / (var_y + eps)
        b = mean_c - a * mean_y
        out[:, :, c] = cv2.boxFilter(a, -1, size) * luma + cv2.boxFilter(b, -1, size)
    return np.clip(out + 0.5, 0, 255).astype(np.uint8)


def _guided_segment(skin):
    def segment(rgb, metres_per_pixel, gains=None, region=None):
        return skin.segment(guided_rgb(rgb), metres_per_pixel, gains, region)
    return segment


def _crease_segment(skin):
    """The skin model's raw mask less the dark creases of the luma (a black-hat, a CREASE_SIZE
    disc, deeper than CREASE_DEPTH grey levels), then its own filtering."""
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (CREASE_SIZE, CREASE_SIZE))

    def segment(rgb, metres_per_pixel, gains=None, region=None):
        raw = skin.classify(rgb, gains)
        luma = rgb_to_ycrcb(apply_gains(rgb, gains))[..., 0]
        crease = cv2.morphologyEx(luma, cv2.MORPH_BLACKHAT, kernel) > CREASE_DEPTH
        return skin.filtered(raw & ~crease, metres_per_pixel)
    return segment


def _snap_segment(skin):
    """The skin model's raw mask, its edge band re-decided by luma, then its own filtering."""
    def segment(rgb, metres_per_pixel, gains=None, region=None):
        raw = skin.classify(rgb, gains)
        if raw.any():
            luma = rgb_to_ycrcb(apply_gains(rgb, gains))[..., 0]
            m = raw.astype(np.uint8)
            kernel = np.ones((2 * SNAP_RADIUS + 1,) * 2, np.uint8)
            inner = cv2.erode(m, kernel).astype(np.float32)
            outer = 1.0 - cv2.dilate(m, kernel).astype(np.float32)
            size = (SNAP_WINDOW, SNAP_WINDOW)

            def local(weight):
                count = cv2.boxFilter(weight, -1, size, normalize=False)
                return cv2.boxFilter(luma * weight, -1, size, normalize=False) / np.maximum(count, 1e-6), count

            skin_y, skin_n = local(inner)
            back_y, back_n = local(outer)
            band = (outer == 0) & (inner == 0)
            sure = band & (skin_n > 2) & (back_n > 2) & (np.abs(skin_y - back_y) > SNAP_CONTRAST)
            raw = raw.copy()
            raw[sure] = np.abs(luma[sure] - skin_y[sure]) < np.abs(luma[sure] - back_y[sure])
        return skin.filtered(raw, metres_per_pixel)
    return segment


SEGMENTATIONS = {"guided_mask": _guided_segment, "luma_snap": _snap_segment, "crease_cut": _crease_segment}
"""The remedies that replace the skin model's segmentation: each makes one from the model."""


def _binary_mask_crop(frames, close, segment=None):
    """The close-up's hand as the paper's network reads it (the remedy `binary_mask`): the
    working hand's binary mask, calibrated (`calibration.calibrate`); None where no hand."""
    near = frames.hand_of(close, segment)
    return None if near is None else calibrate(near.mask, frames.window_mpp, towards=near.pose.axis)[0]


def _closing_augment(batch: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
    out = shift_and_turn(batch, generator)
    merge = torch.rand(out.shape[0], generator=generator) < CLOSING_SHARE
    if merge.any():
        grown = nn.functional.max_pool2d(out[merge], 3, 1, 1)
        out[merge] = -nn.functional.max_pool2d(-grown, 3, 1, 1)
    return out


def _with_sensor_copies(items: list, seed: int, level: float | None) -> list:
    """`items` and, after them, each close-up again through `degrade` at `level` (None: a
    level drawn from [0, 1] for each), every draw from (seed, the item's index)."""
    copies = []
    for i, (label, close) in enumerate(items):
        if close is None:
            continue
        rng = np.random.default_rng([seed, i, 2])
        at = float(rng.uniform(0.0, 1.0)) if level is None else level
        copies.append((label, dataclasses.replace(close, rgb=degrade(close.rgb, at, rng))))
    return items + copies


def _crops(frames, items, segment=None, cut=None) -> Dataset:
    """The items' crops (`crop_of`, or `cut(frames, close, segment)`, with `segment`), a hand not
    found counted as missing."""
    crops, labels, missing = [], [], 0
    for label, close in items:
        crop = None if close is None else (cut(frames, close, segment) if cut else frames.crop_of(close, segment))
        if crop is None:
            missing += 1
            continue
        crops.append(crop)
        labels.append(label)
    return Dataset(np.asarray(crops, np.float32).reshape(-1, 50, 50), np.asarray(labels, np.int64), missing)


def with_light_applied(scoring: list, level: float = 0.5) -> list:
    """Each scoring hand's reads with `light_applied` added: its clean close-up under the light
    fault at `level` (the lamp `bench_perception` draws for that hand), balanced with the clean
    gains divided by the lamp's."""
    out = []
    for k, (label, reads) in enumerate(scoring):
        clean = reads["clean"]
        lit = None
        if clean is not None:
            lamp = ImageFaults({"light": level}, SCORE_SEED * 100_003 + k).lamp  # the bench's draw for hand k
            lit = dataclasses.replace(clean, rgb=apply_gains(clean.rgb, lamp), gains=np.asarray(clean.gains) / lamp)
        out.append((label, {**reads, "light_applied": lit}))
    return out


def _accuracy(model, frames, scoring, condition: str, segment=None, cut=None) -> dict:
    data = _crops(frames, [(label, reads[condition]) for label, reads in scoring], segment, cut)
    right = int((predict(model, data.crops)[0] == data.labels).sum()) if len(data.labels) else 0
    n = len(data.labels) + data.missing
    return {"accuracy": round(right / n, 4), "missing": data.missing, "n": n}


def sensor_parts(level: float = SENSOR_FAULT["sensor"]) -> dict:
    """Each part of `faults.degrade` at `level` alone, as a function of (rgb, rng)."""
    quality = jpeg_quality(level)
    return {"blur": lambda rgb, rng: blur(rgb, level),
            "noise": lambda rgb, rng: read_noise(rgb, level, rng),
            "blur_noise": lambda rgb, rng: read_noise(blur(rgb, level), level, rng),
            "jpeg": lambda rgb, rng: jpeg(rgb, quality),
            "jpeg_444": lambda rgb, rng: jpeg(rgb, quality, full_chroma=True),
            "all": lambda rgb, rng: degrade(rgb, level, rng)}


def score_parts(cache: Path, score_n: int, names: list[str] | None = None) -> dict:
    """The committed modified CNN on the bench's clean close-ups with each part of the sensor
    fault applied (`sensor_parts`, or those of them in `names`; the noise drawn from
    (SCORE_SEED, the hand, 3)), beside the clean and the bench's own sensor-0.5 reading."""
    frames = _frames(gesture_data.SENSOR)
    model = load_models()[0]["modified"]
    scoring = close_ups(cache, "score", score_n, SCORE_SEED, gesture_data.SENSOR, 1)
    out = {c: _accuracy(model, frames, scoring, c) for c in ("clean", "sensor")}
    for name, part in sensor_parts().items():
        if names is not None and name not in names:
            continue
        applied = []
        for k, (label, reads) in enumerate(scoring):
            clean = reads["clean"]
            rgb = None if clean is None else part(clean.rgb, np.random.default_rng([SCORE_SEED, k, 3]))
            applied.append((label, {"part": None if clean is None else dataclasses.replace(clean, rgb=rgb)}))
        out[name] = _accuracy(model, frames, applied, "part")
    return out


def parts_of(remedy: str) -> list[str]:
    """The remedies a name joins with `+` (`binary_mask+double_n`: both at once)."""
    return remedy.split("+")


def _sensor_of(remedy: str) -> int:
    """The close-up sensor's side in pixels a remedy is trained and scored at."""
    return 768 if "sensor_768" in parts_of(remedy) else gesture_data.SENSOR


def _hands_of(remedy: str, n: int) -> int:
    """The training hands a remedy is trained on, for `--n` n."""
    return 2 * n if "double_n" in parts_of(remedy) else n


def run_remedy(job) -> tuple[str, dict]:
    name, args = job
    parts = parts_of(name)
    sensor, n = _sensor_of(name), _hands_of(name, args.n)
    frames = _frames(sensor)
    segments = [SEGMENTATIONS[p] for p in parts if p in SEGMENTATIONS]
    segment = segments[0](frames.skin) if segments else None
    cut = _binary_mask_crop if "binary_mask" in parts else None
    started = time.time()
    items = close_ups(args.cache, "train", n, args.seed, sensor, 1)
    if "sensor_copies" in parts or "sensor_matched" in parts:
        items = _with_sensor_copies(items, args.seed, None if "sensor_copies" in parts else SENSOR_FAULT["sensor"])
    training = _crops(frames, items, segment, cut)
    scoring = with_light_applied(close_ups(args.cache, "score", args.score_n, SCORE_SEED, sensor, 1))
    train_seed = args.seed if args.train_seed is None else args.train_seed
    model = train(training, True, seed=train_seed, augment=_closing_augment if "closing" in parts else shift_and_turn,
                  build=(lambda: GestureCNN(True, c4_maps=32, h8_units=128)) if "capacity" in parts else None)
    return name, {"sensor_px": sensor, "training_crops": len(training.labels), "training_missing": training.missing,
                  **{c: _accuracy(model, frames, scoring, c, segment, cut) for c in ("clean", "sensor", "light_applied")},
                  "seconds": round(time.time() - started, 1)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=18000, help="training hands (as `gestures train --n`)")
    parser.add_argument("--seed", type=int, default=1000, help="training seed (as `gestures train --seed`)")
    parser.add_argument("--train-seed", type=int, default=None,
                        help="the network's own seed (its initial weights and batches; default: --seed), on the "
                             "same close-ups: what two trainings of one recipe differ by")
    parser.add_argument("--score-n", type=int, default=1000, help="the bench's hands to score on")
    parser.add_argument("--remedies", default=",".join(REMEDIES), help="comma-separated, of: " + ", ".join(REMEDIES)
                        + "; join two with + to apply both")
    parser.add_argument("--jobs", type=int, default=2, help="processes for rendering and for training")
    parser.add_argument("--cache", type=Path, default=Path("/tmp/gesture_remedies"),
                        help="where the rendered close-ups are kept between runs")
    parser.add_argument("--parts", nargs="?", const="all", default=None, metavar="PART,...",
                        help="also score the committed weights under each part of the sensor fault alone "
                             "(or only these, of: " + ", ".join(sensor_parts()) + ")")
    args = parser.parse_args()
    remedies = [r.strip() for r in args.remedies.split(",") if r.strip()]
    unknown = [p for r in remedies for p in parts_of(r) if p not in REMEDIES]
    clash = [r for r in remedies if len(set(parts_of(r)) & set(SEGMENTATIONS)) > 1
             or {"sensor_copies", "sensor_matched"} <= set(parts_of(r))]
    if clash:
        parser.error(f"--remedies: {', '.join(clash)} join two remedies that each replace the same step")
    if unknown:
        parser.error(f"--remedies: unknown {', '.join(unknown)} (known: {', '.join(REMEDIES)})")
    part_names = None if args.parts in (None, "all") else [p.strip() for p in args.parts.split(",") if p.strip()]
    known = list(sensor_parts())
    unknown = [p for p in part_names or [] if p not in known]
    if unknown:
        parser.error(f"--parts: unknown {', '.join(unknown)} (known: {', '.join(known)})")
    started = time.time()
    for sensor in sorted({_sensor_of(r) for r in remedies}):
        for n in sorted({_hands_of(r, args.n) for r in remedies if _sensor_of(r) == sensor}):
            close_ups(args.cache, "train", n, args.seed, sensor, args.jobs)
        close_ups(args.cache, "score", args.score_n, SCORE_SEED, sensor, args.jobs)
    rendered = time.time() - started
    torch.set_num_threads(1)
    work = [(r, args) for r in remedies]
    if args.jobs <= 1:
        results = dict(map(run_remedy, work))
    else:
        with mp.get_context("spawn").Pool(args.jobs) as pool:
            results = dict(pool.imap_unordered(run_remedy, work))
    parts = score_parts(args.cache, args.score_n, part_names) if args.parts else None
    print(json.dumps({"n": args.n, "seed": args.seed,
                      "train_seed": args.seed if args.train_seed is None else args.train_seed,
                      "score_n": args.score_n, "score_seed": SCORE_SEED,
                      "fault": SENSOR_FAULT, "render_seconds": round(rendered, 1),
                      "seconds": round(time.time() - started, 1),
                      "remedies": {r: results[r] for r in remedies},
                      **({"parts": parts} if parts else {})}, indent=1))


if __name__ == "__main__":
    main()
