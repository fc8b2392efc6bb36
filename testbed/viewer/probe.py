"""A headless viser client: connects like a browser and records what the server sends.

For tests and benchmarks: which scene nodes a client was given, the last pose it was told
for each, how many messages and bytes arrived, which buttons and commands it was shown and
which notices. It speaks viser's wire format (a zstd-compressed msgpack header followed by raw
binary buffers). It sends nothing but its first camera pose unless told to press a button,
trigger a command or click the canvas (`click`, `trigger`, `click_scene`), as a browser would;
`path` opens its websocket where a browser given `?websocket=...PATH` would (the seat's).
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field

import msgspec
import viser
import websockets.sync.client
import zstandard


@dataclass
class ProbeRecord:
    nodes: set[str] = field(default_factory=set)
    positions: dict[str, tuple] = field(default_factory=dict)
    orientations: dict[str, tuple] = field(default_factory=dict)
    moved_at: dict[str, float] = field(default_factory=dict)  # node -> when its last pose arrived (perf_counter)
    messages: int = 0
    pose_updates: int = 0  # position or orientation messages for a scene node
    bytes: int = 0
    types: dict[str, int] = field(default_factory=dict)
    buttons: dict[str, str] = field(default_factory=dict)  # label -> uuid
    commands: dict[str, str] = field(default_factory=dict)  # label -> uuid
    notices: list[tuple[str, str]] = field(default_factory=list)  # (title, body)
    texts: dict[str, str] = field(default_factory=dict)  # markdown element uuid -> its content now


class ViserProbe:
    def __init__(self, url: str, path: str = ""):
        ws_url = url.replace("http://", "ws://").rstrip("/") + path
        self._ws = websockets.sync.client.connect(ws_url, subprotocols=[f"viser-v{viser.__version__}"],
                                                  max_size=None, open_timeout=10)
        self.record = ProbeRecord()
        self._lock = threading.Lock()
        self._running = True
        self._zstd = zstandard.ZstdDecompressor()
        self._say_hello()
        self._thread = threading.Thread(target=self._receive, daemon=True)
        self._thread.start()

    def _say_hello(self) -> None:
        """Send a camera pose, as a browser does first: viser registers a client (and will
        send it notifications) only once it has one."""
        from viser import _messages

        camera = _messages.ViewerCameraMessage(
            wxyz=(1.0, 0.0, 0.0, 0.0), position=(0.0, -1.5, 2.3), fov=1.0, near=0.01, far=100.0,
            image_height=480, image_width=640, look_at=(0.0, 0.0, 0.75), up_direction=(0.0, 0.0, 1.0))
        self._send(camera)

    def _send(self, message) -> None:
        self._ws.send(msgspec.msgpack.encode(message.as_serializable_dict()))

    def click(self, label: str) -> None:
        """Press the button labelled `label` (as a browser's click does)."""
        from viser import _messages

        self._send(_messages.GuiUpdateMessage(self._uuid("buttons", label), {"value": True}))

    def trigger(self, label: str) -> None:
        """Trigger the command labelled `label` (its hotkey, or the command palette)."""
        from viser import _messages

        self._send(_messages.CommandTriggerMessage(self._uuid("commands", label)))

    def click_scene(self, origin, direction) -> None:
        """A click on the canvas along the ray from `origin` in `direction` (world frame)."""
        from viser import _messages

        self._send(_messages.ScenePointerMessage("click", tuple(map(float, origin)), tuple(map(float, direction)),
                                                 ((0.5, 0.5),), None))

    def _uuid(self, kind: str, label: str) -> str:
        if not self.wait_for(lambda r: label in getattr(r, kind), timeout=10):
            raise KeyError(f"no {kind[:-1]} {label!r} was shown to this client")
        return getattr(self.snapshot(), kind)[label]

    def _receive(self) -> None:
        while self._running:
            try:
                raw = self._ws.recv(timeout=0.2)
            except TimeoutError:
                continue
            except Exception:  # the server went away
                return
            if isinstance(raw, bytes):
                self._decode(raw)

    def _decode(self, raw: bytes) -> None:
        size = int.from_bytes(raw[0:8], "little")
        compressed = int.from_bytes(raw[8:16], "little")
        arrived = time.perf_counter()
        inner = self._zstd.decompress(raw[16:16 + compressed], max_output_size=size)
        payload = msgspec.msgpack.decode(inner)
        with self._lock:
            rec = self.record
            rec.bytes += len(raw)
            for message in payload.get("messages", ()):
                kind = message.get("type", "?")
                rec.messages += 1
                rec.types[kind] = rec.types.get(kind, 0) + 1
                props = message.get("props") or {}
                if kind == "GuiButtonMessage":
                    rec.buttons[props.get("label")] = message["uuid"]
                elif kind == "RegisterCommandMessage":
                    rec.commands[props.get("label")] = message["uuid"]
                elif kind == "GuiMarkdownMessage":  # viser sends markdown as `_markdown`
                    rec.texts[message["uuid"]] = str(props.get("_markdown", ""))
                elif kind == "GuiUpdateMessage" and "_markdown" in (message.get("updates") or {}):
                    if message["uuid"] in rec.texts:
                        rec.texts[message["uuid"]] = str(message["updates"]["_markdown"])
                elif kind == "NotificationShowMessage":
                    rec.notices.append((str(props.get("title", message.get("title", ""))),
                                        str(props.get("body", message.get("body", "")))))
                name = message.get("name")
                if name is None:
                    continue
                if kind == "RemoveSceneNodeMessage":
                    rec.nodes.discard(name)
                    continue
                if kind.endswith("Message") and "props" in message:
                    rec.nodes.add(name)
                updates = message.get("updates") or {}
                for key, value in (message.items() if kind.startswith("Set") else updates.items()):
                    if key == "position":
                        rec.positions[name] = tuple(value)
                        rec.pose_updates += 1
                        rec.moved_at[name] = arrived
                    elif key == "wxyz":
                        rec.orientations[name] = tuple(value)
                        rec.pose_updates += 1
                        rec.moved_at[name] = arrived

    def snapshot(self) -> ProbeRecord:
        with self._lock:
            r = self.record
            return ProbeRecord(set(r.nodes), dict(r.positions), dict(r.orientations), dict(r.moved_at), r.messages,
                               r.pose_updates, r.bytes, dict(r.types), dict(r.buttons), dict(r.commands),
                               list(r.notices), dict(r.texts))

    def wait_for(self, condition, timeout: float = 10.0) -> bool:
        end = time.perf_counter() + timeout
        while time.perf_counter() < end:
            if condition(self.snapshot()):
                return True
            time.sleep(0.05)
        return False

    def close(self) -> None:
        self._running = False
        try:
            self._ws.close()
        finally:
            self._thread.join(timeout=2.0)


def measure(url: str, clients: int, seconds: float, ready: str = "/scene/robot") -> dict:
    """Connect `clients` probes, wait until each has the scene, then count what arrives in
    `seconds`: pose updates and bytes per second per client."""
    probes = [ViserProbe(url) for _ in range(clients)]
    try:
        loaded = all(p.wait_for(lambda r: ready in r.nodes, timeout=120) for p in probes)
        start = [p.snapshot() for p in probes]
        t0 = time.perf_counter()
        time.sleep(seconds)
        wall = time.perf_counter() - t0
        end = [p.snapshot() for p in probes]
    finally:
        for p in probes:
            p.close()
    ups = [(e.pose_updates - s.pose_updates) / wall for s, e in zip(start, end)]
    nbytes = [(e.bytes - s.bytes) / wall for s, e in zip(start, end)]
    return {"clients": clients, "loaded": loaded, "seconds": round(wall, 2),
            "pose_updates_per_s_per_client": round(sum(ups) / clients, 1),
            "bytes_per_s_per_client": round(sum(nbytes) / clients),
            "bytes_per_s_all_clients": round(sum(nbytes))}


if __name__ == "__main__":  # python -m testbed.viewer.probe URL CLIENTS SECONDS
    import json
    import sys

    print(json.dumps(measure(sys.argv[1], int(sys.argv[2]), float(sys.argv[3]))), flush=True)
