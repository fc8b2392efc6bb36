"""The skin model: a Gaussian mixture of skin chroma in YCbCr, and the skin mask it gives.

IRL paper, section 3.1: "we adopt a GMM and the YCbCr color space as the skin model ... the
images are binarized into skin and non-skin areas ... filtered to remove unexpected noises".

- Colour constancy first (`images.grey_world`), then only the chroma (Cr, Cb): brightness
  lives in Y, so a brighter or dimmer light moves skin little; a tint is mostly undone by the
  grey world.
- The GMM is fit with scikit-learn on float64 chroma (its `score_samples` is wrong on uint8
  input, which wraps around), then baked into a 256 x 256 lookup table over (Cr, Cb): per
  pixel that is a table read instead of a mixture evaluation (about 1.6 ms against 80 ms on
  a 640 x 480 frame). The threshold on the log-likelihood keeps `recall` of the training skin.
- Filtering: morphological opening then closing, and only components of a hand's size.

Two things keep the mask when the camera is worse than the one it was fit on (measured in
tools/bench/bench_perception.py's `faults`):
- The light followed through clipping. A brighter lamp clips a channel before the grey world
  can undo it: skin's red saturates under a warm, bright lamp and the balanced pixel is paler
  than any skin the model saw. In balanced values the sensor's clip sits at 255 x gain (the
  frame's own grey-world gain for that channel), so the skin a frame can show is each skin
  colour with its channels capped there; `sure(gains)` adds the chroma those capped colours
  have to the table (nothing changes at a gain of 1 or more: no channel brighter than the fit).
- Hysteresis. Noise, blur and above all JPEG's coarse chroma smear a finger's chroma towards
  the table's: pixels up to WEAK_MARGIN nats below the threshold are skin where they join sure
  skin (an isolated near-miss is still not), as Canny joins weak edges to strong ones.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np
from scipy.special import logsumexp

from testbed.errors import BadInput, Problem
from testbed.perception.images import (
    apply_gains,
    check_rgb,
    grey_world,
    grey_world_gains,
    to_crcb,
    ycrcb_to_rgb,
)

#: Components whose area is outside this range (square metres at the table) are not hands:
#: a palm is about 75 cm^2, a hand and forearm about 320 cm^2, two crossing arms twice that.
HAND_AREA_M2 = (0.006, 0.15)
#: How far (in nats of log-density) below the recall quantile the threshold sits.
MARGIN = 1.0
#: Floor on each component's variances (chroma levels squared): rendered skin is far more
#: uniform than real skin, and without a floor the mixture fits the renderer, not skin.
VARIANCE_FLOOR = 25.0
#: How far (nats) below the threshold a pixel joined to sure skin may be (see the module doc).
WEAK_MARGIN = 5.0
#: The lamp followed: skin's brightness range the capped colours are drawn from (Y, balanced).
SKIN_LUMA = (40.0, 255.0)


@dataclass(frozen=True)
class SkinMask:
    raw: np.ndarray  # the thresholded lookup, before filtering
    mask: np.ndarray  # after opening, closing and the size filter
    components: tuple[np.ndarray, ...]  # one boolean mask per hand-sized component, largest first


@dataclass
class SkinModel:
    weights: np.ndarray  # (K,)
    means: np.ndarray  # (K, 2) in (Cr, Cb)
    covariances: np.ndarray  # (K, 2, 2)
    threshold: float  # on the mixture's log-density
    lut: np.ndarray | None = None  # (256, 256) bool over (Cr, Cb)
    _density: np.ndarray | None = field(default=None, init=False, repr=False)
    _weak: np.ndarray | None = field(default=None, init=False, repr=False)
    _followed: dict = field(default_factory=dict, init=False, repr=False)  # capped gains -> sure LUT

    def __post_init__(self) -> None:
        if self.lut is None:
            self.lut = self._bake()

    # ------------------------------------------------------------------ fitting

    @classmethod
    def fit(cls, skin_crcb: np.ndarray, components: int = 3, recall: float = 0.97,
            margin: float = MARGIN, seed: int = 0) -> SkinModel:
        """Fit the mixture to skin chroma samples (N x 2); the threshold keeps `recall` of
        them, lowered by `margin` nats: rendered skin takes few distinct chroma values, so a
        threshold exactly at a sample's density would drop that whole value at a shift of one
        level."""
        from sklearn.mixture import GaussianMixture

        x = np.asarray(skin_crcb, dtype=np.float64).reshape(-1, 2)  # never uint8 (see module doc)
        if len(x) < 10 * components:
            raise BadInput("skin samples", Problem("", f"at least {10 * components} skin pixels", str(len(x))))
        gmm = GaussianMixture(components, covariance_type="full", random_state=seed, reg_covar=VARIANCE_FLOOR).fit(x)
        threshold = float(np.quantile(gmm.score_samples(x), 1.0 - recall)) - margin
        return cls(gmm.weights_.copy(), gmm.means_.copy(), gmm.covariances_.copy(), threshold)

    def log_density(self, crcb: np.ndarray) -> np.ndarray:
        """The mixture's log-density at chroma points (..., 2), float64 throughout."""
        x = np.asarray(crcb, dtype=np.float64).reshape(-1, 2)
        parts = []
        for w, mu, cov in zip(self.weights, self.means, self.covariances):
            inv = np.linalg.inv(cov)
            d = x - mu
            maha = np.einsum("ni,ij,nj->n", d, inv, d)
            parts.append(np.log(w) - 0.5 * (maha + np.log(np.linalg.det(cov)) + 2 * np.log(2 * np.pi)))
        return logsumexp(np.stack(parts, axis=1), axis=1).reshape(np.shape(crcb)[:-1])

    def _bake(self) -> np.ndarray:
        return self.density >= self.threshold

    @property
    def density(self) -> np.ndarray:
        """The log-density over every (Cr, Cb) cell, float32 (256, 256), computed once."""
        if self._density is None:
            cr, cb = np.meshgrid(np.arange(256), np.arange(256), indexing="ij")
            self._density = self.log_density(np.stack([cr, cb], axis=-1)).astype(np.float32)
        return self._density

    @property
    def weak(self) -> np.ndarray:
        """The lookup table WEAK_MARGIN nats below the threshold (hysteresis' lower bound)."""
        if self._weak is None:
            self._weak = self.density >= self.threshold - WEAK_MARGIN
        return self._weak

    def sure(self, gains: np.ndarray) -> np.ndarray:
        """The lookup table of sure skin in a frame balanced by `gains`: the model's own, and,
        where a gain is below 1 (that channel brighter than when fit, so clipped at 255 x gain
        in balanced values), the chroma of every skin colour with its channels capped there
        (the module doc). Cached by the caps, on a grid of 1/64."""
        caps = np.floor(np.minimum(np.asarray(gains, float), 1.0) * 64) / 64
        if caps.min() >= 1.0:
            return self.lut
        key = tuple(caps)
        if key not in self._followed:
            if len(self._followed) > 64:
                self._followed.clear()
            self._followed[key] = self.lut | _capped_cells(self.lut, 255.0 * caps)
        return self._followed[key]

    # ------------------------------------------------------------------ use

    def classify(self, rgb: np.ndarray, gains: np.ndarray | None = None) -> np.ndarray:
        """Skin (True) / non-skin per pixel, before the morphological filtering: sure skin by
        the lookup table (following the light, `sure`), and the near misses joined to it
        (hysteresis, the module doc). `gains`: white-balance gains (default: the frame's own
        grey world)."""
        rgb = check_rgb(rgb)
        gains = grey_world_gains(rgb) if gains is None else np.asarray(gains, float)
        crcb = to_crcb(apply_gains(rgb, gains))
        sure = self.sure(gains)[crcb[:, :, 0], crcb[:, :, 1]]
        if not sure.any():
            return sure
        near = (self.weak[crcb[:, :, 0], crcb[:, :, 1]] | sure).astype(np.uint8)
        count, labels = cv2.connectedComponents(near, connectivity=8)
        joined = np.zeros(count, bool)
        joined[labels[sure]] = True
        joined[0] = False
        return joined[labels]

    def segment(self, rgb: np.ndarray, metres_per_pixel: float, gains: np.ndarray | None = None,
                region: np.ndarray | None = None) -> SkinMask:
        """The filtered skin mask and its hand-sized components; `region`, if given, is where
        to look (the table, say: a hand resting in the lap is not working)."""
        raw = self.classify(rgb, gains)
        if region is not None:
            raw = raw & region
        return self.filtered(raw, metres_per_pixel)

    @staticmethod
    def filtered(raw: np.ndarray, metres_per_pixel: float) -> SkinMask:
        """A raw skin mask opened, closed and cut to its hand-sized components."""
        k = max(3, int(round(0.006 / metres_per_pixel)) | 1)  # half a finger's width, odd
        kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (k, k))
        opened = cv2.morphologyEx(raw.astype(np.uint8), cv2.MORPH_OPEN, kernel)
        closed = cv2.morphologyEx(opened, cv2.MORPH_CLOSE, kernel)
        count, labels, stats, _ = cv2.connectedComponentsWithStats(closed, connectivity=8)
        px_area = metres_per_pixel ** 2
        lo, hi = HAND_AREA_M2[0] / px_area, HAND_AREA_M2[1] / px_area
        keep = [i for i in range(1, count) if lo <= stats[i, cv2.CC_STAT_AREA] <= hi]
        keep.sort(key=lambda i: -stats[i, cv2.CC_STAT_AREA])
        components = tuple(labels == i for i in keep)
        mask = np.zeros_like(raw)
        for c in components:
            mask |= c
        return SkinMask(raw, mask, components)

    # ------------------------------------------------------------------ files

    def save(self, path: str | Path) -> None:
        np.savez(path, weights=self.weights, means=self.means, covariances=self.covariances,
                 threshold=np.array(self.threshold))

    @classmethod
    def load(cls, path: str | Path) -> SkinModel:
        file = Path(path)
        try:
            data = np.load(file)
            model = cls(data["weights"], data["means"], data["covariances"], float(data["threshold"]))
        except (OSError, KeyError, ValueError) as err:
            raise BadInput(file, Problem("", "a skin model saved by SkinModel.save", str(err))) from None
        if model.means.shape != (len(model.weights), 2):
            raise BadInput(file, Problem("means", f"({len(model.weights)}, 2)", str(model.means.shape)))
        return model


