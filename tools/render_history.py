"""Does a training close-up depend on what its renderer drew before? A chunk of
`gestures train`'s hands rendered twice, each time by a fresh `GestureFrames` in its own
process: once straight after it is built, once after it has drawn one overview first.

    python tools/render_history.py [--seed 1000] [--chunk 160] [--sensor 512]

Prints one JSON object: the hands whose close-up differs between the two (index in the chunk,
pixels that differ, the largest difference in grey levels). An empty list: the chunk does not
depend on that history. Found at seed 1000, chunk 160: hand 34, one pixel by one grey level
(README, "The committed network, and why `gestures train` once gave another"). Each scene fits
its own skin model first, so both have drawn the same frames before the overview.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from testbed.training import gesture_data  # noqa: E402


def close_ups(job: tuple[int, int, int, bool]) -> list[np.ndarray | None]:
    """The chunk's close-ups, drawn as `gesture_data._chunk` draws them, by a fresh scene;
    `overview_first`: the scene draws one overview before the first hand."""
    seed, chunk, sensor, overview_first = job
    frames = gesture_data.GestureFrames(sensor=sensor)
    try:
        if overview_first:
            frames.world.render()
        return [None if close is None else close.rgb
                for _, close in gesture_data.chunk_close_ups(frames, seed, chunk, gesture_data.CHUNK)]
    finally:
        frames.close()


def differing(a: list, b: list) -> list[dict]:
    out = []
    for j, (x, y) in enumerate(zip(a, b)):
        if x is None or y is None:
            if (x is None) != (y is None):
                out.append({"hand": j, "found_in_one_only": True})
            continue
        if x.shape != y.shape:
            out.append({"hand": j, "shapes": [list(x.shape), list(y.shape)]})
            continue
        d = np.abs(x.astype(int) - y.astype(int))
        if d.any():
            out.append({"hand": j, "pixels": int((d > 0).any(axis=-1).sum()), "max_grey_levels": int(d.max())})
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=1000, help="training seed (as `gestures train --seed`)")
    parser.add_argument("--chunk", type=int, default=160, help="chunk index (CHUNK hands each)")
    parser.add_argument("--sensor", type=int, default=gesture_data.SENSOR, help="close-up sensor side, pixels")
    args = parser.parse_args()
    jobs = [(args.seed, args.chunk, args.sensor, first) for first in (False, True)]
    with mp.get_context("spawn").Pool(2) as pool:  # each in a fresh process
        straight, after_overview = pool.map(close_ups, jobs, chunksize=1)
    print(json.dumps({"seed": args.seed, "chunk": args.chunk, "sensor": args.sensor, "hands": gesture_data.CHUNK,
                      "differing": differing(straight, after_overview)}, indent=1))


if __name__ == "__main__":
    main()
