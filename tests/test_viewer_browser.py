"""The viewer in a real headless Chromium (Debian's chromium, installed by `make test`): the
3D canvas shows the cubes, the hands and the arm where the scene puts them, lit so that they
read (shading, shadows, a ground that is not white), and the suggestion panel is on the page."""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import subprocess
import sys
import textwrap
import threading
import time

import cv2
import numpy as np
import pytest

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync",
         # WebGL without a GPU: SwiftShader, which newer Chromium only enables when asked
         "--enable-unsafe-swiftshader", "--use-angle=swiftshader"]


@contextlib.contextmanager
def serving(*args, seat: bool = False):
    """`testbed ARGS --port 0` in a subprocess; yields the URL it prints (and, with `seat`,
    the `seat:` address too). The rest of its stderr is read on as it comes (a full pipe would
    stall the server) and, should the server die, is in the failure's message."""
    proc = subprocess.Popen([sys.executable, "-m", "testbed.cli", *args, "--port", "0"], stderr=subprocess.PIPE,
                            text=True)
    lines: list[str] = []
    try:
        url = None
        for line in proc.stderr:
            lines.append(line)
            match = re.search(r"serving \S+ at (http://\S+)", line)
            if match:
                url = match.group(1)
            if url and (not seat or line.startswith("seat: ")):
                seat_address = line.removeprefix("seat: ").strip() if seat else None
                break
        assert url, f"testbed {args[0]} did not print its URL: {''.join(lines)[-3000:]}"
        reader = threading.Thread(target=lambda: lines.extend(proc.stderr), daemon=True)
        reader.start()
        yield (url, seat_address) if seat else url
        assert proc.poll() is None, f"testbed {args[0]} died (exit {proc.returncode}): {''.join(lines)[-3000:]}"
    finally:
        proc.terminate()
        proc.wait(timeout=30)


@pytest.fixture
def served_view():
    with serving("view", "--task", "cube_stacking", "--steps", "200000") as url:
        yield url


def _luma(pixels: np.ndarray) -> np.ndarray:
    return pixels[..., :3] @ np.array([0.299, 0.587, 0.114])


def _disc(image: np.ndarray, centre, radius: float) -> np.ndarray:
    """The pixels (N x 3) of `image` within `radius` of `centre` (column, row)."""
    rows, cols = np.mgrid[:image.shape[0], :image.shape[1]]
    inside = (cols - centre[0]) ** 2 + (rows - centre[1]) ** 2 <= radius ** 2
    return image[inside]


PANEL_WIDTH = 350  # px: viser's control panel floats over the right of the canvas
COLOUR_MASKS = {
    "blue": lambda r, g, b: (b > r + 60) & (b > g + 40),
    "red": lambda r, g, b: (r > g + 80) & (r > b + 80),
    "green": lambda r, g, b: (g > r + 50) & (g > b + 30),
    "skin": lambda r, g, b: (r > 120) & (r > g + 15) & (g > b + 5),
    "arm": lambda r, g, b: np.minimum(np.minimum(r, g), b) > 150,  # the Panda's white shells
}

#: What a person checks, each as (measure, "min" or "max", threshold): values in pixels,
#: counts of pixels or luma differences (0-255). See `_measure`.
CHECKS = {
    **{f"{c} cube pixels at its place": ("min", 40) for c in ("blue", "green", "red")},
    **{f"{c} cube centre off its place (px)": ("max", 8.0) for c in ("blue", "green", "red")},
    **{f"{side} hand skin pixels at its palm": ("min", 40) for side in ("right", "left")},
    "arm pixels at its links": ("min", 60),
    "cube top brighter than its front (min over cubes)": ("min", 10.0),
    "ground luma": ("max", 170.0),
    "table top luma above the ground's": ("min", 25.0),
    "floor luma, lit above the table's shadow": ("min", 15.0),
    "canvas pixel std": ("min", 20.0),
}


