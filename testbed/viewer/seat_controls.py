"""The seat's controls in the browser: take the seat, move the palm, close the hand, hand back.

- **Click** a point on the canvas: the palm goes over what is there (a prop, or the table), at a
  human pace; the world finds what the click's ray hits (the viewer never calls the physics).
- **Keys** (viser's command hotkeys; the camera keeps W A S D Q E and the arrows): KEYS below,
  so a keyboard alone can do the whole task. Each press moves the palm's goal by one STEP.
- **The gizmo** on the palm, shown only to the seat's holder, for finer moves and tilting.
- **Buttons** for each gesture of the IRL paper's Table 1 the hand can close into, and Open;
  **Rest** (key P): the palm back home, where a still, open, empty hand is the stop.

Every press and click goes through `Viewer.request`, which checks on the server that the
browser holds the seat (seat.py); a watcher's is refused with a notice.
"""

from __future__ import annotations

import html

import numpy as np

from testbed.viewer.panels import Panel
from testbed.viewer.state import HandBack, MoveHand, PointHand, RestHand, SeatView, ShapeHand, TakeSeat, ViewState

#: One press: the palm's goal moves this far (m), or turns this much (rad).
STEP_XY, STEP_Z, STEP_ANGLE = 0.02, 0.01, np.radians(10.0)

#: key -> (what it does, the drive delta (dx, dy, dz, dyaw, dpitch, droll)). +y is away from
#: the human (the fingers' forward), +x to the human's right.
MOVES: dict[str, tuple[str, tuple[float, ...]]] = {
    "I": ("forward", (0, STEP_XY, 0, 0, 0, 0)),
    "K": ("back", (0, -STEP_XY, 0, 0, 0, 0)),
    "J": ("left", (-STEP_XY, 0, 0, 0, 0, 0)),
    "L": ("right", (STEP_XY, 0, 0, 0, 0, 0)),
    "R": ("up", (0, 0, STEP_Z, 0, 0, 0)),
    "F": ("down", (0, 0, -STEP_Z, 0, 0, 0)),
    "Z": ("turn left", (0, 0, 0, STEP_ANGLE, 0, 0)),
    "X": ("turn right", (0, 0, 0, -STEP_ANGLE, 0, 0)),
    "T": ("tilt forward (pour)", (0, 0, 0, 0, STEP_ANGLE, 0)),
    "G": ("tilt back", (0, 0, 0, 0, -STEP_ANGLE, 0)),
    "B": ("roll left (turn the spoon over)", (0, 0, 0, 0, 0, STEP_ANGLE)),
    "N": ("roll right", (0, 0, 0, 0, 0, -STEP_ANGLE)),
}
#: key -> the gesture the hand closes into (Table 1), or opens to.
SHAPES: dict[str, str] = {"1": "Grip", "2": "GripTrans", "3": "Spoon", "4": "Hold", "0": "Empty"}
TAKE_KEY, HAND_BACK_KEY = "Y", "H"
#: The palm back home, where the hand rests between actions: kept still there, open and empty,
#: it is the stop (a pause anywhere else is a person thinking: intent/state_tracker.py).
REST_KEY = "P"


def help_text() -> str:
    """The on-screen help: every key and what it does."""
    moves = " · ".join(f"**{k}** {what}" for k, (what, _) in MOVES.items())
    shapes = " · ".join(f"**{k}** {'open' if g == 'Empty' else g}" for k, g in SHAPES.items())
    return (f"**{TAKE_KEY}** take the seat · **{HAND_BACK_KEY}** hand back  \n"
            f"Click the table or a prop: the palm goes over it.  \n{moves}  \n{shapes}  \n"
            f"**{REST_KEY}** rest: the palm back home; still there, open and empty, it is the stop  \n"
            "The gizmo on the palm moves and tilts it finely.")


