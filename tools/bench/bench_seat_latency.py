"""Benchmark the seat's latency on loopback: a person's key press to the hand's motion reaching
the browsers, with no watchers and with ten, side by side in one run (issue 21).

The server is the real thing: `testbed view --task cube_stacking` in its own process, with the
camera, perception and the intention model in its loop. The browsers are headless viser
probes (`testbed/viewer/probe.py`) speaking the browser's websocket protocol in this process:
one on the `seat:` address takes the seat and presses J and L in turn (a 2 cm step of the
palm), each press only once the palm has been still for a while; the others watch on the
plain address. For each press and each client: the time from sending the press to the first
pose of the palm arriving at that client (both on this machine's monotonic clock). The
server's own figures (input to motion, frame to suggestion: `app/latency.py`) come from its
`--json` summary.

With `--browser` the holder is a real headless Chromium on the `seat:` address pressing the
keys: the watchers still time the palm's first pose, and the holder's own figure is the
server's echo (`input_to_browser`: the round trip from a press's arrival to the page answering
a request sent right after the state that shows it).

    python tools/bench/bench_seat_latency.py [--presses 30] [--watchers 10] [--browser]
"""

from __future__ import annotations

import argparse
import json
import re
import signal
import subprocess
import sys
import time

import numpy as np

from testbed.machine import describe_machine
from testbed.viewer.probe import ViserProbe

STILL = 0.4  # seconds without a palm update before a press
TIMEOUT = 5.0  # seconds a client may take to see a press


def start_server(task: str) -> tuple[subprocess.Popen, str, str]:
    proc = subprocess.Popen([sys.executable, "-m", "testbed.cli", "view", "--task", task, "--port", "0", "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    url = seat = None
    end = time.perf_counter() + 180
    while (url is None or seat is None) and time.perf_counter() < end:
        line = proc.stderr.readline()
        if not line:
            break
        if m := re.search(r"serving \S+ at (\S+)", line):
            url = m.group(1)
        if line.startswith("seat: "):
            seat = line.split(" ", 1)[1].strip()
    if url is None or seat is None:
        proc.kill()
        raise RuntimeError("the server printed no viewer and seat address")
    return proc, url, seat


def stop_server(proc: subprocess.Popen) -> dict:
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=60)
    return json.loads(out.strip().splitlines()[-1])


def summary(values: list[float]) -> dict:
    if not values:
        return {"n": 0}
    v = np.array(values) * 1e3
    return {"n": int(v.size), "p50_ms": round(float(np.percentile(v, 50)), 1),
            "p95_ms": round(float(np.percentile(v, 95)), 1), "max_ms": round(float(v.max()), 1)}


def press_round(holder: ViserProbe, watchers: list[ViserProbe], palm: str, presses: int) -> dict:
    """`presses` presses of J and L in turn; each client's time to see the palm move."""
    held, watched, missed = [], [], 0
    clients = [holder] + watchers
    for k in range(presses):
        end = time.perf_counter() + 10
        while time.perf_counter() < end and time.perf_counter() - holder.snapshot().moved_at.get(palm, 0) < STILL:
            time.sleep(0.02)
        sent = time.perf_counter()
        holder.trigger("Hand: left" if k % 2 == 0 else "Hand: right")
        for i, client in enumerate(clients):
            if client.wait_for(lambda r: r.moved_at.get(palm, 0) > sent, timeout=TIMEOUT):
                (held if i == 0 else watched).append(client.snapshot().moved_at[palm] - sent)
            else:
                missed += 1
    return {"holder": summary(held), "watchers": summary(watched), "missed": missed,
            "holder_ms": sorted(round(v * 1e3, 1) for v in held)}


FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]


class BrowserHolder:
    """The seat's holder as a real page: takes the seat and presses keys in headless Chromium;
    a probe on the seat's own websocket path is not needed (the page is the holder)."""

    def __init__(self, seat: str):
        import shutil

        from playwright.sync_api import sync_playwright

        self._pw = sync_playwright().start()
        self._browser = self._pw.chromium.launch(executable_path=shutil.which("chromium") or "/usr/bin/chromium",
                                                 args=FLAGS, headless=True)
        self.page = self._browser.new_page(viewport={"width": 960, "height": 640})
        self.page.goto(seat)
        self.page.wait_for_selector("#suggestion", timeout=120_000)
        self.page.get_by_role("button", name="Take the seat").click()

    def press(self, key: str) -> None:
        self.page.keyboard.press(key)

    def close(self) -> None:
        self._browser.close()
        self._pw.stop()