def _scene_points() -> dict:
    """Where the scene puts things: the settled world of `testbed view --task cube_stacking`."""
    from testbed.sim.world import World

    with World.build("cube_stacking", seed=0) as world:
        snap = world.snapshot()
        table = world.task.table.height
        cubes = {c: np.array(snap.bodies[f"cube_{c}"].pose.position) for c in ("blue", "green", "red")}
        return {
            "cubes": cubes,
            "palms": {s: np.array(snap.bodies[f"hand_{s}"].links["palm"].position) for s in ("right", "left")},
            "arm": [np.array(snap.bodies["robot"].links[f"panda_link{k}"].position) for k in (3, 5, 7)],
            "ground": np.array([-0.9, -0.6, 0.0]),  # floor in front of the table, lit
            "table_top": np.array([-0.4, 0.1, table]),
            "under_table": np.array([0.3, -0.15, 0.0]),  # floor in the table's shadow
        }


def _measure(image: np.ndarray, points: dict, width: int, height: int) -> dict[str, float]:
    """The CHECKS' measures on a screenshot (H x W x 3 RGB int), given the scene's points."""
    from testbed.viewer.scenery import initial_view_pixels

    def px(point) -> np.ndarray:
        return initial_view_pixels(point, width, height)[0]

    def count(mask: str, point, radius: float) -> int:
        pixels = _disc(image, px(point), radius)
        return int(COLOUR_MASKS[mask](pixels[:, 0], pixels[:, 1], pixels[:, 2]).sum())

    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    out: dict[str, float] = {}
    tops, fronts = [], []
    for colour, centre in points["cubes"].items():
        out[f"{colour} cube pixels at its place"] = count(colour, centre, 12)
        rows, cols = np.nonzero(COLOUR_MASKS[colour](r, g, b))
        where = px(centre)
        near = np.hypot(cols - where[0], rows - where[1]) < 30
        out[f"{colour} cube centre off its place (px)"] = (
            float(np.hypot(cols[near].mean() - where[0], rows[near].mean() - where[1])) if near.any() else np.inf)
        tops.append(_disc(image, px(centre + [0, 0, 0.025]), 2.5).max(axis=1).mean())
        fronts.append(_disc(image, px(centre + [0, -0.025, 0]), 2.5).max(axis=1).mean())
    out["cube top brighter than its front (min over cubes)"] = float(min(t - f for t, f in zip(tops, fronts)))
    for side, palm in points["palms"].items():
        out[f"{side} hand skin pixels at its palm"] = count("skin", palm, 14)
    out["arm pixels at its links"] = min(count("arm", link, 12) for link in points["arm"])
    ground = float(_luma(_disc(image, px(points["ground"]), 10)).mean())
    out["ground luma"] = ground
    out["table top luma above the ground's"] = float(_luma(_disc(image, px(points["table_top"]), 10)).mean()) - ground
    shade = float(_luma(_disc(image, px(points["under_table"]), 8)).mean())
    out["floor luma, lit above the table's shadow"] = ground - shade
    out["canvas pixel std"] = float(image[:, :width - PANEL_WIDTH].std())
    return out


def _failing(measured: dict[str, float]) -> list[str]:
    return [f"{name}: {measured[name]:.1f}, wanted {'>=' if op == 'min' else '<='} {limit}"
            for name, (op, limit) in CHECKS.items()
            if not (measured[name] >= limit if op == "min" else measured[name] <= limit)]


def test_the_browser_shows_the_scene_where_the_scene_puts_it(served_view, tmp_path):
    """A person's checks on the 3D canvas: each cube in its own colour where the world has
    it, both hands in skin tone at their palms, the white arm at its links, the cubes shaded
    (tops lit, fronts darker), a ground that is not white, the table standing out from it and
    the table's shadow on the floor. Screenshots are taken until every check holds (the
    meshes arrive over a few seconds), for at most a minute."""
    from playwright.sync_api import sync_playwright

    assert os.path.exists(CHROMIUM), "Debian's chromium is missing: `make test` installs it"
    points = _scene_points()
    shot = tmp_path / "viewer.png"
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        try:
            page = browser.new_page(viewport={"width": 1200, "height": 800})
            page.goto(served_view)
            page.wait_for_selector("canvas", timeout=60_000)
            page.wait_for_function("document.body.innerText.includes('Suggestion')", timeout=60_000)
            box = page.eval_on_selector("canvas", "c => { const r = c.getBoundingClientRect();"
                                                  " return [r.left, r.top, r.width, r.height]; }")
            assert box[:2] == [0, 0], f"the canvas is not at the page's corner: {box}"
            deadline = time.time() + 60
            while True:
                time.sleep(2.0)
                page.screenshot(path=str(shot))
                image = cv2.imread(str(shot))[:, :, ::-1].astype(int)
                canvas = image[:int(box[3]), :int(box[2])]
                measured = _measure(canvas, points, int(box[2]), int(box[3]))
                if not _failing(measured) or time.time() > deadline:
                    break
            text = page.inner_text("body")
        finally:
            browser.close()
    print("browser checks:", {name: round(value, 1) for name, value in measured.items()})
    assert "Suggestion" in text and "cube_stacking" in text
    assert not _failing(measured), f"{_failing(measured)} (screenshot {shot})"


