"""Training chunks rendered afresh, as `testbed gestures train` renders them, against the
close-ups `tools/gesture_remedies.py --cache` kept: the same labels, the same crops?

    python tools/training_chunks_against_cache.py CACHE [--seed 1000] [--sensor 512] CHUNK [CHUNK ...]

Each chunk is rendered by `gesture_data._chunk` in this one process, one after another in the
order given (so `7 3` also asks whether a chunk comes out the same after another one), and its
crops are compared with `GestureFrames.crop_of` of the kept close-ups
(CACHE/train_seedSEED_sensorSENSOR/INDEX_SIZE.pkl). Prints one JSON object: for each chunk,
how many of its hands have the same label and the same crop, byte for byte.
"""

from __future__ import annotations

import argparse
import json
import pickle
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from testbed.training import gesture_data  # noqa: E402


def same_crop(a: np.ndarray | None, b: np.ndarray | None) -> bool:
    return (a is None and b is None) or (a is not None and b is not None and np.array_equal(a, b))


def compare(cache: Path, seed: int, sensor: int, chunks: list[int]) -> dict:
    folder = cache / f"train_seed{seed}_sensor{sensor}"
    out = {}
    for index in chunks:
        kept = sorted(folder.glob(f"{index}_*.pkl"))
        if not kept:
            raise SystemExit(f"{folder}: no kept chunk {index} ({index}_SIZE.pkl)")
        cached = pickle.loads(kept[0].read_bytes())
        fresh = gesture_data._chunk((seed, index, len(cached), sensor))
        frames = gesture_data._worker_frames(sensor)  # the one `_chunk` rendered with
        out[str(index)] = {
            "hands": len(cached),
            "same_label": sum(s.label == label for s, (label, _) in zip(fresh, cached)),
            "same_crop": sum(same_crop(s.crop, None if close is None else frames.crop_of(close))
                             for s, (_, close) in zip(fresh, cached)),
        }
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cache", type=Path, help="gesture_remedies.py's --cache")
    parser.add_argument("chunks", type=int, nargs="+", help="chunk indices, rendered in this order")
    parser.add_argument("--seed", type=int, default=1000, help="training seed (as `gestures train --seed`)")
    parser.add_argument("--sensor", type=int, default=gesture_data.SENSOR, help="close-up sensor side, pixels")
    args = parser.parse_args()
    print(json.dumps({"seed": args.seed, "sensor": args.sensor,
                      "chunks": compare(args.cache, args.seed, args.sensor, args.chunks)}, indent=1))


if __name__ == "__main__":
    main()
