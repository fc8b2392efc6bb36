"""What the app hands the viewer each tick, and what the browser hands back: plain data.

`ViewState` is immutable and replaced whole each tick, so the viewer's pushing thread can
read the latest one without locks beyond the swap. Commands are what buttons put on the
queue that the app's loop drains; nothing in a browser callback touches the world.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from testbed.contract.snapshot import Snapshot

#: The speeds a client may ask for (multiples of real time).
SPEED_RANGE = (0.1, 4.0)


@dataclass(frozen=True)
class SuggestionView:
    """The suggestion panel's content: the next action, and whether it corrects a wrong step
    (shown in the warning colour, as the command in yellow of the IRL paper's Fig. 10)."""

    text: str
    correction: bool = False
    source: str = ""  # who suggests: the intention model, or a scenario's expectation


@dataclass(frozen=True)
class StatusView:
    task: str
    step: int
    time: float
    fps: float
    playing: bool
    speed: float
    activity: str = ""  # what the human (robot, bear) is doing
    latency: str = ""  # p50/p95 of input to motion and frame to suggestion (app/latency.py)


@dataclass(frozen=True)
class ViewState:
    snapshot: Snapshot
    status: StatusView
    camera: np.ndarray | None = None  # the latest overhead RGB frame
    camera_seq: int = 0  # increases with each new frame
    suggestion: SuggestionView | None = None
    assist: str | None = None  # a robot assist waiting for approval
    appearance: dict[tuple[str, str], tuple] = field(default_factory=dict)  # (body, link) -> rgba
    extras: dict[str, Any] = field(default_factory=dict)  # data for panels that later layers add
    # when the hand inputs this state first shows the motion of were received (perf_counter):
    # the viewer asks the seat's browser to echo the state, and times the round trip
    echo: tuple[float, ...] = ()


# --------------------------------------------------------------------------- commands


@dataclass(frozen=True)
class Command:
    client_id: int | None = field(default=None, kw_only=True)  # the browser that sent it
    # when the server received it (time.perf_counter): what input latency is measured from
    received: float = field(default_factory=time.perf_counter, kw_only=True, compare=False)


@dataclass(frozen=True)
class Play(Command):
    pass


@dataclass(frozen=True)
class Pause(Command):
    pass


@dataclass(frozen=True)
class StepOnce(Command):
    """A press of "Step": advance the paused scene by one short step."""


@dataclass(frozen=True)
class Reset(Command):
    pass


@dataclass(frozen=True)
class ChooseTask(Command):
    task: str


@dataclass(frozen=True)
class SetSpeed(Command):
    speed: float


@dataclass(frozen=True)
class DoHumanAction(Command):
    action: str


@dataclass(frozen=True)
class ApproveAssist(Command):
    pass


@dataclass(frozen=True)
class RejectAssist(Command):
    pass


@dataclass(frozen=True)
class AgentCommand(Command):
    """A command for one agent of the loop (the bear's feedback buttons, say)."""

    agent: str
    payload: tuple[tuple[str, Any], ...] = ()


# --------------------------------------------------------------------------- the browser seat


@dataclass(frozen=True)
class TakeSeat(Command):
    """An invited browser takes the human's working hand (the scripted human waits)."""


@dataclass(frozen=True)
class HandBack(Command):
    """The seat's holder hands the hand back to the scripts (or its browser left)."""


@dataclass(frozen=True)
class MoveHand(Command):
    """Send the person's palm to a drive `goal` (x, y, z, yaw, pitch, roll; m and rad) or by a
    `delta` of the same six from where it is going (a key)."""

    goal: tuple[float, ...] | None = None
    delta: tuple[float, ...] | None = None


@dataclass(frozen=True)
class RestHand(Command):
    """The person's palm goes back to where the hand rests between actions (its home, at the
    table's edge; what it holds, it still holds): kept still there, open and empty, it is a
    stop (intent/state_tracker.py)."""


@dataclass(frozen=True)
class PointHand(Command):
    """A click on the canvas: the palm goes over what the ray from the camera hits first
    (a prop, or the table), at a human pace."""

    ray_origin: tuple[float, float, float]
    ray_direction: tuple[float, float, float]


@dataclass(frozen=True)
class ShapeHand(Command):
    """Close the person's hand into a gesture (Grip, GripTrans, Spoon, Hold) or open it (Empty)."""

    gesture: str


@dataclass(frozen=True)
class SeatView:
    """What the seat's panel shows: whether a person drives, and where the palm is going."""

    seated: bool
    waiting: bool = False  # the person waits for the scripted action under way to end
    goal: tuple[float, ...] | None = None  # the palm's drive goal (x, y, z, yaw, pitch, roll)
    holding: str | None = None
    last: str = ""  # what the person's hand last did ("took cube_blue ...")
    moving: bool = False  # the palm is on its way to the goal
