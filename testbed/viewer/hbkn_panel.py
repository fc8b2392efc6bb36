"""The bear's panel: its HBKN, CBKL, status, live IF and UL plots, and the feedback buttons.

Reads `state.extras["bear"]` (testbed/hbkn/bear_mind.py `BearMind.view`):
- the HBKN of the attended object drawn as an SVG: one column per class (Fig. 2), each node
  with its utility, each edge as an arrow whose width and label are its transition
  probability; the CBKL's nodes are outlined;
- the status (intent / trial behaviours / confused), with a speech bubble while the bear asks
  for more information (UL > U0, or an object it cannot reach);
- the interest factor of every perceived object and of the human, and the uncertainty level
  with the threshold U0, over the last minute, as in the paper's Fig. 7 and Fig. 10; each
  object's line in the object's own colour, read from the scene description (`body_colours`:
  the colour of its largest visual), the human's in HUMAN_COLOUR;
- the recognised behaviours and the bear's own actions, latest last.
Buttons send the human's feedback to the bear (`AgentCommand("bear", ...)`): positive,
negative or right intent for the behaviour chosen in the menu.

The drawing functions are pure (data in, HTML out) so they can be tested without a browser;
the panel sends only what changed, the plots at most PLOT_HZ times a second.
"""

from __future__ import annotations

import html
import math
import time

from testbed.contract.scene import SceneDescription, VisualShape
from testbed.hbkn.constants import BEHAVIOURS, CLASSES, U0
from testbed.viewer.panels import Panel
from testbed.viewer.state import AgentCommand, ViewState

PLOT_HZ = 4.0
HUMAN_COLOUR = "#c05621"  # the human's IF line (her hands and forearms are skin, a poor line colour)
OTHER_COLOURS = ("#2b6cb0", "#2f855a", "#9b2c2c", "#4a5568")  # a series the scene has no colour for
STATUS_COLOURS = {"intent": "#2f855a", "trials": "#2b6cb0", "confused": "#c53030", "asking": "#c53030",
                  "waiting": "#4a5568"}
FEEDBACK = (("Positive", "Pos"), ("Negative", "Neg"), ("Right intent", "HI"))


def _colour(name: str, k: int, colours: dict[str, str] | None = None) -> str:
    if name == "human":
        return HUMAN_COLOUR
    return (colours or {}).get(name) or OTHER_COLOURS[k % len(OTHER_COLOURS)]


def _volume(shape: VisualShape) -> float:
    size = shape.size
    if shape.kind == "box":
        return size[0] * size[1] * size[2]
    if shape.kind == "sphere":
        return 4.0 / 3.0 * math.pi * size[0] ** 3
    if shape.kind in ("cylinder", "capsule"):
        return math.pi * size[0] ** 2 * size[1] + (4.0 / 3.0 * math.pi * size[0] ** 3 if shape.kind == "capsule" else 0.0)
    return abs(size[0] * size[1] * size[2]) if len(size) == 3 else 0.0  # a mesh: its scale


def body_colours(description: SceneDescription) -> dict[str, str]:
    """Each body's colour as the scene shows it (`#rrggbb`): that of its largest visual (the
    toy car's purple chassis, not its black wheels)."""
    out = {}
    for body in description.bodies:
        shapes = [v for link in body.links for v in link.visuals]
        if shapes:
            r, g, b, _ = max(shapes, key=_volume).rgba
            out[body.name] = "#" + "".join(f"{round(min(max(c, 0.0), 1.0) * 255):02x}" for c in (r, g, b))
    return out


