"""The skin model: a YCbCr GMM fit on one light, masks that match the segmentation buffer under
brighter, dimmer and tinted light, and a lookup table equal to the mixture it was baked from."""

from __future__ import annotations

import numpy as np
import pytest

from testbed.errors import BadInput
from testbed.perception.images import to_crcb
from testbed.perception.skin import SkinModel, iou, skin_samples
from testbed.sim.camera import Light

LIGHTS = {
    "as fitted": Light(),
    "brighter": Light(ambient=0.7, diffuse=0.6),
    "dimmer": Light(ambient=0.35, diffuse=0.3),
    "warm tint": Light(tint=(1.0, 0.8, 0.6)),
    "cool tint": Light(tint=(0.8, 0.9, 1.0)),
}


@pytest.fixture(scope="module")
def scene():
    from testbed.sim.world import World

    with World.build("tabletop", seed=0) as world:
        world.perform("grasp cup")
        frames = [world.render()]
        world.perform("place cup")
        frames.append(world.render())
        hands = lambda f: np.isin(f.segmentation, [f.body_ids["hand_right"], f.body_ids["hand_left"]])
        model = SkinModel.fit(np.concatenate([skin_samples(f.rgb, hands(f)) for f in frames]))
        world.perform("grasp pot")  # a pose the model was not fitted on
        yield world, model, hands


@pytest.mark.parametrize("light", sorted(LIGHTS))
def test_skin_mask_matches_the_hands_under_lighting_change(scene, light):
    world, model, hands = scene
    world.camera.light = LIGHTS[light]
    frame = world.render()
    mpp = world.camera.parameters()["metres_per_pixel_at_table"]
    mask = model.segment(frame.rgb, mpp)
    truth = hands(frame)
    assert iou(mask.raw, truth) > 0.95, light
    assert iou(mask.mask, truth) > 0.9, light
    world.camera.light = Light()


def test_lookup_table_is_the_mixture_and_uses_float64(scene):
    _, model, _ = scene
    from sklearn.mixture import GaussianMixture

    rng = np.random.default_rng(0)
    points = rng.integers(0, 256, size=(500, 2))
    gmm = GaussianMixture(len(model.weights), covariance_type="full")
    gmm.weights_, gmm.means_, gmm.covariances_ = model.weights, model.means, model.covariances
    gmm.precisions_cholesky_ = np.linalg.cholesky(np.linalg.inv(model.covariances))
    ours = model.log_density(points)
    np.testing.assert_allclose(ours, gmm.score_samples(points.astype(np.float64)), rtol=1e-9, atol=1e-9)
    # the trap: scikit-learn on uint8 input wraps around and gives other densities
    assert not np.allclose(gmm.score_samples(points.astype(np.uint8) * np.uint8(2)),
                           gmm.score_samples((points * 2).astype(np.float64)))
    assert np.array_equal(model.lut[points[:, 0], points[:, 1]], ours >= model.threshold)


def test_noise_and_non_hand_blobs_are_filtered(scene):
    world, model, _ = scene
    frame = world.render()
    noisy = frame.rgb.copy()
    rng = np.random.default_rng(1)
    speckle = rng.random(noisy.shape[:2]) < 0.002
    noisy[speckle] = (215, 160, 125)  # isolated skin-coloured pixels
    mpp = world.camera.parameters()["metres_per_pixel_at_table"]
    mask = model.segment(noisy, mpp)
    import cv2

    near_hands = cv2.dilate(model.segment(frame.rgb, mpp).mask.astype(np.uint8), np.ones((7, 7), np.uint8)).astype(bool)
    assert speckle[~near_hands].sum() > 50  # there was noise to remove
    assert not (mask.mask & speckle & ~near_hands).any()
    assert 1 <= len(mask.components) <= 2


def test_shading_normalised_chroma_is_the_same_lit_or_in_shade():
    skin = np.array([[[220, 165, 130], [110, 82, 65]]], dtype=np.uint8)  # one colour, twice as bright
    a, b = to_crcb(skin)[0]
    assert np.abs(a.astype(int) - b.astype(int)).max() <= 2


def test_bad_images_are_clear_errors(scene):
    _, model, _ = scene
    with pytest.raises(BadInput, match="H x W x 3"):
        model.classify(np.zeros((32, 32), np.uint8))
    with pytest.raises(BadInput, match="uint8"):
        model.classify(np.zeros((32, 32, 3), np.float32))
    with pytest.raises(BadInput, match="at least 16"):
        model.classify(np.zeros((4, 4, 3), np.uint8))


def test_save_and_load(tmp_path, scene):
    _, model, _ = scene
    model.save(tmp_path / "skin.npz")
    again = SkinModel.load(tmp_path / "skin.npz")
    assert np.array_equal(again.lut, model.lut)
    (tmp_path / "bad.npz").write_bytes(b"not a model")
    with pytest.raises(BadInput, match="bad.npz"):
        SkinModel.load(tmp_path / "bad.npz")
