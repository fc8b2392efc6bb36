"""Training chunks rendered afresh, as `testbed gestures train` renders them, against the
close-ups `tools/gesture_remedies.py --cache` kept: the same labels, the same crops?

    python tools/training_chunks_against_cache.py CACHE [--seed 1000] [--sensor 512] CHUNK [CHUNK ...]

Each chunk is rendered by `gesture_data._chunk` (in a scene of its own, `chunk_frames`), and
its crops are compared with `GestureFrames.crop_of` of the kept close-ups
(CACHE/train_seedSEED_sensorSENSOR_codeDIGEST/INDEX_SIZE.pkl, DIGEST the code that rendered
them: `--code`, by default this checkout's). Prints one JSON object: for each chunk,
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

from testbed.batch.code_digest import code_digest  # noqa: E402
from testbed.training import gesture_data  # noqa: E402


def same_crop(a: np.ndarray | None, b: np.ndarray | None) -> bool:
    return (a is None and b is None) or (a is not None and b is not None and np.array_equal(a, b))


_FRAMES: dict[int, gesture_data.GestureFrames] = {}


def _crop_frames(sensor: int) -> gesture_data.GestureFrames:
    """A scene to cut the kept close-ups' crops with (cutting renders nothing)."""
    if sensor not in _FRAMES:
        _FRAMES[sensor] = gesture_data.chunk_frames(sensor)
    return _FRAMES[sensor]


def compare(cache: Path, seed: int, sensor: int, chunks: list[int], code: str) -> dict:
    folder = cache / f"train_seed{seed}_sensor{sensor}_code{code}"
    out = {}
    for index in chunks:
        kept = sorted(folder.glob(f"{index}_*.pkl"))
        if not kept:
            raise SystemExit(f"{folder}: no kept chunk {index} ({index}_SIZE.pkl)")
        cached = pickle.loads(kept[0].read_bytes())
        fresh = gesture_data._chunk((seed, index, len(cached), sensor))
        frames = _crop_frames(sensor)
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
    parser.add_argument("--code", default=code_digest(), help="the code digest the kept close-ups were rendered by")
    args = parser.parse_args()
    print(json.dumps({"seed": args.seed, "sensor": args.sensor, "code": args.code,
                      "chunks": compare(args.cache, args.seed, args.sensor, args.chunks, args.code)}, indent=1))


if __name__ == "__main__":
    main()
