"""The viser server: the mirrored scene, the panels, the controls, many browsers at once.

One thread pushes each `ViewState` as soon as the loop publishes it (at most PUSH_HZ times a
second; the loop publishes once a tick): its changed link poses (inside `server.atomic()`,
then a flush) and each panel's update. Waking on the publish, not on a clock of its own, spares a
person's key press up to a push period on its way to the browsers. Browser callbacks only validate and
enqueue `Command`s; the app's loop drains the queue. A refused command is a notification in
the browser that sent it. Binds 127.0.0.1 unless told otherwise.

Only an invited browser, one that opened the seat's address (`seat_url`, a new token at every
start: seat.py), may press a button, approve the arm's move or take the seat; the check is made
here, on every command (`request`), and a watcher's attempt is refused with a notice.
"""

from __future__ import annotations

import contextlib
import queue
import socket
import sys
import threading
import time
from collections import deque

import viser

from testbed.contract.scene import SceneDescription
from testbed.errors import BadInput, Problem
from testbed.viewer import scenery
from testbed.viewer.panels import (
    AssistPanel,
    CameraPanel,
    Panel,
    StatusPanel,
    SuggestionPanel,
)
from testbed.viewer.scene_mirror import SceneMirror
from testbed.viewer.seat import SeatAccess, seat_url
from testbed.viewer.state import (
    SPEED_RANGE,
    ApproveAssist,
    ChooseTask,
    Command,
    DoHumanAction,
    HandBack,
    MoveHand,
    Pause,
    Play,
    PointHand,
    RejectAssist,
    RestHand,
    Reset,
    SetSpeed,
    ShapeHand,
    StepOnce,
    TakeSeat,
    ViewState,
)

#: Commands that drive the human's hand: only the seat's holder may send them.
DRIVING = (MoveHand, PointHand, RestHand, ShapeHand)

PUSH_HZ = 30.0
ECHO_TIMEOUT = 2.0  # seconds a browser may take to echo
DEFAULT_HOST = "127.0.0.1"


def check_port(host: str, port: int) -> None:
    """BadInput unless (host, port) can be bound now (viser would silently take the next)."""
    if port == 0:
        return
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind((host, port))
        except OSError as err:
            raise BadInput("port", Problem("", f"a free port on {host}", f"{port} ({err.strerror})")) from None


