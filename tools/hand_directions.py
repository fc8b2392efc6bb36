"""Which way the overhead frame read each of the gesture bench's hands: the figures behind
`perception/hands.py`'s AWAY_FROM_HUMAN. Reads the scoring close-ups that
`tools/gesture_remedies.py` keeps in its `--cache` (the bench's hands, clean and at sensor 0.5;
each `CloseUp.axis` is the overhead frame's forearm-to-fingers direction, image y down) and
prints one JSON object: the reads pointing down the image (towards the human, which no hand the
bench stages does), and the hands read at sensor 0.5 the other way from their clean read.
Given a second cache (`--against`, the same hands rendered by other code), also the reads the
two disagree on.

    python tools/gesture_remedies.py --cache OLD --remedies '' --parts jpeg   # from a worktree of 7b433ab
    python tools/gesture_remedies.py --cache NEW --remedies '' --parts jpeg   # here
    python tools/hand_directions.py NEW [--against OLD] [--score-n 1000]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from gesture_remedies import SCORE_SEED, close_ups  # noqa: E402
from testbed.training import gesture_data  # noqa: E402

CONDITIONS = ("clean", "sensor")
DOWN = 0.3  # an axis whose y is above this points down the image, towards the human


def directions(cache: Path, score_n: int) -> list[dict]:
    """Each hand's overhead axis per condition (None: no hand found)."""
    hands = close_ups(cache, "score", score_n, SCORE_SEED, gesture_data.SENSOR, 1)
    return [{c: None if reads[c] is None else np.asarray(reads[c].axis, float) for c in CONDITIONS}
            for _, reads in hands]


def summary(reads: list[dict]) -> dict:
    down = {c: sum(1 for r in reads if r[c] is not None and r[c][1] > DOWN) for c in CONDITIONS}
    turned = sum(1 for r in reads if r["clean"] is not None and r["sensor"] is not None
                 and r["clean"] @ r["sensor"] < 0)
    return {"hands": len(reads), "pointing_down": down, "sensor_turned_from_clean": turned}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cache", type=Path, help="a gesture_remedies.py --cache folder")
    parser.add_argument("--against", type=Path, default=None, help="the same hands, rendered by other code")
    parser.add_argument("--score-n", type=int, default=1000)
    args = parser.parse_args()
    reads = directions(args.cache, args.score_n)
    out = {"cache": summary(reads)}
    if args.against is not None:
        other = directions(args.against, args.score_n)
        out["against"] = summary(other)
        out["reads_turned_between_them"] = sum(
            1 for a, b in zip(reads, other) for c in CONDITIONS
            if a[c] is not None and b[c] is not None and a[c] @ b[c] < 0)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
