"""Checking and converting the images perception is given (numpy arrays, nothing else).

A corrupt or wrong-sized image is a clear `BadInput`, never a numpy traceback. Colour
conversions here are the only place channel orders are decided: frames are RGB uint8;
OpenCV's YCrCb puts the channels in the order Y, Cr, Cb.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np

from testbed.errors import BadInput, Problem

MIN_SIDE = 16


def check_rgb(image, source: str = "image") -> np.ndarray:
    """An H x W x 3 uint8 RGB frame, or BadInput saying what is wrong with it."""
    if not isinstance(image, np.ndarray):
        raise BadInput(source, Problem("", "an H x W x 3 uint8 RGB array", type(image).__name__))
    if image.ndim != 3 or image.shape[2] not in (3, 4):
        raise BadInput(source, Problem("shape", "H x W x 3 (RGB)", str(image.shape)))
    if image.shape[0] < MIN_SIDE or image.shape[1] < MIN_SIDE:
        raise BadInput(source, Problem("shape", f"at least {MIN_SIDE} x {MIN_SIDE} pixels", str(image.shape[:2])))
    if image.dtype != np.uint8:
        raise BadInput(source, Problem("dtype", "uint8", str(image.dtype)))
    return np.ascontiguousarray(image[:, :, :3])


def check_mask(mask, shape: tuple[int, int] | None = None, source: str = "mask") -> np.ndarray:
    if not isinstance(mask, np.ndarray) or mask.ndim != 2:
        raise BadInput(source, Problem("shape", "an H x W array", getattr(mask, "shape", type(mask).__name__)))
    if shape is not None and mask.shape != tuple(shape):
        raise BadInput(source, Problem("shape", f"{shape}", str(mask.shape)))
    return mask.astype(bool)


@contextlib.contextmanager
def _opencv_silent() -> Iterator[None]:
    """OpenCV's own logging off for a while: a file it cannot decode is our BadInput, not
    also its `[ERROR:0@...] global grfmt_png.cpp ...` lines on stderr."""
    level = cv2.utils.logging.getLogLevel()
    cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)
    try:
        yield
    finally:
        cv2.utils.logging.setLogLevel(level)


def read_rgb(path: str | Path) -> np.ndarray:
    """An image file as RGB uint8; BadInput if it is missing, not an image, or too small."""
    file = Path(path)
    if not file.is_file():
        raise BadInput(file, Problem("", "an image file", "no such file"))
    with _opencv_silent():
        data = cv2.imread(str(file), cv2.IMREAD_COLOR)
    if data is None:
        raise BadInput(file, Problem("", "a readable image (PNG, JPEG)", "cannot be decoded"))
    return check_rgb(data[:, :, ::-1].copy(), str(file))


GREY_REFERENCE = 150.0


def grey_world_gains(rgb: np.ndarray, reference: float = GREY_REFERENCE) -> np.ndarray:
    """Colour constancy by the grey-world assumption: per-channel gains that make the
    frame's mean a neutral grey of brightness `reference`. Taken from the overhead frame,
    where the table dominates, so a tinted, brighter or dimmer light is largely undone; a
    close-up of the same camera at the same moment reuses these gains (its own mean is
    mostly hand, and would bleach the skin)."""
    # OpenCV's sum of 8-bit pixels is exact in a double, so this is numpy's mean to the bit,
    # 100 x faster (it is taken for every frame)
    means = np.asarray(cv2.sumElems(rgb)[:3]) / (rgb.shape[0] * rgb.shape[1])
    return reference / np.maximum(means, 1.0)


def apply_gains(rgb: np.ndarray, gains: np.ndarray) -> np.ndarray:
    """Each channel times its gain, clipped and truncated to 8 bits: a per-channel lookup
    table of clip(v * gain) over the 256 values (the same numbers as the product per pixel)."""
    table = np.clip(np.arange(256, dtype=np.float32)[:, None] * np.asarray(gains, np.float32)[None, :], 0, 255)
    return cv2.LUT(rgb, table.astype(np.uint8).reshape(256, 1, 3))


def grey_world(rgb: np.ndarray, reference: float = GREY_REFERENCE) -> np.ndarray:
    """The frame white-balanced by its own grey-world gains."""
    return apply_gains(rgb, grey_world_gains(rgb, reference))


LUMA_REFERENCE = 128.0
LUMA_FLOOR = 24.0


def to_crcb(rgb: np.ndarray) -> np.ndarray:
    """Shading-normalised chroma (Cr, Cb) of an RGB frame, uint8, H x W x 2 (a float frame,
    values unclipped, by the same formulas: colours a model predicts rather than pixels).

    In YCbCr the chroma of a surface under white light grows with its brightness
    (Cr - 128 is proportional to R - Y), so the shaded side of a forearm has paler chroma
    than its lit side. Scaling the chroma offsets by LUMA_REFERENCE / Y takes that out:
    a surface's normalised (Cr, Cb) is the same lit or in shade. Y below LUMA_FLOOR (black)
    is treated as the floor, so noise in the dark is not amplified without bound."""
    ycrcb = cv2.cvtColor(rgb, cv2.COLOR_RGB2YCrCb).astype(np.float32) if rgb.dtype == np.uint8 else rgb_to_ycrcb(rgb)
    scale = LUMA_REFERENCE / np.maximum(ycrcb[:, :, :1], LUMA_FLOOR)
    chroma = 128.0 + (ycrcb[:, :, 1:3] - 128.0) * scale
    return np.clip(np.round(chroma), 0, 255).astype(np.uint8)


def rgb_to_ycrcb(rgb: np.ndarray) -> np.ndarray:
    """Y, Cr, Cb (OpenCV's 8-bit formulas, unrounded and unclipped) of float RGB, (..., 3)."""
    rgb = np.asarray(rgb, np.float32)
    y = rgb @ np.array([0.299, 0.587, 0.114], np.float32)
    return np.stack([y, 128.0 + 0.713 * (rgb[..., 0] - y), 128.0 + 0.564 * (rgb[..., 2] - y)], axis=-1)


def balanced_luma(rgb: np.ndarray, gains: np.ndarray | None = None) -> np.ndarray:
    """Y (float32, `rgb_to_ycrcb`'s) of the frame white-balanced by `gains` (None: as it is)."""
    return rgb_to_ycrcb(rgb if gains is None else apply_gains(rgb, gains))[..., 0]


def jpeg(rgb: np.ndarray, quality: int, full_chroma: bool = False) -> np.ndarray:
    """`rgb` (uint8) compressed as JPEG at `quality` and decoded again, as a camera delivers
    it: the chroma at half resolution (4:2:0, libjpeg's default), or, `full_chroma`, at full
    (4:4:4). The image unchanged where it could not be encoded."""
    flags = [cv2.IMWRITE_JPEG_QUALITY, int(quality)]
    if full_chroma:
        flags += [cv2.IMWRITE_JPEG_SAMPLING_FACTOR, cv2.IMWRITE_JPEG_SAMPLING_FACTOR_444]
    ok, data = cv2.imencode(".jpg", np.ascontiguousarray(rgb[:, :, ::-1]), flags)
    return cv2.imdecode(data, cv2.IMREAD_COLOR)[:, :, ::-1].copy() if ok else rgb


def ycrcb_to_rgb(ycrcb: np.ndarray, normalised: bool = False) -> np.ndarray:
    """RGB (float, unclipped) of Y, Cr, Cb (..., 3), the inverse of `rgb_to_ycrcb`;
    `normalised`: the chroma is `to_crcb`'s shading-normalised one."""
    ycc = np.asarray(ycrcb, np.float32)
    y = ycc[..., 0]
    scale = np.maximum(y, LUMA_FLOOR) / LUMA_REFERENCE if normalised else 1.0
    cr, cb = (ycc[..., 1] - 128.0) * scale, (ycc[..., 2] - 128.0) * scale
    return np.stack([y + 1.403 * cr, y - 0.714 * cr - 0.344 * cb, y + 1.773 * cb], axis=-1)