def browser_round(holder: BrowserHolder, watchers: list[ViserProbe], palm: str, presses: int) -> dict:
    """`presses` presses of J and L in turn by the page; each watcher's time to see the palm move."""
    watched, missed = [], 0
    for k in range(presses):
        end = time.perf_counter() + 10
        while time.perf_counter() < end and time.perf_counter() - watchers[0].snapshot().moved_at.get(palm, 0) < STILL:
            time.sleep(0.02)
        sent = time.perf_counter()
        holder.press("j" if k % 2 == 0 else "l")
        for client in watchers:
            if client.wait_for(lambda r: r.moved_at.get(palm, 0) > sent, timeout=TIMEOUT):
                watched.append(client.snapshot().moved_at[palm] - sent)
            else:
                missed += 1
    return {"watchers": summary(watched), "missed": missed}


def run_browser(task: str, presses: int, watchers: int) -> dict:
    proc, url, seat = start_server(task)
    probes: list[ViserProbe] = []
    holder = None
    try:
        probes = [ViserProbe(url) for _ in range(watchers)]
        palm = "/scene/hand_right/palm"
        if not all(p.wait_for(lambda r: palm in r.nodes, timeout=120) for p in probes):
            raise RuntimeError("a watcher did not load the scene")
        holder = BrowserHolder(seat)
        time.sleep(2.0)
        rounds = browser_round(holder, probes, palm, presses)
    finally:
        if holder is not None:
            holder.close()
        for p in probes:
            p.close()
        server = stop_server(proc)
    return {"benchmark": "seat_latency", "holder": "headless chromium", "machine": describe_machine(), "task": task,
            "presses": presses, "watchers": watchers, "input_to_watchers": rounds, "server": server.get("latency"),
            "goal": "input to visible motion p95 < 100 ms with ten watchers"}


def run(task: str, presses: int, watchers: int) -> dict:
    proc, url, seat = start_server(task)
    path = seat.split("websocket=", 1)[1]
    path = path[path.index("/", len("ws://")):]
    probes: list[ViserProbe] = []
    try:
        holder = ViserProbe(url, path)
        probes.append(holder)
        if not holder.wait_for(lambda r: "Take the seat" in r.commands and any("palm" in n for n in r.nodes), 120):
            raise RuntimeError("the seat's page did not load")
        holder.trigger("Take the seat")
        holder.trigger("Hand: left")  # find the palm that moves: the working hand's
        holder.wait_for(lambda r: any("palm" in n for n in r.moved_at), timeout=TIMEOUT)
        time.sleep(1.0)
        palm = max((n for n in holder.snapshot().moved_at if n.rsplit("/", 1)[-1] == "palm"),
                   key=lambda n: holder.snapshot().moved_at[n])
        rounds = {"watchers_0": press_round(holder, [], palm, presses)}
        probes += [ViserProbe(url) for _ in range(watchers)]
        if not all(p.wait_for(lambda r: palm in r.nodes, timeout=120) for p in probes[1:]):
            raise RuntimeError("a watcher did not load the scene")
        rounds[f"watchers_{watchers}"] = press_round(holder, probes[1:], palm, presses)
    finally:
        for p in probes:
            p.close()
        server = stop_server(proc)
    key = f"watchers_{watchers}"
    ratio = None
    if rounds["watchers_0"]["holder"].get("n") and rounds[key]["holder"].get("n"):
        ratio = round(rounds[key]["holder"]["p95_ms"] / rounds["watchers_0"]["holder"]["p95_ms"], 2)
    return {"benchmark": "seat_latency", "machine": describe_machine(), "task": task, "presses": presses,
            "palm": palm, "input_to_browser": rounds, "p95_ratio_with_watchers": ratio,
            "server": server.get("latency"), "goal": "input to visible motion p95 < 100 ms with ten watchers"}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", default="cube_stacking")
    p.add_argument("--presses", type=int, default=30)
    p.add_argument("--watchers", type=int, default=10)
    p.add_argument("--browser", action="store_true", help="the holder is a headless Chromium pressing the keys")
    args = p.parse_args()
    bench = run_browser if args.browser else run
    print(json.dumps(bench(args.task, args.presses, max(1, args.watchers) if args.browser else args.watchers),
                     indent=2), flush=True)


if __name__ == "__main__":
    main()
