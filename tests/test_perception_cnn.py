"""The gesture CNNs (IRL paper, section 3.1): the modified network's eight fixed C2 masks are the
ones the paper names and stay fixed in training; the 108-vector; the committed weights."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from testbed.perception import gesture_cnn
from testbed.perception.gesture_cnn import FIXED_MASKS, GESTURES, GestureCNN, predict
from testbed.perception.weights_store import META, WEIGHTS, load_models


def test_c2_holds_the_eight_masks_the_paper_names():
    assert list(FIXED_MASKS) == ["sharpen", "edge", "horizontal edge", "vertical edge", "horizontal gradient",
                                 "vertical gradient", "horizontal Sobel", "vertical Sobel"]
    masks = {k: np.array(v) for k, v in FIXED_MASKS.items()}
    assert masks["sharpen"].sum() == 1 and masks["edge"].sum() == 0
    assert np.array_equal(masks["vertical Sobel"], masks["horizontal Sobel"].T)
    assert np.array_equal(masks["vertical edge"], masks["horizontal edge"].T)
    model = GestureCNN(fixed_c2=True)
    assert torch.equal(model.c2_filters()[:, 0], torch.tensor(np.array(list(masks.values())), dtype=torch.float32))
    assert "c2_weight" not in dict(model.named_parameters())


def test_layer_sizes_give_the_108_vector():
    for fixed in (True, False):
        model = GestureCNN(fixed_c2=fixed)
        assert model.features(torch.zeros(2, 1, 50, 50)).shape == (2, 108)
        assert model(torch.zeros(2, 1, 50, 50)).shape == (2, len(GESTURES))


def test_fixed_masks_stay_fixed_and_learned_ones_learn():
    torch.manual_seed(0)
    x, y = torch.rand(16, 1, 50, 50), torch.randint(0, len(GESTURES), (16,))
    for fixed in (True, False):
        model = GestureCNN(fixed_c2=fixed)
        before = model.c2_filters().detach().clone()
        optimiser = torch.optim.SGD(model.parameters(), lr=0.5)
        for _ in range(3):
            optimiser.zero_grad()
            torch.nn.functional.cross_entropy(model(x), y).backward()
            optimiser.step()
        changed = not torch.equal(before, model.c2_filters())
        assert changed is (not fixed)


def test_committed_weights_give_the_committed_accuracy_on_the_fixed_set():
    models, skin, meta = load_models(WEIGHTS)
    check = np.load(WEIGHTS / "check_set.npz")
    recorded = json.loads((WEIGHTS / META).read_text())["check_set_accuracy"]
    for name in ("modified", "traditional"):
        predicted, confidence = predict(models[name], check["crops"])
        accuracy = float(np.mean(predicted == check["labels"]))
        assert accuracy == pytest.approx(recorded[name], abs=1e-9), name
        assert accuracy > 0.9 and confidence.min() > 0.0
    assert meta["command"].startswith("testbed gestures train")


def test_bad_weights_and_crops_are_clear_errors(tmp_path):
    from testbed.errors import BadInput

    (tmp_path / "w.pt").write_bytes(b"not torch")
    with pytest.raises(BadInput, match="w.pt"):
        gesture_cnn.load(tmp_path / "w.pt")
    with pytest.raises(BadInput, match="50 x 50"):
        gesture_cnn.to_batch(np.zeros((3, 40, 40)))


def test_the_committed_modified_cnn_reads_hands_under_light_and_a_poor_sensor():
    """Issue 23: the modified CNN holds at the moderate level (0.5) of the light and sensor
    faults. 60 rendered hands (gesture seed 7, as `tools/bench/bench_perception.py` draws them,
    seen by the clean camera, then each fault's lamp or noise, blur and JPEG drawn per hand):
    the committed weights read at least 58 of them under each (60 and 60; those of `840062b`,
    18,000 training hands, 60 and 59). The network that read the binary mask (6,000 hands,
    `dc20292`) read 57 under light and 56 under sensor here, the one from before the randomised
    camera (`00e139d^`) 95 % and 87 %; the full figure, over 5,000 hands, is the bench's."""
    from testbed.perception.faults import MODERATE, ImageFaults
    from testbed.training.gesture_data import GestureFrames

    torch.set_num_threads(1)
    models, skin, _ = load_models(WEIGHTS)
    frames, seed, n = GestureFrames(skin=skin), 7, 60
    rng, right = np.random.default_rng(seed), {"light": 0, "sensor": 0}
    try:
        for k in range(n):
            frames.stage(rng)
            for fault in right:
                sample = frames.read(np.random.default_rng([seed, k, 1]), ImageFaults({fault: MODERATE}, seed * 100_003 + k),
                                     0.0, randomised=False)
                if sample.crop is not None:
                    right[fault] += int(predict(models["modified"], np.asarray(sample.crop, np.float32)[None])[0][0]
                                        == sample.label)
    finally:
        frames.close()
    assert min(right.values()) >= 58, right


def test_a_network_of_another_shape_and_an_augmentation_of_its_own_train():
    """`train(build=..., augment=...)` (what tools/gesture_remedies.py tries): the network built
    is the one trained (its C4 and H8 as asked, S7 still the 108-vector), and the augmentation
    given is the one each batch goes through: one that blanks every crop leaves the network
    nothing to tell the gestures apart by, so it answers one gesture for every crop."""
    from testbed.training.gesture_training import Dataset, train

    rng = np.random.default_rng(0)
    labels = np.arange(40) % len(GESTURES)
    crops = np.zeros((40, 50, 50), np.float32)
    for i, label in enumerate(labels):  # each gesture a bar in its own column: easy to learn
        crops[i, 5:45, 4 + 9 * label:10 + 9 * label] = 1.0
    crops += rng.uniform(0, 0.05, crops.shape).astype(np.float32)
    data = Dataset(crops, labels, 0)
    wide = train(data, True, seed=3, epochs=60, build=lambda: GestureCNN(True, c4_maps=24, h8_units=32))
    assert wide.c4.out_channels == 24 and wide.h8.out_features == 32
    assert wide.features(torch.zeros(1, 1, 50, 50)).shape == (1, 108)
    assert np.mean(predict(wide, crops)[0] == labels) == 1.0
    blind = train(data, True, seed=3, epochs=15, augment=lambda batch, generator: torch.zeros_like(batch))
    assert len(set(predict(blind, crops)[0].tolist())) == 1


def test_a_sample_is_its_close_up_cut_to_a_crop_and_a_segment_can_be_swapped():
    """`GestureFrames.read` is `read_close_up` then `crop_of`, draw for draw (so a remedy tried
    on kept close-ups reads them as training and the bench did), and the pipeline's reader
    cuts the same crop: the hand's luma inside its mask (`calibrate_hand`), shaded within
    the calibrated binary mask and nothing off it. `crop_of(close, segment)` cuts with the
    segmentation given: one that finds no skin gives no crop."""
    from testbed.perception.calibration import calibrate
    from testbed.perception.pipeline import GestureReader
    from testbed.perception.skin import SkinModel
    from testbed.training.gesture_data import GestureFrames

    reader = GestureReader.from_weights()
    frames = GestureFrames(skin=reader.skin)
    try:
        frames.stage(np.random.default_rng(5))
        sample = frames.read(np.random.default_rng(6))
        close = frames.read_close_up(np.random.default_rng(6))
        assert frames.staged_label == sample.label
        assert sample.crop is not None and np.array_equal(frames.crop_of(close), sample.crop)
        reading = reader.read_close_up(close.rgb, frames.window_mpp, close.gains, close.axis)
        assert reading is not None and np.array_equal(reading.crop, sample.crop)
        near = frames.hand_of(close)
        binary, _ = calibrate(near.mask, frames.window_mpp, towards=near.pose.axis)
        assert np.all(sample.crop <= binary + 1e-6)  # nothing off the hand
        inside = sample.crop[binary > 0.99]
        assert inside.size > 300 and np.ptp(inside) > 0.3  # the hand's shading, not the bare mask

        def nothing(rgb, metres_per_pixel, gains=None, region=None):
            return SkinModel.filtered(np.zeros(rgb.shape[:2], bool), metres_per_pixel)

        assert frames.crop_of(close, nothing) is None
    finally:
        frames.close()


def test_a_rendered_hand_is_followed_past_the_occluding_hand_as_in_the_loop():
    """The bench's hand 114 (seed 7) at occlusion 1: the second hand, in view at that moment,
    hides the working hand from a fresh search (no hand found), while the hand followed from
    the clean overview (`hand_centre`, as the loop follows the last frame's) is found and gives
    the clean crop: the same hand's pixels, its luma within a hundredth (the occluder moves the
    overview's white balance, which the close-up reuses, by half a percent)."""
    from testbed.perception.faults import ImageFaults, occluder
    from testbed.training.gesture_data import GestureFrames

    seed, k, moment = 7, 114, 2.5909  # bench_perception.GESTURE_SEED, the hand, its pass's moment
    frames = GestureFrames()
    try:
        rng = np.random.default_rng(seed)
        for _ in range(k + 1):
            frames.stage(rng)
        assert occluder(moment, 1.0, seed * 100_003 + k)[0] == "hand"
        clean = frames.read(None, None, moment, randomised=False)
        follow = frames.hand_centre()
        assert clean.crop is not None and follow is not None

        def under_occlusion(follow):
            return frames.read(None, ImageFaults({"occlusion": 1.0}, seed * 100_003 + k), moment,
                               randomised=False, follow=follow)

        assert under_occlusion(None).crop is None
        followed = under_occlusion(follow)
        assert followed.crop is not None and np.array_equal(followed.crop > 0, clean.crop > 0)
        assert np.abs(followed.crop - clean.crop).max() < 0.01
    finally:
        frames.close()
