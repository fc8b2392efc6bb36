"""The viewer in a real headless Chromium (Debian's chromium, installed by `make test`): the
3D canvas shows the table and the props, and the suggestion panel is on the page."""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync",
         # WebGL without a GPU: SwiftShader, which newer Chromium only enables when asked
         "--enable-unsafe-swiftshader", "--use-angle=swiftshader"]


@contextlib.contextmanager
def serving(*args):
    """`testbed ARGS --port 0` in a subprocess; yields the URL it prints."""
    proc = subprocess.Popen([sys.executable, "-m", "testbed.cli", *args, "--port", "0"], stderr=subprocess.PIPE,
                            text=True)
    try:
        url = None
        for line in proc.stderr:
            match = re.search(r"serving \S+ at (http://\S+)", line)
            if match:
                url = match.group(1)
                break
        assert url, f"testbed {args[0]} did not print its URL"
        yield url
    finally:
        proc.terminate()
        proc.wait(timeout=30)


@pytest.fixture
def served_view():
    with serving("view", "--task", "cube_stacking", "--steps", "200000") as url:
        yield url


def test_the_browser_shows_the_scene_and_the_suggestion_panel(served_view, tmp_path):
    from playwright.sync_api import sync_playwright

    assert os.path.exists(CHROMIUM), "Debian's chromium is missing: `make test` installs it"
    shot = tmp_path / "viewer.png"
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        try:
            page = browser.new_page(viewport={"width": 1200, "height": 800})
            page.goto(served_view)
            page.wait_for_selector("canvas", timeout=60_000)
            page.wait_for_function("document.body.innerText.includes('Suggestion')", timeout=60_000)
            time.sleep(4.0)  # let the meshes arrive and a few frames render
            page.screenshot(path=str(shot))
            text = page.inner_text("body")
        finally:
            browser.close()
    assert "Suggestion" in text and "cube_stacking" in text
    import cv2

    image = cv2.imread(str(shot))[:, :, ::-1].astype(int)
    scene = image[:, :850]  # the 3D canvas, left of the control panel
    r, g, b = scene[..., 0], scene[..., 1], scene[..., 2]
    blue = (b > r + 60) & (b > g + 40)
    red = (r > g + 80) & (r > b + 80)
    green = (g > r + 50) & (g > b + 30)
    for name, mask in (("blue cube", blue), ("red cube", red), ("green cube", green)):
        assert mask.sum() > 15, f"no {name} pixels in the canvas"
    assert scene.std() > 20, "the canvas is blank"
    greys = np.abs(r - g) + np.abs(g - b) < 25
    assert greys.mean() > 0.3  # the table top and the floor


def test_fig10_suggestions_appear_live_in_the_browser():
    """`testbed run` with the Fig. 10 script: the suggestion panel shows, from the camera
    frames, place blue, place green, remove red in the warning yellow, place green, place red,
    stop, in that order."""
    from playwright.sync_api import sync_playwright

    scenario = "tasks/cube_stacking/scenarios/fig10.yaml"
    seen: list[tuple[str, bool]] = []
    with serving("run", "--scenario", scenario) as url, sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        try:
            page = browser.new_page()
            page.goto(url)
            page.wait_for_selector("#suggestion", timeout=60_000)
            deadline = time.time() + 400
            while time.time() < deadline:
                shown = page.evaluate("""() => {
                    const span = document.querySelector('#suggestion span');
                    return span ? [span.innerText, span.getAttribute('style') || ''] : null; }""")
                if shown is not None:
                    item = (shown[0].strip(), "d69e2e" in shown[1].lower())
                    if not seen or seen[-1] != item:
                        seen.append(item)
                    if item[0].startswith("stop"):
                        break
                time.sleep(0.2)
        finally:
            browser.close()
    assert seen == [("place the blue cube", False), ("place the green cube", False), ("remove the red cube", True),
                    ("place the green cube", False), ("place the red cube", False),
                    ("stop: the stack is done", False)], seen