class SeatControls(Panel):
    """The seat's folder in the controls (the viewer builds it unless read-only)."""

    title = "Seat"
    order = 85.0

    def __init__(self, viewer):
        self.viewer = viewer
        self._gizmo = None
        self._gizmo_client: int | None = None
        self._last_view: SeatView | None = None
        self._dragging = False

    def build(self, gui) -> None:
        v = self.viewer
        self._status = gui.add_html(_status_html("Seat: free (the scripted human drives)"))
        take, back = gui.add_button("Take the seat"), gui.add_button("Hand back")
        take.on_click(lambda e: v.request(TakeSeat(client_id=e.client_id), "Taking the seat"))
        back.on_click(lambda e: v.request(HandBack(client_id=e.client_id), "Handing back"))
        for key, gesture in SHAPES.items():
            label = "Open" if gesture == "Empty" else gesture
            button = gui.add_button(f"{label} ({key})")
            button.on_click(lambda e, g=gesture: v.request(ShapeHand(g, client_id=e.client_id), f"Closing into {g}"))
        rest = gui.add_button(f"Rest ({REST_KEY})")
        rest.on_click(lambda e: v.request(RestHand(client_id=e.client_id), "Resting the hand"))
        gui.add_markdown(help_text())
        for key, (what, delta) in MOVES.items():
            command = gui.add_command(f"Hand: {what}", hotkey=key)
            command.on_trigger(lambda e, d=delta, w=what: v.request(
                MoveHand(delta=tuple(map(float, d)), client_id=e.client_id), f"Moving the hand {w}"))
        for key, gesture in SHAPES.items():
            command = gui.add_command(f"Hand: {'open' if gesture == 'Empty' else gesture}", hotkey=key)
            command.on_trigger(lambda e, g=gesture: v.request(ShapeHand(g, client_id=e.client_id),
                                                              f"Closing into {g}"))
        gui.add_command("Take the seat", hotkey=TAKE_KEY).on_trigger(
            lambda e: v.request(TakeSeat(client_id=e.client_id), "Taking the seat"))
        gui.add_command("Hand: rest", hotkey=REST_KEY).on_trigger(
            lambda e: v.request(RestHand(client_id=e.client_id), "Resting the hand"))
        gui.add_command("Hand back", hotkey=HAND_BACK_KEY).on_trigger(
            lambda e: v.request(HandBack(client_id=e.client_id), "Handing back"))
        v.server.scene.on_click()(self._clicked)

    def _clicked(self, event) -> None:
        self.viewer.request(PointHand(tuple(map(float, event.ray_origin)), tuple(map(float, event.ray_direction)),
                                      client_id=event.client_id), "Pointing the hand")

    # ------------------------------------------------------------------ each push

    def update(self, state: ViewState) -> None:
        view = state.extras.get("seat")
        holder = self.viewer.seat.holder if self.viewer.seat is not None else None
        if view == self._last_view and holder == self._gizmo_client:
            return
        self._last_view = view
        if view is None or not view.seated:
            text = "Seat: free (the scripted human drives)"
        elif view.waiting:
            text = "Seat: taken; the person's turn comes when the scripted action ends"
        else:
            text = ("Seat: <b>a person drives the hand</b> · palm " + ("moving" if view.moving else "still")
                    + (f" · holding {html.escape(view.holding)}" if view.holding else "")
                    + (f"<br>{html.escape(view.last)}" if view.last else ""))
        self._status.content = _status_html(text)
        self._place_gizmo(view, holder)

    def _place_gizmo(self, view: SeatView | None, holder: int | None) -> None:
        """The palm's gizmo for the holder only (a node of that client's own scene)."""
        if self._gizmo is not None and (holder != self._gizmo_client or view is None or not view.seated):
            self._gizmo.remove()
            self._gizmo, self._gizmo_client = None, None
        if holder is None or view is None or view.goal is None or view.waiting:
            return
        client = self.viewer.server.get_clients().get(holder)
        if client is None:
            return
        wxyz = _wxyz(view.goal[3:])
        if self._gizmo is None:
            self._gizmo = client.scene.add_transform_controls("/seat/palm", scale=0.15, position=view.goal[:3],
                                                             wxyz=wxyz, depth_test=False)
            self._gizmo_client = holder
            self._gizmo.on_update(self._dragged)
        elif not self._dragging:
            self._gizmo.position, self._gizmo.wxyz = view.goal[:3], wxyz

    def _dragged(self, event) -> None:
        """A drag of the gizmo: the palm follows when it is let go (the move at a human pace)."""
        self._dragging = event.phase != "end"
        if self._dragging:
            return
        target = event.target
        goal = (*map(float, target.position), *_angles(target.wxyz))
        self.viewer.request(MoveHand(goal=goal, client_id=event.client_id), "Moving the hand")


def _status_html(text: str) -> str:
    """The seat's status line, in an element a page (or a test) can find: `#seat-status`."""
    return f"<div id='seat-status'>{text}</div>"


def _wxyz(angles) -> tuple[float, float, float, float]:
    """The drive's (yaw, pitch, roll) as a quaternion (w, x, y, z): R = Rz(yaw) Ry(pitch) Rx(roll)."""
    yaw, pitch, roll = (float(a) / 2 for a in angles)
    cy, sy, cp, sp, cr, sr = np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch), np.cos(roll), np.sin(roll)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


def _angles(wxyz) -> tuple[float, float, float]:
    """A quaternion (w, x, y, z) back to the drive's (yaw, pitch, roll)."""
    w, x, y, z = (float(q) for q in wxyz)
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return float(yaw), float(pitch), float(roll)
