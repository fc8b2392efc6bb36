"""A camera frame's pixels written as a PNG file (the one writer every layer above shares).

OpenCV does the encoding; it is imported when a file is written, never when this module is,
so the contract still loads no image library.
"""

from __future__ import annotations

from pathlib import Path

from testbed.errors import BadInput, Problem


def write_png(path: Path, rgb) -> None:
    """Write an RGB image (H x W x 3, uint8) to `path`; BadInput naming the file if it cannot be."""
    import cv2

    if not cv2.imwrite(str(path), rgb[:, :, ::-1]):
        raise BadInput(path, Problem("", "a writable .png path (in a folder that exists)"))
