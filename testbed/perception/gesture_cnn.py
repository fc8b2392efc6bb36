"""The gesture CNNs of the IRL paper, section 3.1: the modified nine-layer network and the
"traditional" one it is compared with in Table 2.

I1 50x50 calibrated hand -> C2 3x3 convolutions -> S3 2x2 sub-sampling -> C4 5x5 -> S5 2x2
-> C6 5x5 -> S7 3x3, "expanded and concatenated in terms of a 108x1 vector" -> H8 hidden ->
O9 one unit per gesture. Sizes: 50 -C2-> 48 -S3-> 24 -C4-> 20 -S5-> 10 -C6-> 6 -S7-> 2, so
C6 has 27 maps (27 x 2 x 2 = 108).

The modified network's C2 holds the eight fixed masks the paper names (sharpen, edge,
horizontal edge, vertical edge, horizontal gradient, vertical gradient, horizontal Sobel,
vertical Sobel); they are a buffer, not a parameter, so training never changes them. The
traditional network has the same shape with all eight C2 filters learned.
"""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import torch
from torch import nn

from testbed.errors import BadInput, Problem

GESTURES = ("Empty", "Grip", "GripTrans", "Spoon", "Hold")  # the paper's five, Table 2's columns
C4_MAPS = 16
C6_MAPS = 27  # 27 maps of 2 x 2 after S7: the 108-vector
H8_UNITS = 64

#: The eight C2 masks, in the order the paper lists them (rows are image rows, top first).
FIXED_MASKS = {
    "sharpen": [[0, -1, 0], [-1, 5, -1], [0, -1, 0]],
    "edge": [[-1, -1, -1], [-1, 8, -1], [-1, -1, -1]],  # Laplacian: edges in every direction
    "horizontal edge": [[-1, -1, -1], [2, 2, 2], [-1, -1, -1]],  # a horizontal line
    "vertical edge": [[-1, 2, -1], [-1, 2, -1], [-1, 2, -1]],  # a vertical line
    "horizontal gradient": [[0, 0, 0], [-1, 0, 1], [0, 0, 0]],  # d/dx, central difference
    "vertical gradient": [[0, -1, 0], [0, 0, 0], [0, 1, 0]],  # d/dy
    "horizontal Sobel": [[-1, 0, 1], [-2, 0, 2], [-1, 0, 1]],  # smoothed d/dx
    "vertical Sobel": [[-1, -2, -1], [0, 0, 0], [1, 2, 1]],  # smoothed d/dy
}


def fixed_masks() -> torch.Tensor:
    """The eight masks as a (8, 1, 3, 3) convolution weight."""
    return torch.tensor(np.array(list(FIXED_MASKS.values()), dtype=np.float32)[:, None])


class GestureCNN(nn.Module):
    """Both networks: `fixed_c2=True` is the paper's modified CNN, False the traditional."""

    def __init__(self, fixed_c2: bool = True, classes: int = len(GESTURES), c4_maps: int = C4_MAPS,
                 h8_units: int = H8_UNITS):
        super().__init__()
        self.fixed_c2 = fixed_c2
        if fixed_c2:
            self.register_buffer("c2_weight", fixed_masks())
        else:
            self.c2 = nn.Conv2d(1, 8, 3, bias=False)
        self.c2_bias = nn.Parameter(torch.zeros(8))
        self.s3 = nn.MaxPool2d(2)
        self.c4 = nn.Conv2d(8, c4_maps, 5)
        self.s5 = nn.MaxPool2d(2)
        self.c6 = nn.Conv2d(c4_maps, C6_MAPS, 5)
        self.s7 = nn.MaxPool2d(3)
        self.h8 = nn.Linear(C6_MAPS * 2 * 2, h8_units)
        self.o9 = nn.Linear(h8_units, classes)
        self.act = nn.Tanh()

    def c2_filters(self) -> torch.Tensor:
        return self.c2_weight if self.fixed_c2 else self.c2.weight

    def features(self, x: torch.Tensor) -> torch.Tensor:
        """The 108-vector that S7 hands to H8."""
        x = self.act(nn.functional.conv2d(x, self.c2_filters(), self.c2_bias))
        x = self.s3(x)
        x = self.s5(self.act(self.c4(x)))
        x = self.s7(self.act(self.c6(x)))
        return x.flatten(1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.o9(self.act(self.h8(self.features(x))))


def to_batch(crops) -> torch.Tensor:
    """50 x 50 calibrated crops (arrays in 0..1) as a float32 (N, 1, 50, 50) batch."""
    array = np.asarray(crops, dtype=np.float32)
    if array.ndim == 2:
        array = array[None]
    if array.shape[1:] != (50, 50):
        raise BadInput("gesture crops", Problem("shape", "N x 50 x 50 calibrated hands", str(array.shape)))
    return torch.from_numpy(array[:, None])


@torch.no_grad()
def predict(model: GestureCNN, crops) -> tuple[np.ndarray, np.ndarray]:
    """Class indices and their softmax confidences for a batch of crops. One thread: the
    network is tiny, and torch's thread pool only fights the renderer for the cores."""
    if torch.get_num_threads() != 1:
        torch.set_num_threads(1)
    model.eval()
    probs = torch.softmax(model(to_batch(crops)), dim=1)
    conf, index = probs.max(dim=1)
    return index.numpy(), conf.numpy()


def save(model: GestureCNN, path: str | Path, meta: dict) -> None:
    """Weights and what produced them (command, seed, accuracy) in one small file."""
    torch.save({"fixed_c2": model.fixed_c2, "state": model.state_dict(), "meta": meta,
                "gestures": list(GESTURES)}, path)


def load(path: str | Path) -> tuple[GestureCNN, dict]:
    file = Path(path)
    try:
        blob = torch.load(file, map_location="cpu", weights_only=True)
        model = GestureCNN(fixed_c2=bool(blob["fixed_c2"]))
        model.load_state_dict(blob["state"])
    except (OSError, KeyError, RuntimeError, EOFError, ValueError, pickle.UnpicklingError) as err:
        raise BadInput(file, Problem("", "gesture CNN weights saved by `testbed gestures train`", str(err))) from None
    if tuple(blob.get("gestures", ())) != GESTURES:
        raise BadInput(file, Problem("gestures", f"{GESTURES}", str(blob.get("gestures"))))
    model.eval()
    return model, dict(blob.get("meta", {}))
