"""Training hands are rendered chunk by chunk, each chunk in a scene of its own
(`gesture_data.chunk_frames`), so `gestures train` gives the same crops, and so the same
network, whichever worker renders which chunk after what."""

from __future__ import annotations

import numpy as np

from testbed.training import gesture_data
from testbed.training.gesture_data import SENSOR, GestureFrames

# The hand whose close-up PyBullet's renderer draws otherwise after one overview more
# (tools/render_history.py): seed 1000, chunk 160, hand 34.
SEED, CHUNK, HAND = 1000, 160, 34


def _process_skin():
    """The skin model `chunk_frames` shares in this process (its scene closed again)."""
    frames = gesture_data.chunk_frames(SENSOR)
    try:
        return frames.skin
    finally:
        frames.close()


def _close_ups(frames: GestureFrames, seed: int, chunk: int, size: int) -> list:
    return [None if close is None else close.rgb
            for _, close in gesture_data.chunk_close_ups(frames, seed, chunk, size)]


def test_a_scene_can_draw_a_hand_otherwise_after_drawing_more():
    """Why each chunk has a scene of its own: the same hands, drawn by two fresh scenes, one of
    which drew one overview first, differ at hand 34 (one pixel by one grey level) and nowhere
    else. If this ever fails, PyBullet no longer keeps that state, and the note in
    `chunk_frames` is out of date."""
    skin = _process_skin()
    drawn = []
    for overview_first in (False, True):
        frames = GestureFrames(sensor=SENSOR, skin=skin)
        try:
            if overview_first:
                frames.world.render()
            drawn.append(_close_ups(frames, SEED, CHUNK, HAND + 1))
        finally:
            frames.close()
    differing = [j for j, (a, b) in enumerate(zip(*drawn)) if not np.array_equal(a, b)]
    assert differing == [HAND]
    a, b = drawn[0][HAND], drawn[1][HAND]
    assert int(np.abs(a.astype(int) - b.astype(int)).max()) == 1


def test_each_chunk_is_drawn_in_a_scene_of_its_own_and_closed(monkeypatch):
    """`_chunk` builds a scene for its chunk and closes it, and a chunk's samples are the same
    drawn first or after another chunk: they depend on (seed, chunk) alone. The skin model is
    fitted once in a process and shared."""
    built, closed = [], []
    build, close = GestureFrames.__init__, GestureFrames.close

    def counting_init(self, *args, **kwargs):
        build(self, *args, **kwargs)
        built.append(self)

    def counting_close(self):
        closed.append(self)
        close(self)

    skin = _process_skin()  # fitted (or already) before counting
    monkeypatch.setattr(GestureFrames, "__init__", counting_init)
    monkeypatch.setattr(GestureFrames, "close", counting_close)
    first = gesture_data._chunk((SEED, 3, 3, SENSOR))
    gesture_data._chunk((SEED, 4, 3, SENSOR))
    again = gesture_data._chunk((SEED, 3, 3, SENSOR))
    assert len(built) == 3 and built == closed  # a scene each, each closed
    assert all(f.skin is skin for f in built)
    assert [s.label for s in first] == [s.label for s in again]
    assert all((a.crop is None and b.crop is None) or np.array_equal(a.crop, b.crop) for a, b in zip(first, again))


def test_render_samples_is_the_same_set_on_one_worker_or_two():
    one = gesture_data.render_samples(6, 11, workers=1)
    two = gesture_data.render_samples(6, 11, workers=2)
    assert [s.label for s in one] == [s.label for s in two]
    assert all((a.crop is None and b.crop is None) or np.array_equal(a.crop, b.crop) for a, b in zip(one, two))
