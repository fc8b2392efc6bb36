"""The committed perception models: the skin GMM and the two gesture CNNs, with their origin."""

from __future__ import annotations

import json
from pathlib import Path

from testbed.errors import BadInput, Problem
from testbed.perception import gesture_cnn
from testbed.perception.skin import SkinModel

WEIGHTS = Path(__file__).resolve().parent / "weights"
FILES = {"modified": "gesture_modified.pt", "traditional": "gesture_traditional.pt"}
SKIN = "skin_gmm.npz"
META = "training.json"


def save_models(folder: str | Path, models: dict, skin: SkinModel, meta: dict) -> None:
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    for name, file in FILES.items():
        gesture_cnn.save(models[name], out / file, meta)
    skin.save(out / SKIN)
    (out / META).write_text(json.dumps(meta, indent=1) + "\n")


def load_models(folder: str | Path = WEIGHTS) -> tuple[dict, SkinModel, dict]:
    root = Path(folder)
    if not (root / META).is_file():
        raise BadInput(root, Problem("", "trained weights (run `testbed gestures train`)", "no training.json"))
    models = {name: gesture_cnn.load(root / file)[0] for name, file in FILES.items()}
    try:
        meta = json.loads((root / META).read_text())
    except json.JSONDecodeError as err:
        raise BadInput(root / META, Problem("", "JSON", str(err))) from None
    return models, SkinModel.load(root / SKIN), meta
