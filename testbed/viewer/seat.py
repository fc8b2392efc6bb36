"""The browser seat: who is invited to drive, who holds the seat, and the seat's controls.

Every start draws a new random seat token (`secrets`, as Jupyter's token). `testbed run` and
`testbed view` print the viewer's address and, on a line of its own, the seat's address: the
same page told to open its websocket at `/seat/<token>` (viser's client takes the websocket's
address from the page's `?websocket=` parameter). A browser whose connection was opened at
that path is invited; every other browser watches. The check is made on the server, for every
command a browser sends (the path each connection was opened at is read from the server's own
connection, never from anything the page says), so a watcher's button presses, clicks and keys
are refused with a notice, whatever its page shows.

One invited browser at a time holds the seat: it drives the simulated human's working hand
(testbed/sim/person.py), while the scripted human waits. "Hand back", or the browser leaving,
returns the hand to the scripts.
"""

from __future__ import annotations

import hmac
import secrets
import threading
from dataclasses import dataclass

#: The websocket path an invited browser connects at: SEAT_PATH + token.
SEAT_PATH = "/seat/"
TOKEN_BYTES = 18


def new_token() -> str:
    return secrets.token_urlsafe(TOKEN_BYTES)


def seat_url(viewer_url: str, token: str) -> str:
    """The address that invites a browser: the viewer's page, its websocket at the seat path."""
    ws = viewer_url.replace("https://", "wss://").replace("http://", "ws://").rstrip("/")
    return f"{viewer_url.rstrip('/')}/?websocket={ws}{SEAT_PATH}{token}"


@dataclass(frozen=True)
class Refusal:
    """Why a browser's command was not carried out (shown to that browser as a notice)."""

    title: str
    body: str


class SeatAccess:
    """The token, the invited browsers and the seat's holder. `path_of(client_id)` says at which
    path a client's connection was opened (None once it has gone)."""

    def __init__(self, path_of, token: str | None = None):
        self.token = token or new_token()
        self._path_of = path_of
        self._invited: dict[int, bool] = {}
        self._lock = threading.Lock()
        self.holder: int | None = None

    @property
    def path(self) -> str:
        return SEAT_PATH + self.token

    def invited(self, client_id: int | None) -> bool:
        """Whether a browser opened the seat's address (None: the app itself, always)."""
        if client_id is None:
            return True
        with self._lock:
            known = self._invited.get(client_id)
        if known is None:
            path = self._path_of(client_id)
            if path is None:  # not connected (any more): nothing it sends counts
                return False
            known = hmac.compare_digest(path.partition("?")[0].rstrip("/").encode(), self.path.encode())
            with self._lock:
                self._invited[client_id] = known
        return known

    def check(self, client_id: int | None, what: str) -> Refusal | None:
        """None if `client_id` may do `what` (press a button, approve the arm's move)."""
        if self.invited(client_id):
            return None
        return Refusal("Watching only", f"{what} is for the invited browser: open the seat address that "
                                        "`testbed run` or `testbed view` printed (the line starting `seat:`)")

    def check_driver(self, client_id: int | None, what: str) -> Refusal | None:
        """None if `client_id` holds the seat (or is the app itself)."""
        refusal = self.check(client_id, what)
        if refusal is not None or client_id is None:
            return refusal
        if self.holder != client_id:
            return Refusal("Take the seat first", f"{what} drives the human's hand: press \"Take the seat\" first")
        return None

    def take(self, client_id: int) -> Refusal | None:
        refusal = self.check(client_id, "Taking the seat")
        if refusal is not None:
            return refusal
        if self.holder is not None and self.holder != client_id:
            return Refusal("Seat taken", "another invited browser holds the seat; it must hand back first")
        self.holder = client_id
        return None

    def hand_back(self, client_id: int | None) -> bool:
        """True if `client_id` held the seat (it is free now)."""
        if self.holder is None or (client_id is not None and client_id != self.holder):
            return False
        self.holder = None
        return True

    def leave(self, client_id: int) -> bool:
        """A browser has gone: forget it; True if it held the seat."""
        with self._lock:
            self._invited.pop(client_id, None)
        return self.hand_back(client_id)