class Viewer:
    def __init__(self, host: str = DEFAULT_HOST, port: int = 8080, read_only: bool = False,
                 label: str = "testbed"):
        check_port(host, port)
        self.read_only = read_only
        with contextlib.redirect_stdout(sys.stderr):  # stdout is for our own output (--json)
            self.server = viser.ViserServer(host=host, port=port, label=label, verbose=False)
        self.host = host
        self.commands: queue.Queue[Command] = queue.Queue()
        self.panels: list[Panel] = []
        self.mirror: SceneMirror | None = None
        self._state: ViewState | None = None
        self._taken = True
        self._lock = threading.Lock()
        self._running = True
        self._actions: tuple[str, ...] = ()
        self._tasks: tuple[str, ...] = ()
        self.push_count = 0
        #: Who may drive: None when read-only (every browser watches).
        self.seat: SeatAccess | None = None if read_only else SeatAccess(_connection_paths(self.server))
        scenery.set_up(self.server)
        for panel in (StatusPanel(), SuggestionPanel(), CameraPanel(), AssistPanel()):
            self.add_panel(panel)
        if not read_only:
            self._build_controls()
            from testbed.viewer.seat_controls import SeatControls

            self.add_panel(SeatControls(self))
            self.server.on_client_disconnect(self._client_left)
        self._published = threading.Event()
        #: (when, seconds) of each echo: a hand input to the seat's browser answering a request
        #: sent right after the state that shows it (the page reads its messages in order)
        self.round_trips: deque[tuple[float, float]] = deque(maxlen=5000)
        self._echoing = threading.Lock()
        self._command_came = threading.Event()
        self._thread = threading.Thread(target=self._push_loop, name="viewer-push", daemon=True)
        self._thread.start()

    # ------------------------------------------------------------------ the app's side

    @property
    def port(self) -> int:
        return self.server.get_port()

    @property
    def url(self) -> str:
        host = "127.0.0.1" if self.host in ("0.0.0.0", "") else self.host
        return f"http://{host}:{self.port}"

    @property
    def seat_url(self) -> str | None:
        """The address that invites a browser to drive (None when read-only)."""
        return None if self.seat is None else seat_url(self.url, self.seat.token)

    def add_panel(self, panel: Panel) -> None:
        with self.server.gui.add_folder(panel.title, order=panel.order):
            panel.build(self.server.gui)
        if self.mirror is not None:
            panel.show_scene(self.mirror.description)
        self.panels.append(panel)

    def show_scene(self, description: SceneDescription, actions, tasks) -> None:
        """(Re)build the mirrored scene; the old one's nodes are removed first."""
        with self._lock:
            if self.mirror is not None:
                self.mirror.remove()
            self.mirror = SceneMirror(self.server, description, ground_rgba=scenery.GROUND_RGBA)
            self.mirror.build()
            self._actions, self._tasks = tuple(actions), tuple(tasks)
            self._state = None
            for panel in self.panels:
                panel.show_scene(description)
        if not self.read_only:
            self._action_menu.options = self._actions
            self._action_menu.value = self._actions[0]
            self._task_menu.options = self._tasks
            self._task_menu.value = description.task

    def wants_state(self) -> bool:
        """False while the last published state has not been pushed yet: a loop that ticks
        faster than PUSH_HZ need not build states nobody will see."""
        return self._taken

    def publish(self, state: ViewState) -> None:
        """Hand the viewer the latest state; the push thread sends what changed."""
        self._state = state
        self._taken = False
        self._published.set()

    def notify(self, client_id: int | None, title: str, body: str) -> None:
        clients = self.server.get_clients()
        targets = [clients[client_id]] if client_id in clients else list(clients.values())
        for client in targets:
            client.add_notification(title, body, auto_close_seconds=6.0, color="yellow")

    def clients(self) -> int:
        return len(self.server.get_clients())

    def close(self) -> None:
        self._running = False
        self._thread.join(timeout=2.0)
        with contextlib.redirect_stdout(sys.stderr):
            self.server.stop()
            time.sleep(0.05)  # the server thread says goodbye on stdout

    # ------------------------------------------------------------------ pushing

    def _push_loop(self) -> None:
        period = 1.0 / PUSH_HZ
        pushed_at = -period
        last = None
        while self._running:
            self._published.wait(timeout=period)
            self._published.clear()
            time.sleep(max(0.0, pushed_at + period - time.perf_counter()))
            state = self._state
            self._taken = True
            if state is not None and state is not last:
                last = state
                pushed_at = time.perf_counter()
                with self._lock:
                    if self.mirror is not None:
                        self.mirror.update(state.snapshot, state.appearance)
                    for panel in self.panels:
                        panel.update(state)
                self.push_count += 1
                if state.echo:
                    self._ask_echo(state.echo)

    def _ask_echo(self, received: tuple[float, ...]) -> None:
        """Ask the seat's holder to echo the state just pushed, on a thread of its own, one
        echo at a time: a request stamped with the push's number goes after the state on the
        same websocket (viser's localStorage read: the page answers it once it has read every
        message before it), and each input's round trip is from its arrival at the server to
        that answer. A client that does not answer (a headless probe) gives no figure."""
        holder = self.seat.holder if self.seat is not None else None
        client = self.server.get_clients().get(holder) if holder is not None else None
        if client is None or not self._echoing.acquire(blocking=False):
            return
        stamp = f"testbed-echo-{self.push_count}"

        def echo() -> None:
            try:
                client.local_storage.get_item(stamp, timeout=ECHO_TIMEOUT)
                now = time.perf_counter()
                self.round_trips.extend((now, now - t) for t in received)
            except Exception:  # noqa: BLE001 - gone, or no answer: no figure, nothing else changes
                pass
            finally:
                self._echoing.release()

        threading.Thread(target=echo, name="viewer-echo", daemon=True).start()

    # ------------------------------------------------------------------ controls

    def _build_controls(self) -> None:
        gui = self.server.gui
        with gui.add_folder("Controls", order=90.0):
            play, pause, step, reset = (gui.add_button(t) for t in ("Play", "Pause", "Step", "Reset"))
            play.on_click(lambda e: self.request(Play(client_id=e.client_id), "Play"))
            pause.on_click(lambda e: self.request(Pause(client_id=e.client_id), "Pause"))
            step.on_click(lambda e: self.request(StepOnce(client_id=e.client_id), "Step"))
            reset.on_click(lambda e: self.request(Reset(client_id=e.client_id), "Reset"))
            self._task_menu = gui.add_dropdown("Task", options=("tabletop",), initial_value="tabletop")
            self._task_menu.on_update(lambda e: self._choose_task(e))
            self._speed = gui.add_slider("Speed", min=SPEED_RANGE[0], max=SPEED_RANGE[1], step=0.1,
                                         initial_value=1.0)
            self._speed.on_update(lambda e: self.request_speed(self._speed.value, e.client_id))
            self._action_menu = gui.add_dropdown("Next human action", options=("stop",), initial_value="stop")
            do = gui.add_button("Do action")
            do.on_click(lambda e: self.request_action(self._action_menu.value, e.client_id))
            approve, reject = gui.add_button("Approve assist"), gui.add_button("Reject assist")
            approve.on_click(lambda e: self.request(ApproveAssist(client_id=e.client_id), "Approving the arm's move"))
            reject.on_click(lambda e: self.request(RejectAssist(client_id=e.client_id), "Rejecting the arm's move"))

    def request(self, command: Command, what: str) -> bool:
        """Queue a browser's command if that browser may send it (checked here, on the
        server, for every command); else tell that browser why not."""
        seat = self.seat
        if seat is None:
            self.notify(command.client_id, "Watching only", "this viewer is read-only")
            return False
        if isinstance(command, TakeSeat):
            refusal = seat.take(command.client_id) if command.client_id is not None else None
        elif isinstance(command, HandBack):
            refusal = seat.check(command.client_id, what)
            if refusal is None and not seat.hand_back(command.client_id):
                self.notify(command.client_id, "Not in the seat", "this browser does not hold the seat")
                return False
        elif isinstance(command, DRIVING):
            refusal = seat.check_driver(command.client_id, what)
        else:
            refusal = seat.check(command.client_id, what)
        if refusal is not None:
            self.notify(command.client_id, refusal.title, refusal.body)
            return False
        self._put(command)
        return True

    def _client_left(self, client) -> None:
        if self.seat is not None and self.seat.leave(client.client_id):
            self._put(HandBack())  # the person left: the scripts drive again

    def _choose_task(self, event) -> None:
        if self.seat is not None and (refusal := self.seat.check(event.client_id, "Choosing the task")):
            self.notify(event.client_id, refusal.title, refusal.body)
            return
        task = self._task_menu.value
        if self.mirror is not None and task == self.mirror.description.task:
            return
        if self._tasks and task not in self._tasks:
            self.notify(event.client_id, "Unknown task", f"{task!r} is not one of {', '.join(self._tasks)}")
            return
        self._put(ChooseTask(task, client_id=event.client_id))

    def request_speed(self, value, client_id: int | None = None) -> bool:
        """Validate a speed from a browser; refuse it with a notification if out of range."""
        try:
            speed = float(value)
        except (TypeError, ValueError):
            speed = float("nan")
        if not SPEED_RANGE[0] <= speed <= SPEED_RANGE[1]:
            self.notify(client_id, "Speed refused", f"{value!r} is outside {SPEED_RANGE[0]}..{SPEED_RANGE[1]}")
            return False
        return self.request(SetSpeed(speed, client_id=client_id), "Changing the speed")

    def request_action(self, action, client_id: int | None = None) -> bool:
        """Validate a human action from a browser; refuse it with a notification if unknown."""
        if not isinstance(action, str) or action not in self._actions:
            self.notify(client_id, "Action refused", f"{action!r} is not an action of this task")
            return False
        return self.request(DoHumanAction(action, client_id=client_id), "Choosing the human's action")

    def send(self, command: Command, what: str = "This control") -> bool:
        """Queue a browser's command for the loop if that browser may send it (panels added
        by later layers use this; the same check as every other control)."""
        return self.request(command, what)

    def _put(self, command: Command) -> None:
        self.commands.put(command)
        self._command_came.set()

    def wait_for_command(self, timeout: float) -> bool:
        """Sleep up to `timeout` seconds, waking as soon as a browser's command is queued (the
        loop then ticks at once: a key press does not wait out the tick)."""
        return self._command_came.wait(timeout)

    def drain(self) -> list[Command]:
        self._command_came.clear()
        out = []
        while True:
            try:
                out.append(self.commands.get_nowait())
            except queue.Empty:
                return out


def _connection_paths(server: viser.ViserServer):
    """A function from a client's id to the path its websocket was opened at (None once it has
    gone), read from the server's own connection. viser keeps its connections in its websocket
    server's `_live_connections` (viser 1.1); a viser without them cannot tell invited browsers
    from watchers, and the viewer will not serve a seat it cannot guard."""
    sockets = getattr(server, "_websock_server", None)
    live = getattr(sockets, "_live_connections", None)
    if not isinstance(live, dict):
        raise RuntimeError(f"viser {viser.__version__} does not expose its websocket connections: the seat's "
                           "token cannot be checked (testbed needs viser 1.1)")

    def path_of(client_id: int) -> str | None:
        connection = live.get(client_id)
        request = getattr(connection, "request", None)
        return getattr(request, "path", None)

    return path_of
