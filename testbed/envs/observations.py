"""What the arm observes, as Gymnasium spaces: the same layout in both modes.

- `"state"` (float 0/1): the model state the arm believes (one-hot over the model's states; all
  zero while perception reads no state), the human's last action and the action the human is
  doing now (one-hot over the model's actions, the last slot for none), the arm's own action
  under way (the same), and the action mask.
- `"reading"` (float in [0, 1]): what perception reads, as numbers: each model feature's value
  in the read state (its code over the feature's count of values), a flag for a frame that
  encodes to no state, and the prop in the human's hand (one-hot over the props, the last slot
  for none).
- `"action_mask"` (0/1 per agent action): the actions possible now (pddlgym's and sb3-contrib's
  MaskablePPO convention; the env's `action_masks()` gives the same).
- `"rgb"` (physical mode only): the overhead camera's frame, H x W x 3 uint8.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from testbed.envs.team_task import TeamTask

KEYS = ("state", "reading", "action_mask", "rgb")


class ObservationLayout:
    def __init__(self, team: TeamTask, n_agent_actions: int, keys: tuple[str, ...],
                 frame_shape: tuple[int, int, int] | None = None):
        unknown = [k for k in keys if k not in KEYS]
        if unknown or ("rgb" in keys and frame_shape is None):
            from testbed.errors import BadInput, Problem

            raise BadInput("observations", Problem("", "some of state, reading, action_mask (and rgb in physical "
                                                       "mode)", ", ".join(unknown) or "rgb"))
        self.team, self.keys = team, keys
        model = team.model
        self.n_states, self.n_actions = team.symbolic.n_states, team.symbolic.n_actions
        self.n_agent = n_agent_actions
        self.props = tuple(p.name for p in team.task.props)
        codes = np.asarray(model.space.codes, dtype=np.float32)
        self.radix = np.maximum(codes.max(axis=0), 1.0)  # each feature's highest code
        self.codes = codes / self.radix
        self.n_state_vec = self.n_states + 3 * (self.n_actions + 1) + n_agent_actions
        self.n_reading = len(self.radix) + 1 + len(self.props) + 1
        parts = {"state": spaces.Box(0.0, 1.0, (self.n_state_vec,), np.float32),
                 "reading": spaces.Box(0.0, 1.0, (self.n_reading,), np.float32),
                 "action_mask": spaces.MultiBinary(n_agent_actions)}
        if frame_shape is not None:
            parts["rgb"] = spaces.Box(0, 255, frame_shape, np.uint8)
        self.space = spaces.Dict({k: parts[k] for k in keys})

    def build(self, state: int | None, last_human: int | None, human_doing: int | None, arm_doing: int | None,
              held: str | None, mask: np.ndarray, frame: np.ndarray | None = None) -> dict:
        out = {}
        if "state" in self.keys:
            v = np.zeros(self.n_state_vec, np.float32)
            if state is not None:
                v[state] = 1.0
            base = self.n_states
            for k, a in enumerate((last_human, human_doing, arm_doing)):
                v[base + k * (self.n_actions + 1) + (self.n_actions if a is None else a)] = 1.0
            v[base + 3 * (self.n_actions + 1):] = mask
            out["state"] = v
        if "reading" in self.keys:
            r = np.zeros(self.n_reading, np.float32)
            n_f = len(self.radix)
            if state is None:
                r[n_f] = 1.0
            else:
                r[:n_f] = self.codes[state]
            r[n_f + 1 + (self.props.index(held) if held in self.props else len(self.props))] = 1.0
            out["reading"] = r
        if "action_mask" in self.keys:
            out["action_mask"] = mask.astype(np.int8)
        if "rgb" in self.keys:
            out["rgb"] = frame
        return out