def _capped_cells(lut: np.ndarray, caps: np.ndarray) -> np.ndarray:
    """The (Cr, Cb) cells that skin colours (each sure cell of `lut` at every brightness of
    SKIN_LUMA) take when their balanced channels are capped at `caps` (R, G, B); grown by a
    cell, since the brightnesses are sampled."""
    cells = np.argwhere(lut).astype(np.float32)
    luma = np.linspace(*SKIN_LUMA, 24, dtype=np.float32)
    ycc = np.stack(np.broadcast_arrays(luma[None, :], cells[:, :1], cells[:, 1:]), axis=-1).reshape(-1, 3)
    rgb = ycrcb_to_rgb(ycc, normalised=True)
    rgb = rgb[((rgb >= 0) & (rgb <= 255)).all(axis=1)]
    seen = to_crcb(np.minimum(rgb, caps.astype(np.float32))[None])[0]
    out = np.zeros_like(lut)
    out[seen[:, 0], seen[:, 1]] = True
    return cv2.dilate(out.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)


def skin_samples(rgb: np.ndarray, truth: np.ndarray, limit: int | None = None,
                 rng: np.random.Generator | None = None) -> np.ndarray:
    """Chroma of the pixels a ground-truth mask marks as skin (for fitting only)."""
    crcb = to_crcb(grey_world(check_rgb(rgb)))[truth]
    if limit is not None and len(crcb) > limit:
        crcb = crcb[(rng or np.random.default_rng(0)).choice(len(crcb), limit, replace=False)]
    return crcb


def iou(a: np.ndarray, b: np.ndarray) -> float:
    union = np.logical_or(a, b).sum()
    return float(np.logical_and(a, b).sum() / union) if union else 1.0
