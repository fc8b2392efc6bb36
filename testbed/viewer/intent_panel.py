"""The intention panel: the current MDP state, the learned reward and policy as a diagram."""

from __future__ import annotations

import html

import numpy as np

from testbed.viewer.intent_diagram import HEIGHT, WIDTH, draw
from testbed.viewer.panels import Panel
from testbed.viewer.state import ViewState


class IntentPanel(Panel):
    """Reads `state.extras["intent"]` (from the intention agent)."""

    title = "Intention model"
    order = 25.0  # under the suggestion

    def build(self, gui) -> None:
        self._text = gui.add_markdown("state: -")
        self._image = gui.add_image(np.full((HEIGHT, WIDTH, 3), 250, np.uint8), label="MDP", format="png")
        self._last_text = None
        self._last_key = None

    def update(self, state: ViewState) -> None:
        data = state.extras.get("intent")
        if not data:
            return
        current = data.get("state")
        text = self.describe(data)
        if text != self._last_text:
            self._text.content = text
            self._last_text = text
        key = (data["model"], data["method"], current, data.get("suggested"))
        if key != self._last_key:
            following = data.get("next") or [None] * len(data["numbers"])  # None: no per-state policy
            self._image.image = draw(data["numbers"], data["layers"], following, current, data.get("reward"))
            self._last_key = key

    @staticmethod
    def describe(data: dict) -> str:
        current = data.get("state")
        name = data["states"][current] if current is not None else "not read yet"
        policy = data.get("policy")
        action = (policy[current] if policy else data.get("suggested") or "-") if current is not None else "-"
        what = f"{data['method']} policy" if policy else f"predictor {data.get('predictor', data['method'])}"
        lines = [f"**{html.escape(data['task'])}** · {html.escape(what)} from {data['trials']} "
                 f"{data['source']} demonstrations",
                 f"**state** {html.escape(name)} → **{html.escape(action)}**"]
        if data.get("reward") is not None and current is not None:
            lines.append(f"**reward** R({data['numbers'][current]}) = {data['reward'][current]:+.3f}")
        if data.get("steps"):
            lines.append("**seen** " + " · ".join(html.escape(s[1]) for s in data["steps"]))
        return "  \n".join(lines)