def render_hbkn(net: dict | None, cbkl=(), width: int = 300, height: int = 190) -> str:
    """The HBKN as SVG: nodes by class with their utilities, edges weighted by TP."""
    if not net:
        return "<div><i>no HBKN yet</i></div>"
    cbkl = set(cbkl or ())
    col_x = {1: 45, 2: width // 2, 3: width - 45}
    pos = {}
    for cls, members in CLASSES.items():
        gap = (height - 40) / max(1, len(members))
        for j, b in enumerate(members):
            pos[b] = (col_x[cls], 32 + gap * (j + 0.5))
    parts = [f"<svg xmlns='http://www.w3.org/2000/svg' width='{width}' height='{height}' "
             f"viewBox='0 0 {width} {height}' style='font-family:sans-serif;font-size:10px'>",
             "<defs><marker id='arrow' viewBox='0 0 10 10' refX='9' refY='5' markerWidth='5' markerHeight='5' "
             "orient='auto-start-reverse'><path d='M 0 0 L 10 5 L 0 10 z' fill='#4a5568'/></marker></defs>"]
    for cls, x in col_x.items():
        parts.append(f"<text x='{x}' y='12' text-anchor='middle' fill='#718096'>Class {cls}</text>")
    for a, row in (net.get("edges") or {}).items():
        for b, tp in row.items():
            if a not in pos or b not in pos or tp <= 0:
                continue
            (x1, y1), (x2, y2) = pos[a], pos[b]
            w = 0.6 + 4.0 * float(tp)
            parts.append(f"<line class='edge' data-from='{a}' data-to='{b}' x1='{x1 + 24}' y1='{y1:.1f}' "
                         f"x2='{x2 - 24}' y2='{y2:.1f}' stroke='#4a5568' stroke-opacity='0.7' "
                         f"stroke-width='{w:.2f}' marker-end='url(#arrow)'/>")
            mx, my = (x1 + x2) / 2, (y1 + y2) / 2
            parts.append(f"<text x='{mx:.1f}' y='{my - 2:.1f}' text-anchor='middle' fill='#2d3748' "
                         f"font-size='8'>{float(tp):.2f}</text>")
    utility = net.get("utility") or {}
    top = max((abs(v) for v in utility.values()), default=1.0) or 1.0
    for b, (x, y) in pos.items():
        u = float(utility.get(b, 0.0))
        fill = "#c6f6d5" if u > 0 else ("#fed7d7" if u < 0 else "#edf2f7")
        alpha = 0.35 + 0.65 * min(1.0, abs(u) / top)
        stroke = "#dd6b20' stroke-width='3" if b in cbkl else "#718096' stroke-width='1"
        parts.append(f"<g class='node' data-node='{b}'><rect x='{x - 24}' y='{y - 13:.1f}' width='48' height='26' "
                     f"rx='6' fill='{fill}' fill-opacity='{alpha:.2f}' stroke='{stroke}'/>"
                     f"<text x='{x}' y='{y - 1:.1f}' text-anchor='middle' font-weight='bold'>{b}</text>"
                     f"<text x='{x}' y='{y + 10:.1f}' text-anchor='middle'>{u:.2f}</text></g>")
    parts.append("</svg>")
    return "".join(parts)


def render_plot(t, series: dict, title: str, y_max: float = 1.0, threshold: float | None = None,
                width: int = 300, height: int = 90, colours: dict[str, str] | None = None) -> str:
    """Line plot (SVG) of named series over time steps t; `threshold` a dashed line; a series
    named in `colours` is drawn in its colour (an object's own, `body_colours`)."""
    left, right, top, bottom = 26, 6, 14, 16
    w, h = width - left - right, height - top - bottom
    n = max((len(v) for v in series.values()), default=0)
    parts = [f"<svg xmlns='http://www.w3.org/2000/svg' width='{width}' height='{height}' "
             f"style='font-family:sans-serif;font-size:9px'>",
             f"<text x='{left}' y='10' fill='#2d3748' font-weight='bold'>{html.escape(title)}</text>",
             f"<rect x='{left}' y='{top}' width='{w}' height='{h}' fill='none' stroke='#cbd5e0'/>",
             f"<text x='2' y='{top + 8}' fill='#718096'>{y_max:g}</text>",
             f"<text x='2' y='{top + h}' fill='#718096'>0</text>"]
    if threshold is not None:
        y = top + h * (1 - threshold / y_max)
        parts.append(f"<line x1='{left}' y1='{y:.1f}' x2='{left + w}' y2='{y:.1f}' stroke='#e53e3e' "
                     f"stroke-dasharray='3,3'/><text x='{left + w - 2}' y='{y - 2:.1f}' text-anchor='end' "
                     f"fill='#e53e3e'>U0</text>")
    legend_x = left + 4
    for k, (name, values) in enumerate(series.items()):
        colour = _colour(name, k, colours)
        if len(values) >= 2:
            step = w / max(1, n - 1)
            offset = n - len(values)
            pts = " ".join(f"{left + (offset + i) * step:.1f},{top + h * (1 - min(max(v, 0.0), y_max) / y_max):.1f}"
                           for i, v in enumerate(values))
            parts.append(f"<polyline class='series' data-name='{html.escape(name)}' points='{pts}' fill='none' "
                         f"stroke='{colour}' stroke-width='1.5'/>")
        parts.append(f"<text x='{legend_x}' y='{top + h + 12}' fill='{colour}'>{html.escape(name)}</text>")
        legend_x += 8 + 6 * len(name)
    if t:
        parts.append(f"<text x='{left + w}' y='{top + h + 12}' text-anchor='end' fill='#718096'>t {t[-1]:.0f} s</text>")
    parts.append("</svg>")
    return "".join(parts)


def render_status(bear: dict) -> str:
    kind = bear.get("status", "waiting")
    colour = STATUS_COLOURS.get(kind, "#4a5568")
    text = html.escape(bear.get("status_text", ""))
    cbkl = bear.get("cbkl")
    if isinstance(cbkl, dict):
        cbkl_text = "; ".join(f"{html.escape(o)}: [{', '.join(c)}]" for o, c in cbkl.items())
    elif cbkl:
        cbkl_text = f"[{', '.join(cbkl)}]"
    else:
        cbkl_text = "-"
    bubble = ""
    if bear.get("asking"):
        what = f"Can you give me the {html.escape(bear['wants'])}?" if bear.get("wants") else "I need more information!"
        bubble = (f"<div class='bubble' style='margin:4px 0;padding:6px 10px;border:2px solid #c53030;"
                  f"border-radius:12px;background:#fff5f5;font-weight:bold'>🧸 {what} "
                  f"<span style='font-weight:normal'>(UL {bear.get('ul', 0):.2f} &gt; U0 {bear.get('u0', U0)})</span></div>")
    objects = html.escape(", ".join(bear.get("objects") or [])) or "-"
    mode = {"learning": "learning (Fig. 3(a))", "objects": "learned HBKNs (Fig. 3(b))"}.get(bear.get("mode"), "-")
    recog = ", ".join(f"{html.escape(r['behaviour'])}{'' if r['accepted'] else ' (ignored)'}"
                      for r in bear.get("recognised") or []) or "-"
    acts = ", ".join(f"{html.escape(a['behaviour'])} ({html.escape(a['kind'])})" for a in bear.get("acts") or []) or "-"
    return (f"<div id='bear-status' style='font-family:sans-serif;font-size:12px'>"
            f"<div><b>Status:</b> <span class='status' data-status='{kind}' style='color:{colour};font-weight:bold'>"
            f"{text}</span></div>{bubble}"
            f"<div><b>CBKL:</b> {cbkl_text}</div>"
            f"<div style='opacity:.8'>participant {html.escape(str(bear.get('participant')))} · objects {objects} · "
            f"{mode} · attention: {html.escape(str(bear.get('focus') or 'undecided'))}</div>"
            f"<div style='opacity:.8'><b>Recognised:</b> {recog}</div>"
            f"<div style='opacity:.8'><b>Bear did:</b> {acts}</div></div>")


class HBKNPanel(Panel):
    """The bear's side panel. Give it the viewer so its buttons can send commands."""

    title = "Bear (HBKN)"

    def __init__(self, viewer=None, agent: str = "bear"):
        self.viewer = viewer
        self.agent = agent
        self._plot_period = 1.0 / PLOT_HZ
        self.colours: dict[str, str] = {}

    def show_scene(self, description: SceneDescription) -> None:
        """The objects' colours for the IF plot, from the scene the viewer shows."""
        self.colours = body_colours(description)

    def build(self, gui) -> None:
        self._status = gui.add_html(render_status({}))
        self._net = gui.add_html(render_hbkn(None))
        self._plots = gui.add_html("<div></div>")
        self._behaviour = gui.add_dropdown("Feedback on", options=BEHAVIOURS, initial_value="Tch")
        for label, kind in FEEDBACK:
            button = gui.add_button(label)
            button.on_click(lambda event, kind=kind: self.press(kind, self._behaviour.value, event.client_id))
        self._last = {"status": None, "net": None, "plots": None}
        self._plots_at = 0.0

    def press(self, kind: str, behaviour: str, client_id: int | None = None) -> AgentCommand:
        """A feedback button: Pos / Neg / HI for `behaviour`, sent to the bear."""
        command = AgentCommand(agent=self.agent, payload=(("feedback", kind), ("behaviour", behaviour)),
                               client_id=client_id)
        if self.viewer is not None:
            self.viewer.send(command)
        return command

    def update(self, state: ViewState) -> None:
        bear = (state.extras or {}).get("bear")
        if not bear:
            return
        status = render_status(bear)
        if status != self._last["status"]:
            self._status.content = status
            self._last["status"] = status
        net = bear.get("hbkn")
        title = f"<div style='font-size:11px'><b>HBKN({html.escape(net['object'])})</b></div>" if net else ""
        drawing = title + render_hbkn(net, (net or {}).get("cbkl"))
        if drawing != self._last["net"]:
            self._net.content = drawing
            self._last["net"] = drawing
        now = time.perf_counter()
        if now - self._plots_at >= self._plot_period:
            history = bear.get("history") or {}
            plots = (render_plot(history.get("t", []), history.get("if", {}), "Interest factor IF (eq. 1)",
                                 colours=self.colours)
                     + render_plot(history.get("t", []), {"UL": history.get("ul", [])}, "Uncertainty level UL (eq. 3)",
                                   threshold=bear.get("u0", U0)))
            if plots != self._last["plots"]:
                self._plots.content = plots
                self._last["plots"] = plots
            self._plots_at = now