def test_fig10_suggestions_appear_live_in_the_browser():
    """`testbed run` with the Fig. 10 script: the suggestion panel shows, from the camera
    frames, place blue, place green, remove red in the warning yellow, place green, place red,
    stop, in that order. The script starts with the server, not with the browser, and is
    replayed when it ends; a browser that opens after the first suggestion has gone (the scene
    runs about real time) watches the next replay, so the whole of one pass is looked for."""
    from playwright.sync_api import sync_playwright

    scenario = "tasks/cube_stacking/scenarios/fig10.yaml"
    expected = [("place the blue cube", False), ("place the green cube", False), ("remove the red cube", True),
                ("place the green cube", False), ("place the red cube", False), ("stop: the stack is done", False)]
    seen: list[tuple[str, bool]] = []

    def one_whole_pass() -> bool:
        return any(seen[k:k + len(expected)] == expected for k in range(len(seen)))

    with serving("run", "--scenario", scenario) as url, sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        try:
            page = browser.new_page()
            page.goto(url)
            page.wait_for_selector("#suggestion", timeout=60_000)
            deadline = time.time() + 400
            while time.time() < deadline and not one_whole_pass():
                shown = page.evaluate("""() => {
                    const span = document.querySelector('#suggestion span');
                    return span ? [span.innerText, span.getAttribute('style') || ''] : null; }""")
                if shown is not None:
                    item = (shown[0].strip(), "d69e2e" in shown[1].lower())
                    if not seen or seen[-1] != item:
                        seen.append(item)
                time.sleep(0.2)
        finally:
            browser.close()
    assert one_whole_pass(), seen


def test_a_predictor_written_outside_the_package_is_checked_evaluated_and_served_live(tmp_path):
    """Nothing of testbed/ touched: a file in a temporary folder passes the interface checker,
    gets leaderboard rows from `testbed evaluate`, and suggests in the browser's scene (its name
    on the suggestion's source line)."""
    from playwright.sync_api import sync_playwright
    from test_predict import (
        MINE,  # a predictor class in a file of its own, no part of testbed/
    )

    from testbed.intent.task_model import model_of
    from testbed.predict.check import check_predictor
    from testbed.predict.loading import load_predictor
    from testbed.tasks.loader import load_task

    (tmp_path / "follower.py").write_text(textwrap.dedent(MINE))
    spec = f"{tmp_path / 'follower.py'}:PlanFollower"
    assert check_predictor(load_predictor(spec).make, model_of(load_task("cube_stacking"))) == []
    evaluated = subprocess.run([sys.executable, "-m", "testbed.cli", "evaluate", "--predictors", spec, "--tasks",
                                "cube_stacking", "--folds", "2", "--backend", "serial", "--out", str(tmp_path / "ev"),
                                "--json"], capture_output=True, text=True, timeout=300)
    assert evaluated.returncode == 0, evaluated.stderr
    rows = [r for r in json.loads(evaluated.stdout)["leaderboard"] if r["predictor"] == "plan_follower"]
    assert rows and all(r["top1"]["value"] > 0.8 and not r.get("error") for r in rows)
    shown = None
    with serving("view", "--task", "cube_stacking", "--predictor", spec, "--steps", "200000") as url, \
            sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        try:
            page = browser.new_page()
            page.goto(url)
            page.wait_for_selector("#suggestion", timeout=60_000)
            deadline = time.time() + 120
            while time.time() < deadline:
                shown = page.inner_text("#suggestion")
                if "plan_follower" in shown:
                    break
                time.sleep(0.5)
        finally:
            browser.close()
    assert shown is not None and "plan_follower" in shown and "place the blue cube" in shown, shown


