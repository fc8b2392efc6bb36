"""Side panels of the viewer. A panel builds its GUI once and updates it from each `ViewState`.

Later layers add their own (gesture label, MDP state, HBKN utilities, IF and UL plots) with
`Viewer.add_panel`: subclass `Panel`, read what you need from `state.extras`, and only send
to the browser when what you show has changed (the update runs at 30 Hz). A panel that
draws the scene's bodies in their own colours reads them from the scene description, which
`show_scene` hands every panel (again whenever the scene is rebuilt).
"""

from __future__ import annotations

import html
import time

import viser

from testbed.contract.scene import SceneDescription
from testbed.viewer.state import ViewState

WARNING_COLOUR = "#d69e2e"  # the yellow of the corrected command in the IRL paper's Fig. 10


class Panel:
    """`order` places the panel's folder among the others (smaller first): status 10,
    suggestion 20, camera 30, perception 35, assist 40, controls 90."""

    title = "panel"
    order = 50.0

    def build(self, gui: viser.GuiApi) -> None:  # pragma: no cover - interface
        raise NotImplementedError

    def update(self, state: ViewState) -> None:  # pragma: no cover - interface
        raise NotImplementedError

    def show_scene(self, description: SceneDescription) -> None:
        """The scene now shown (its bodies, their visuals and colours); most panels need none of it."""


class StatusPanel(Panel):
    """Task, step, simulated time, frame rate; refreshed at most `rate_hz` times a second."""

    title = "Status"
    order = 10.0

    def __init__(self, rate_hz: float = 5.0):
        self.period = 1.0 / rate_hz

    def build(self, gui) -> None:
        self._text = gui.add_markdown("**starting**")
        self._last = None
        self._sent_at = 0.0

    def update(self, state: ViewState) -> None:
        now = time.perf_counter()
        if now - self._sent_at < self.period:
            return
        s = state.status
        line = (f"**{s.task}** · step {s.step} · t {s.time:.1f} s · {s.fps:.0f} fps · "
                f"{'playing' if s.playing else 'paused'} × {s.speed:g}")
        if s.activity:
            line += f"  \n{s.activity}"
        if s.latency:
            line += f"  \n{s.latency}"
        if line != self._last:
            self._text.content = line
            self._last, self._sent_at = line, now


class CameraPanel(Panel):
    """The overhead camera image, sent as JPEG when a new frame has arrived, at most
    `max_hz` times a wall-clock second (a fast-forwarded loop renders more often)."""

    title = "Overhead camera"
    order = 30.0

    def __init__(self, quality: int = 80, max_hz: float = 10.0):
        self.quality = quality
        self.period = 1.0 / max_hz

    def build(self, gui) -> None:
        import numpy as np

        self._image = gui.add_image(np.zeros((64, 64, 3), np.uint8), label="overhead camera",
                                    format="jpeg", jpeg_quality=self.quality)
        self._seq = -1
        self._sent_at = 0.0

    def update(self, state: ViewState) -> None:
        now = time.perf_counter()
        if state.camera is not None and state.camera_seq != self._seq and now - self._sent_at >= self.period:
            self._image.image = state.camera  # a new array each frame, never mutated in place
            self._seq, self._sent_at = state.camera_seq, now


class SuggestionPanel(Panel):
    title = "Suggestion"
    order = 20.0

    def build(self, gui) -> None:
        self._html = gui.add_html(self._render(None))
        self._last = None

    @staticmethod
    def _render(suggestion) -> str:
        if suggestion is None:
            return "<div id='suggestion'><b>Suggestion:</b> <i>none yet</i></div>"
        text = html.escape(suggestion.text)
        style = f" style='color:{WARNING_COLOUR};font-weight:bold'" if suggestion.correction else ""
        note = " (correction of a wrong step)" if suggestion.correction else ""
        source = f"<div style='opacity:0.6;font-size:0.85em'>{html.escape(suggestion.source)}</div>" \
            if suggestion.source else ""
        return f"<div id='suggestion'><b>Suggestion:</b> <span{style}>{text}</span>{note}{source}</div>"

    def update(self, state: ViewState) -> None:
        if state.suggestion != self._last:
            self._html.content = self._render(state.suggestion)
            self._last = state.suggestion


class AssistPanel(Panel):
    """Shows the robot assist waiting for approval (the buttons are in the controls)."""

    title = "Robot assist"
    order = 40.0

    def build(self, gui) -> None:
        self._text = gui.add_markdown("Robot assist: none")
        self._last = None

    def update(self, state: ViewState) -> None:
        text = f"Robot assist: **{state.assist}**" if state.assist else "Robot assist: none"
        if text != self._last:
            self._text.content = text
            self._last = text