def _seat_plan() -> dict:
    """What the seat test needs of the scene, from a world built as `testbed view` builds it:
    where each cube's top and the stack's place are (to click them where the viewer's initial
    camera shows them), and the heights that say how many presses of F bring the palm down."""
    from testbed.sim.human import APPROACH_HEIGHT
    from testbed.sim.world import POINT_CLEARANCE, World

    with World.build("cube_stacking", seed=0) as world:
        table = world.task.table.height
        plan = {"cubes": {}, "table": table, "clearance": POINT_CLEARANCE, "approach": APPROACH_HEIGHT,
                "place": np.array([*world.task.places["stack"], table]),
                "rest": np.array([*world.task.human.rest[world.human.working_side][:2], table])}
        for colour in ("blue", "red"):
            cube = world.props[f"cube_{colour}"]
            lo, hi = cube.aabb()
            grasp_z = world.human.approach(cube)[2] - APPROACH_HEIGHT
            plan["cubes"][colour] = {"top": np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, hi[2]]),
                                     "grasp_z": grasp_z, "palm_over_bottom": grasp_z - lo[2],
                                     "height": hi[2] - lo[2]}
        return plan


def test_a_person_in_the_seat_stacks_cubes_with_keys_and_clicks_and_a_watcher_is_refused(tmp_path):
    """The issue's person, in a real headless Chromium: opens the `seat:` address that
    `testbed view` printed, takes the seat, and does cube stacking's first two steps with clicks
    on the canvas (where the viewer's fixed initial camera shows each cube) and keys alone: F to
    come down, 1 to close into Grip, R to rise, 0 to open. The suggestion follows Fig. 10's:
    place green after blue, then remove red, in the warning colour. A second browser, on the
    plain address, is refused the seat and every button."""
    from playwright.sync_api import sync_playwright

    from testbed.viewer.scenery import initial_view_pixels

    plan = _seat_plan()
    width, height, step = 960, 640, 0.01  # the viewer's STEP_Z (a small page: software WebGL is slow)
    log: list = []  # (wall s, the seat's status, the suggestion) at each arrival, for a failure's message
    started = time.time()

    def canvas_point(point) -> tuple[float, float]:
        col, row = initial_view_pixels(np.asarray(point, float), width, height)[0]
        return float(col), float(row)

    def suggestion(page) -> tuple[str, bool] | None:
        shown = page.evaluate("""() => { const span = document.querySelector('#suggestion span');
            return span ? [span.innerText, span.getAttribute('style') || ''] : null; }""")
        return None if shown is None else (shown[0].strip(), "d69e2e" in shown[1].lower())

    def seat_status(page) -> str:
        return page.evaluate("() => { const e = document.querySelector('#seat-status'); return e ? e.innerText : ''; }")

    def wait_for(page, text: str, timeout: float = 60.0) -> bool:
        """Until the seat's status line says `text` (read from its own element: the whole
        page's text takes the browser too long to gather for a person's pace)."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            if text in seat_status(page):
                return True
            time.sleep(0.03)
        return False

    def arrived(page) -> None:
        """Wait until the seat's status has said the palm moves and then that it is still (the
        scene may run slower than real time on a loaded machine), and go on at once: an open
        hand kept still for 1.2 s after work is a stop, a step of its own."""
        wait_for(page, "palm moving", 1.0)
        assert wait_for(page, "palm still"), seat_status(page)
        log.append((round(time.time() - started, 1), seat_status(page).replace("\n", " | "), suggestion(page)))

    def press(page, key: str, times: int = 1) -> None:
        for _ in range(times):
            page.keyboard.press(key)
        arrived(page)

    def click(page, point) -> None:
        page.mouse.click(*canvas_point(point))
        arrived(page)

    # a fifth of real time: a browser on a loaded 2-core machine takes seconds between keys,
    # and an open hand still for 1.2 s of the scene's time after work would be a stop
    with serving("view", "--task", "cube_stacking", "--steps", "2000000", "--speed", "0.2", "--record", str(tmp_path),
                 seat=True) as (url, seat), \
            sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        try:
            person = browser.new_page(viewport={"width": width, "height": height})
            person.goto(seat)
            person.wait_for_selector("#suggestion", timeout=60_000)
            watcher = browser.new_page(viewport={"width": width, "height": height})
            watcher.goto(url)
            watcher.wait_for_selector("#suggestion", timeout=60_000)
            for label in ("Take the seat", "Pause", "Approve assist"):
                watcher.get_by_role("button", name=label).click()
            deadline = time.time() + 30
            while "Watching only" not in watcher.inner_text("body") and time.time() < deadline:
                time.sleep(0.2)
            assert "Watching only" in watcher.inner_text("body"), watcher.inner_text("body")[:2000]
            assert "a person drives the hand" not in seat_status(watcher)

            person.get_by_role("button", name="Take the seat").click()
            assert wait_for(person, "a person drives the hand"), seat_status(person)
            seen, stacked = [], 0
            for colour, then in (("blue", plan["cubes"]["red"]["top"]), ("red", plan["rest"])):
                cube = plan["cubes"][colour]
                click(person, cube["top"])  # the palm goes over the cube
                press(person, "f", int(round(plan["approach"] / step)))
                press(person, "1")  # Grip
                assert wait_for(person, f"holding cube_{colour}", 10), seat_status(person)
                press(person, "r", 10)
                click(person, plan["place"])  # over the stack's place, at least POINT_CLEARANCE over it
                top = plan["table"] + stacked * cube["height"]
                palm_now = max(cube["grasp_z"] + 10 * step, top + plan["clearance"])
                palm_down = top + cube["palm_over_bottom"] + 0.004
                press(person, "f", int(round((palm_now - palm_down) / step)))
                before = suggestion(person)
                person.keyboard.press("0")  # open: let go
                assert wait_for(person, f"let go of cube_{colour}", 10), seat_status(person)
                stacked += 1
                # and move on at once, out of the camera's way (to the next cube, or the rest)
                person.mouse.click(*canvas_point(then))
                deadline = time.time() + 30
                while suggestion(person) == before and time.time() < deadline:
                    time.sleep(0.05)
                seen.append(suggestion(person))
                assert wait_for(person, "palm still")
            # README's picture of a person's session: TESTBED_SEAT_SCREENSHOT=docs/seat_session.png
            person.screenshot(path=os.environ.get("TESTBED_SEAT_SCREENSHOT") or str(tmp_path / "seat.png"))
            person.keyboard.press("h")  # hand back: the session ends
            deadline = time.time() + 30
            while "a person drives the hand" in seat_status(person) and time.time() < deadline:
                time.sleep(0.2)
        finally:
            browser.close()
    assert seen == [("place the green cube", False), ("remove the red cube", True)], (seen, log)
    # the session, as the server recorded it: the person's clicks and keys, what perception and the model made of them
    [path] = list((tmp_path / "sessions").glob("cube_stacking-*.jsonl"))
    events = [json.loads(line) for line in path.read_text().splitlines()]
    inputs = [e["input"] for e in events if e["event"] == "input"]
    assert inputs[0] == "TakeSeat" and inputs[-1] == "HandBack", inputs
    assert inputs.count("PointHand") == 6 and "MoveHand" in inputs, inputs  # the clicks and the keys
    shapes = [e["fields"]["gesture"] for e in events if e["event"] == "input" and e["input"] == "ShapeHand"]
    assert shapes == ["Grip", "Empty", "Grip", "Empty"]
    steps = [e["action"] for e in events if e["event"] == "step"]
    # this browser is slow between keys and leaves the open hand still over the red cube for
    # seconds of the scene: a person's pause away from the hand's home, no stop (README: a person
    # in the seat); back at the rest, the stop may come before the hand is handed back
    assert steps in (["place blue", "place red"], ["place blue", "place red", "stop"]), steps
    shown = [(e["text"], e["correction"]) for e in events if e["event"] == "suggestion"]
    assert ("place the green cube", False) in shown and ("remove the red cube", True) in shown, shown
    end = events[-1]
    assert end["event"] == "end" and end["reason"] == "handed back" and end["latency"]["input_to_motion"]["n"] > 0
    echo = end["latency"]["input_to_browser"]  # the page's own echo of the states that showed each move
    assert echo["n"] > 0 and 0 < echo["p50_ms"] <= echo["p95_ms"], end["latency"]
    assert [d["written"] for d in end["demonstrations"]] == [False]  # two steps of the plan: no demonstration
