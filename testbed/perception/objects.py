"""The object layer (IRL paper, Fig. 3): props' positions, colours and areas from the overhead
frame, the stack of cubes, each container's content and which prop is in the hand.

From an RGB-D frame: the depth turns every pixel into a height above the table, colour says
which prop a pixel belongs to. Each prop has an appearance learned once, when the scene is
set up (`calibrate_appearance`: its colour, the height of its top at rest, its size), the way
a camera system is shown the objects before a session; so does each content a container can
hold (the task's substances, shown once in each container). At run time only RGB and depth are
used; ground truth never.

Seen from above, a stack shows only its top cube, and a hand over the stack or the cup hides
them: the layer keeps a memory and updates it from what it sees (a cube seen on top at level
n with the others gone from the table was stacked; the top gone and the one below showing was
removed), and keeps the last reading while a thing is hidden. The motion layer helps where
the eye cannot: a closed hand against a prop has taken it, and the hand opening lets go of
it where it was last seen (onto the stack, if it was brought down over it) — the paper's
state is the object layer and the gesture together.

Colours are learnt under one light, through one clean camera; two things keep them when the
camera is worse (measured in tools/bench/bench_perception.py's `faults`):
- The light followed through clipping. The grey-world gains undo a lamp's colour and strength
  until a channel saturates: a blue cube under a cold, bright lamp clips in blue and is paler
  after white balance than it was learnt. In balanced values the clip sits at 255 x gain for a
  channel whose gain is below 1, so each learnt colour is judged as it must look under this
  frame's gains: its RGB capped there (`followed`; nothing changes at gains of 1 or more).
- Chroma direction for the saturated colours. Blur, noise and JPEG's coarse chroma mix a 6-pixel
  cube with the table around it: its chroma shrinks towards grey but keeps its direction (a
  blue cube stays blue, only paler). A colour whose chroma is far from grey (CHROMATIC) matches
  by the angle of its chroma (within HUE_TOLERANCE) and by how far from grey it is (down to
  SATURATION[0] of the learnt, up to SATURATION[1]), with a looser luma (LUMA_SCALE); the greys
  (a steel pot, a white cup, the table) keep their box in Y, Cr, Cb, since only it tells them
  apart. Which pixels stand out of the table is the depth's to say, and depth is not blurred.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import cv2
import numpy as np

from testbed.perception.images import (
    apply_gains,
    check_rgb,
    grey_world_gains,
    rgb_to_ycrcb,
    ycrcb_to_rgb,
)

LIFTED = 0.03  # a prop this much higher than at rest is off the table: in a hand
SEARCH = 0.2  # metres around where a prop was last seen (it cannot have gone further in a frame)
HIGHEST = 0.35  # nothing the human carries is this much higher than it stands
TOLERANCE_FLOOR = (16.0, 7.0, 7.0)  # Y, Cr, Cb
TOLERANCE_CAP = (40.0, 18.0, 18.0)
GRASP_REACH = 0.12  # a closing hand takes a prop whose middle is this close to the hand's
TOUCH_REACH = 0.025  # a prop's pixels this close to the fingers and palm touch it (blur leaves a gap of mixed pixels)
HINTED_REACH = 0.2  # ... or this close, if the gesture is the one for that prop (a spoon is long)
RETRY_FRAMES = 4  # a hand that closed on nothing keeps looking this many frames (see _update_held)
STILL_REACH = 0.05  # ... and for as long as it stays closed this close to where it closed
#: A closing hand takes only a prop whose top is at most this far below it (the hand's middle,
#: from depth): the scripts' grasps close from 0.01 m below to 0.08 m above the prop's top
#: (`python tools/grasp_heights.py`); a hand passing 30 cm over the table (perception/faults.py's
#: occluder) reaches nothing under it. The hand's height is its lowest near where it is now since
#: it was last read open (`_reach_height`): a hand read unsure while it closed and rose is judged
#: where it closed.
REACH_ABOVE = 0.12
SINCE_OPEN_FRAMES = 30  # ... looking back at most this many frames
SEEN_MIN_PIXELS = 4
TOP_PERCENTILE = 95  # a prop's top: this percentile of its pixels' heights (at set-up and at run time)
CHROMATIC = 24.0  # a colour this far from grey (|Cr - 128, Cb - 128|) is judged by its chroma's direction
HUE_TOLERANCE = np.radians(20.0)  # ... within this angle of the learnt direction
SATURATION = (0.45, 1.4)  # ... and this share of the learnt distance from grey
LUMA_SCALE = 2.0  # ... with its luma tolerance this much wider
CONTENT_TOLERANCE = 18.0  # a content's disc is within this of the colour it was shown (max over Y, Cr, Cb)
CONTENT_MAJORITY = 2 / 3  # ... and a new content needs this share of the disc's votes


def _ycc(rgb: np.ndarray) -> np.ndarray:
    """Y, Cr, Cb as float32 (plain, not shading-normalised: props are told apart by luma too)."""
    return cv2.cvtColor(rgb, cv2.COLOR_RGB2YCrCb).astype(np.float32)


def followed(colours: np.ndarray, gains: np.ndarray) -> np.ndarray:
    """Learnt balanced colours (N x 3, Y Cr Cb) as a frame balanced by `gains` shows them: each
    channel capped at 255 x gain where the gain is below 1 (the sensor clipped it before the
    grey world scaled it down; the module doc). Unchanged where every gain is 1 or more."""
    caps = 255.0 * np.minimum(np.asarray(gains, np.float32), 1.0)
    colours = np.asarray(colours, np.float32)
    if caps.min() >= 255.0:
        return colours
    return rgb_to_ycrcb(np.minimum(np.clip(ycrcb_to_rgb(colours), 0, 255), caps))


def colour_distance(ycc: np.ndarray, centre, tolerance) -> np.ndarray:
    """How far each pixel (..., 3) is from a learnt colour, in units of its tolerance (a
    match is <= 1): for a chromatic colour, by its chroma's direction and distance from grey
    and a looser luma; for a grey one, the largest of |dY|, |dCr|, |dCb| over their tolerances
    (the module doc)."""
    centre = np.asarray(centre, np.float32)
    tolerance = np.asarray(tolerance, np.float32)
    chroma = centre[1:] - 128.0
    radius = float(np.hypot(*chroma))
    if radius < CHROMATIC:
        return (np.abs(ycc - centre) / tolerance).max(axis=-1)
    cr, cb = ycc[..., 1] - 128.0, ycc[..., 2] - 128.0
    r = np.hypot(cr, cb)
    cos = (cr * chroma[0] + cb * chroma[1]) / (np.maximum(r, 1e-3) * radius)
    hue = np.arccos(np.clip(cos, -1.0, 1.0)) / HUE_TOLERANCE
    share = r / radius
    saturation = np.maximum((1.0 - share) / (1.0 - SATURATION[0]), (share - 1.0) / (SATURATION[1] - 1.0))
    luma = np.abs(ycc[..., 0] - centre[0]) / (LUMA_SCALE * tolerance[0])
    return np.maximum(np.maximum(hue, saturation), luma)


@dataclass(frozen=True)
class Appearance:
    """How a prop looks from above: its colours (a pot is a dark lid, a steel body and a
    black handle), each a centre and a tolerance in white-balanced Y, Cr, Cb."""

    name: str
    colours: tuple[tuple[tuple[float, float, float], tuple[float, float, float]], ...]
    rest_height: float  # top of the prop above the table at rest, metres
    area_m2: float  # its area seen from above
    stackable: bool = False
    container: bool = False
    home: tuple[float, float, float] = (0.0, 0.0, 0.0)  # where it stood when it was learnt
    content_depth: float = 0.0  # a container's content surface below its rim, metres


@dataclass(frozen=True)
class SceneGeometry:
    """What is known of the workspace: the table and its areas (from the task file)."""

    table_height: float
    inside: tuple[tuple[float, float], tuple[float, float]]  # (min, max)
    outside: tuple[tuple[float, float], tuple[float, float]]

    def area_of(self, x: float, y: float) -> str:
        for name, (lo, hi) in (("inside", self.inside), ("outside", self.outside)):
            if lo[0] <= x <= hi[0] and lo[1] <= y <= hi[1]:
                return name
        return "none"


@dataclass(frozen=True)
class Sighting:
    name: str
    position: tuple[float, float, float]  # the centre of its top, world metres
    height: float  # its top above the table
    pixels: int
    area: str
    lifted: bool
    touching: bool = False  # next to the hand
    partial: bool = False  # only a sliver of it shows (a cube's side under another)


@dataclass(frozen=True)
class ObjectState:
    sightings: dict[str, Sighting]  # what is seen in this frame
    positions: dict[str, tuple[float, float, float]]  # last known position of every prop
    areas: dict[str, str]  # inside / outside / held / none, last known
    stack: tuple[str, ...]  # bottom to top
    contents: dict[str, str]  # each container's content as last read (those read at least once)
    held: str | None
    hidden: tuple[str, ...]  # props not seen in this frame


@dataclass
class AppearanceModel:
    props: dict[str, Appearance]
    contents: dict[str, dict[str, tuple[float, float, float]]]  # container -> content -> Y, Cr, Cb of its disc
    table_colour: tuple[float, float, float]
    cube_size: float

    def as_dict(self) -> dict:
        return {"props": {n: a.__dict__ for n, a in self.props.items()}, "contents": self.contents,
                "table_colour": self.table_colour, "cube_size": self.cube_size}

    def colour_of(self, name: str) -> tuple[float, float, float]:
        """A prop's main colour (its largest cluster)."""
        return self.props[name].colours[0][0]


def calibrate_appearance(rgb, depth, segmentation, body_ids: dict[str, int], props, intrinsics,
                         table_height: float, contents: dict[str, dict[str, tuple]] | None = None) -> AppearanceModel:
    """Learn each prop's look from one labelled frame of the scene at rest (set-up time).

    `props`: (name, stackable, container) for each prop; `contents`: for each container, the
    colour of each content it can hold as the camera sees it (`content_colour` of a frame with
    the container showing it), 'empty' defaulting to the container's own colour."""
    gains = grey_world_gains(rgb)
    ycc = _ycc(apply_gains(rgb, gains))
    heights = _heights(depth, intrinsics, table_height)
    table_px = segmentation == body_ids["table"]
    table_colour = tuple(float(v) for v in np.median(ycc[table_px], axis=0))
    mpp = _mpp(intrinsics, table_height)
    out, cube = {}, []
    for name, stackable, container in props:
        px = segmentation == body_ids[name]
        if px.sum() < SEEN_MIN_PIXELS:
            continue
        clusters = _colour_clusters(ycc[px])
        top = float(np.percentile(heights[px], TOP_PERCENTILE))
        rows, cols = np.nonzero(px)
        home = intrinsics.unproject([cols.mean() + 0.5], [rows.mean() + 0.5], [float(np.median(depth[px]))])[0]
        depth_in = 0.0
        if container:  # how far below the rim the content sits: the middle's height against the rim's
            col, row = intrinsics.project(home[None])[0]
            r, c = int(round(row)), int(round(col))
            depth_in = max(0.0, top - float(np.median(heights[max(0, r - 1):r + 2, max(0, c - 1):c + 2])))
        out[name] = Appearance(name, clusters, top,
                               float(px.sum()) * mpp ** 2, stackable, container, tuple(map(float, home)),
                               depth_in)
        if stackable:
            cube.append(top)
    content_colours = {}
    for name, look in out.items():
        if look.container:
            content_colours[name] = dict((contents or {}).get(name, {}))
            content_colours[name].setdefault("empty", look.colours[0][0])
    return AppearanceModel(out, content_colours, table_colour, float(np.median(cube)) if cube else 0.05)


def _colour_clusters(colours: np.ndarray, most: int = 3, share: float = 0.1):
    """A prop's few main colours: k-means in Y, Cr, Cb, keeping clusters of at least `share`
    of its pixels, each with a tolerance of 2.5 median absolute deviations (clipped)."""
    data = colours.astype(np.float32)
    k = int(min(most, max(1, len(data) // 20)))
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 0.5)
    cv2.setRNGSeed(0)
    _, labels, _ = cv2.kmeans(data, k, None, criteria, 3, cv2.KMEANS_PP_CENTERS)
    out = []
    for j in range(k):
        members = data[labels.ravel() == j]
        if len(members) < share * len(data):
            continue
        centre = np.median(members, axis=0)
        mad = np.median(np.abs(members - centre), axis=0)
        tolerance = np.clip(2.5 * mad, TOLERANCE_FLOOR, TOLERANCE_CAP)
        out.append((tuple(map(float, centre)), tuple(map(float, tolerance))))
    return tuple(out)


def content_colour(rgb, mask) -> tuple[float, float, float]:
    """Median Y, Cr, Cb of a masked region, white-balanced by the whole frame."""
    ycc = _ycc(apply_gains(rgb, grey_world_gains(rgb)))
    return tuple(float(v) for v in np.median(ycc[mask], axis=0))


def _heights(depth, intrinsics, table_height: float) -> np.ndarray:
    view = np.asarray(intrinsics.view).reshape(4, 4).T
    camera_z = float(np.linalg.inv(view)[2, 3])
    return camera_z - np.asarray(depth, float) - table_height  # the camera looks straight down


def _mpp(intrinsics, table_height: float) -> float:
    view = np.asarray(intrinsics.view).reshape(4, 4).T
    return (float(np.linalg.inv(view)[2, 3]) - table_height) / intrinsics.focal_px


@dataclass
class ObjectLayer:
    """Stateful: call `update` with each overhead frame, in order."""

    model: AppearanceModel
    geometry: SceneGeometry
    positions: dict[str, tuple] = field(default_factory=dict)
    areas: dict[str, str] = field(default_factory=dict)
    stack: list[str] = field(default_factory=list)
    contents: dict[str, str] = field(default_factory=dict)  # container -> its content as last read
    held: str | None = None
    grasp_hints: dict[str, tuple[str, ...]] = field(default_factory=dict)  # gesture -> the props it takes
    _was_closed: bool = False
    _closed_for: int = 0  # frames the hand has been closed
    _closed_at: tuple | None = None  # the hand's point in the first frame it was read closed
    _resting: dict[str, Sighting] = field(default_factory=dict)  # container -> last seen whole and standing
    _let_go: dict[str, float] = field(default_factory=dict)  # prop -> the hand's z where it let go, unseen since
    _since_open: deque = field(default_factory=lambda: deque(maxlen=SINCE_OPEN_FRAMES))  # the hand's points since last read open

    def update(self, rgb, depth, intrinsics, skin: np.ndarray | None = None,
               hand_closed: bool | None = None, hand: np.ndarray | None = None,
               gesture: str | None = None, grip: np.ndarray | None = None) -> ObjectState:
        """One frame. `skin`: the hand and forearm's mask (from the skin model), which hides
        what is under it; `hand`: the hand alone (what can hold things); `grip`: its fingers
        and palm, what a prop must touch to be taken (default: `hand`); `hand_closed`: whether
        the gesture is a grasp (anything but Empty), None when no gesture was read."""
        rgb = check_rgb(rgb, "overhead frame")
        gains = grey_world_gains(rgb)
        ycc = _ycc(apply_gains(rgb, gains))
        heights = _heights(depth, intrinsics, self.geometry.table_height)
        near_hand = None
        grasping = grip if grip is not None else hand if hand is not None else skin
        if grasping is not None and grasping.any():
            reach = max(1, int(round(TOUCH_REACH / _mpp(intrinsics, self.geometry.table_height))))
            disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * reach + 1, 2 * reach + 1))
            near_hand = cv2.dilate(grasping.astype(np.uint8), disc).astype(bool)
        sightings = {}
        owner = self._assign(ycc, heights, intrinsics, skin, gains)
        for index, (name, look) in enumerate(self.model.props.items()):
            seen = self._find(look, owner == index, heights, depth, intrinsics, near_hand)
            if seen is not None:
                sightings[name] = seen
                self._let_go.pop(name, None)
                if seen.partial and name != self.held and self._within(name, seen.position, look):
                    continue  # a sliver's middle is not the prop's: one not moved stays where it was
                self.positions[name] = seen.position
                self.areas[name] = "held" if seen.lifted else seen.area
        hand_point = None
        if hand is not None and hand.any():
            rows, cols = np.nonzero(hand)
            hand_point = tuple(float(v) for v in intrinsics.unproject(
                [cols.mean() + 0.5], [rows.mean() + 0.5], [float(np.median(depth[rows, cols]))])[0])
        self._update_held(sightings, hand_point, hand_closed, gesture)
        self._update_stack(sightings, skin, intrinsics)
        for name in self.model.contents:
            self._update_content(name, sightings, ycc, heights, intrinsics, gains)
        if self.held is not None:
            self.areas[self.held] = "held"
        hidden = tuple(n for n in self.model.props if n not in sightings)
        return ObjectState(sightings, dict(self.positions), dict(self.areas), tuple(self.stack),
                           dict(self.contents), self.held, hidden)

    # ------------------------------------------------------------------ the hand

    def _update_held(self, sightings, hand_point, hand_closed, gesture) -> None:
        """Take: the moment the hand closes, the prop it closed on (one just hidden under it,
        or one against it; the gesture narrows it down, Table 1: Spoon holds the spoon, and a
        gesture that several props share narrows it to them, reaching as far as their grips). Only
        a closing hand takes things here (no robot or bear in a human's task moves a prop).
        Carry: a held prop is where the hand is. Let go: the hand opening. A hand that closed on
        nothing tries again, with each frame's gesture, while it stays closed: for `RETRY_FRAMES`
        frames, and for as long as it stays within `STILL_REACH` of where it closed (a grasp
        read as a gesture that takes nothing there for a few frames, under a bad camera, and
        then as its prop's: the hand has not moved, so the prop is taken then)."""
        closing = bool(hand_closed) and not self._was_closed
        self._remember_hand(hand_point, hand_closed)
        if hand_closed is not None:
            self._was_closed = hand_closed
            self._closed_for = self._closed_for + 1 if hand_closed else 0
            if self._closed_for <= 1:
                self._closed_at = hand_point if hand_closed else None
        # a hand still closing is often read as another grasp (Hold before GripTrans): a hand
        # that closed on nothing keeps looking, with each frame's gesture
        closing = closing or (bool(hand_closed) and self.held is None
                              and (self._closed_for <= RETRY_FRAMES or self._still(hand_point)))
        if self.held is not None:
            if hand_point is not None:
                self.positions[self.held] = hand_point
            if hand_closed is False:
                released, self.held = self.held, None
                where = self.positions.get(released)
                if where is not None and len(where) == 3:
                    self._let_go[released] = float(where[2])
                self._put_down(released)
            return
        if closing and hand_point is not None:
            hinted = self.grasp_hints.get(gesture, ())
            candidates = [n for n in self.model.props if n in hinted] or list(self.model.props)
            height = self._reach_height(hand_point)
            near = []
            for name in candidates:
                if name in self.stack[:-1]:
                    continue  # under another cube: only the top of a stack can be taken
                seen = sightings.get(name)
                alone = hinted == (name,)  # the gesture is this prop's alone
                if seen is not None and not seen.touching and not alone:
                    continue  # in plain view and apart from the hand: not taken
                if height - self._top(name, seen) > REACH_ABOVE:
                    continue  # the hand is high over it: passing, not taking
                where = seen.position if seen is not None else self.positions.get(name)
                if where is None:
                    if alone:
                        near.append((0.0, name))  # never seen (table-coloured), but the gesture says so
                    continue
                distance = float(np.hypot(where[0] - hand_point[0], where[1] - hand_point[1]))
                if distance < (HINTED_REACH if name in hinted else GRASP_REACH):
                    near.append((distance, name))
            if near:
                self.held = min(near)[1]
                self._let_go.pop(self.held, None)
        if self.held is not None and self.held in self.stack:
            self.stack.remove(self.held)

    def _still(self, hand_point) -> bool:
        """The hand is within STILL_REACH (across the table) of where it was first read closed."""
        at = self._closed_at
        return (at is not None and hand_point is not None
                and float(np.hypot(hand_point[0] - at[0], hand_point[1] - at[1])) < STILL_REACH)

    def _remember_hand(self, hand_point, hand_closed) -> None:
        """Keep the hand's points since it was last read open (that frame's included): between
        it and the first frame read as a grasp, the gesture was unsure (`observation.CONFIDENT`)
        and the hand may have closed anywhere on the way."""
        if hand_closed is False:
            self._since_open.clear()
        if hand_point is not None:
            self._since_open.append(hand_point)

    def _reach_height(self, hand_point) -> float:
        """The hand's height for REACH_ABOVE: its lowest since it was last read open, among its
        points within GRASP_REACH of where it is now (a hand that closed low on the plate while
        read unsure, then rose with it, took it; one that swept in high from elsewhere did not)."""
        near = [p[2] for p in self._since_open
                if np.hypot(p[0] - hand_point[0], p[1] - hand_point[1]) < GRASP_REACH]
        return min([hand_point[2], *near])

    def _top(self, name: str, seen: Sighting | None) -> float:
        """A prop's top, world z (as the hand's point from depth): as seen now; for one let go
        and not seen since, the hand's height where it let go (a grasp misread as Empty for a
        frame lets go in the air, and the hand closing again there takes it back); a stacked
        cube's level; else where it stands at rest."""
        if seen is not None:
            return seen.height + self.geometry.table_height
        if name in self._let_go:
            return self._let_go[name]
        if name in self.stack:
            return (self.stack.index(name) + 1) * self.model.cube_size + self.geometry.table_height
        return self.model.props[name].rest_height + self.geometry.table_height

    def _put_down(self, name: str) -> None:
        """Where a released prop now is: on the stack if it was brought down over it."""
        position = self.positions.get(name)
        if position is None:
            return
        self.areas[name] = self.geometry.area_of(position[0], position[1])
        look = self.model.props[name]
        if look.stackable and self.areas[name] == "inside":
            base = self.positions.get(self.stack[0]) if self.stack else None
            over = base is None or np.hypot(position[0] - base[0], position[1] - base[1]) < 2 * self.model.cube_size
            if over and name not in self.stack:
                self.stack.append(name)

    # ------------------------------------------------------------------ finding props

    def _assign(self, ycc, heights, intrinsics, skin, gains) -> np.ndarray:
        """Each pixel's prop (index into the model's props, -1 for none): the one whose colour
        is nearest (`colour_distance` to its colours as this frame's light shows them,
        `followed`), among those whose pixels could be there: standing out of the table by at
        least half the prop's height (colour alone confuses a white cup and a grey pot with
        the table and the robot) and near where the prop was last seen."""
        best = np.full(ycc.shape[:2], np.inf, np.float32)
        owner = np.full(ycc.shape[:2], -1, np.int32)
        for index, look in enumerate(self.model.props.values()):
            window = self._window(look, intrinsics)
            if window is None:
                continue
            r0, r1, c0, c1 = window
            patch = ycc[r0:r1, c0:c1]
            centres = followed([c for c, _ in look.colours], gains)
            distance = np.min([colour_distance(patch, centre, tol)
                               for centre, (_, tol) in zip(centres, look.colours)], axis=0)
            h = heights[r0:r1, c0:c1]
            distance[(h <= max(0.004, 0.5 * look.rest_height)) | (h >= self._highest(look))] = np.inf
            better = (distance <= 1.0) & (distance < best[r0:r1, c0:c1])
            best[r0:r1, c0:c1][better] = distance[better]
            owner[r0:r1, c0:c1][better] = index
        if skin is not None:
            owner[skin] = -1
        return owner

    def _find(self, look: Appearance, match, heights, depth, intrinsics, near_hand) -> Sighting | None:
        count, labels, stats, _ = cv2.connectedComponentsWithStats(match.astype(np.uint8), connectivity=8)
        if count <= 1:
            return None
        mpp = _mpp(intrinsics, self.geometry.table_height)
        best = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
        pixels = int(stats[best, cv2.CC_STAT_AREA])
        if pixels < max(SEEN_MIN_PIXELS, 0.12 * look.area_m2 / mpp ** 2):
            return None
        rows, cols = np.nonzero(labels == best)
        top = float(np.percentile(heights[rows, cols], TOP_PERCENTILE))
        point = intrinsics.unproject([cols.mean() + 0.5], [rows.mean() + 0.5],
                                     [float(np.median(depth[rows, cols]))])[0]
        touching = near_hand is not None and bool(near_hand[rows, cols].any())
        if look.stackable:
            # a cube on a stack stands at a whole number of cube heights; one carried is off-level
            level = top / self.model.cube_size
            lifted = abs(level - round(level)) > 0.25
        else:
            lifted = top > look.rest_height + LIFTED
        partial = pixels < 0.4 * look.area_m2 / mpp ** 2
        return Sighting(look.name, tuple(float(v) for v in point), top, pixels,
                        self.geometry.area_of(point[0], point[1]), lifted and not partial, touching, partial)

    def _within(self, name: str, point, look: Appearance) -> bool:
        """Whether `point` lies within the prop's own radius of where it was last seen whole or
        put down (a partial sighting there is the prop unmoved, partly hidden by what stands on
        it or passes over it; one further off has moved, carried by the arm, say)."""
        known = self.positions.get(name)
        if known is None:
            return False
        return float(np.hypot(point[0] - known[0], point[1] - known[1])) < np.sqrt(look.area_m2 / np.pi)

    def _highest(self, look: Appearance) -> float:
        """How high the prop's pixels may be: anywhere a hand takes it if it is the one held;
        on a stack, a few cubes up; otherwise about where it stands (so a lifted pot's steel
        is not taken for the cup it pours into)."""
        if look.name == self.held:
            return look.rest_height + HIGHEST
        if look.stackable:
            return look.rest_height + self.model.cube_size * (len(self.model.props) + 0.5)
        return look.rest_height + 0.02

    def _window(self, look: Appearance, intrinsics):
        """Rows and columns within SEARCH of where the prop was last seen (or learnt)."""
        last = np.array(self.positions.get(look.name, look.home))
        corners = np.array([last + [dx, dy, 0.0] for dx in (-SEARCH, SEARCH) for dy in (-SEARCH, SEARCH)])
        px = intrinsics.project(corners)
        c0, r0 = np.maximum(np.floor(px.min(axis=0)).astype(int), 0)
        c1, r1 = np.ceil(px.max(axis=0)).astype(int)
        r1, c1 = min(r1, intrinsics.height), min(c1, intrinsics.width)
        return (r0, r1, c0, c1) if r1 > r0 and c1 > c0 else None

    # ------------------------------------------------------------------ the stack

    def _update_stack(self, sightings, skin, intrinsics) -> None:
        """Read the stack from the cubes resting inside; hold it while a hand hides it, or while
        none of its cubes is seen anywhere and none is in the hand (an arm or a second hand
        passing over it: what is hidden is no evidence that the stack is gone)."""
        size = self.model.cube_size
        cubes = {n: s for n, s in sightings.items() if self.model.props[n].stackable and not s.partial}
        resting = {n: s for n, s in cubes.items() if s.area == "inside" and not s.lifted and n != self.held}
        elsewhere = {n for n, s in cubes.items() if s.area != "inside" or s.lifted or n == self.held}
        if self.stack and skin is not None and self._stack_hidden(skin, intrinsics) \
                and not (resting and max(resting.values(), key=lambda c: c.height).height
                         >= size * (len(self.stack) - 0.25)):
            return  # the hand is over the stack and shows nothing new: keep what we knew
        if not resting:
            if self.stack and not any(c in cubes or c == self.held for c in self.stack):
                return  # every cube of it unseen, none taken: something hides it (an arm passing)
            self.stack = []
            return
        top_name, top = max(resting.items(), key=lambda kv: kv[1].height)
        level = max(1, int(round(top.height / size)))
        below = [c for c in self.stack if c != top_name and c not in elsewhere][:level - 1]
        if len(below) < level - 1:  # cubes hidden under the top: the ones not seen anywhere
            unseen = [n for n, a in self.model.props.items()
                      if a.stackable and n not in cubes and n not in below and n != top_name]
            below += unseen[:level - 1 - len(below)]
        self.stack = below + [top_name]

    def _stack_hidden(self, skin, intrinsics) -> bool:
        """Whether the hand covers where the stack was last seen."""
        bottom = self.positions.get(self.stack[0]) if self.stack else None
        if bottom is None:
            return False
        col, row = intrinsics.project(np.array(bottom))[0]
        r, c = int(round(row)), int(round(col))
        half = max(2, int(round(0.035 / _mpp(intrinsics, self.geometry.table_height))))
        h, w = skin.shape
        return bool(skin[max(0, r - half):min(h, r + half + 1), max(0, c - half):min(w, c + half + 1)].any())

    # ------------------------------------------------------------------ the containers

    def _update_content(self, name: str, sightings, ycc, heights, intrinsics, gains) -> None:
        """A container's content: the colour at the content's depth in its mouth (so a spoon or
        a spout over it is not read as content), nearest to the colours it was shown; kept while
        the mouth is hidden. A pot tilted over a cup can hide all but a sliver of it, too little
        to find the cup by: a container nobody holds has not moved, so the sliver is read where
        it was last seen whole. The colours it was shown are judged as this frame's light shows
        them (`followed`); only the disc's core is read (pixels with nothing higher next to them:
        blur mixes a pot's or a spoon's edge into the content beside it), and a content is
        believed where it has CONTENT_MAJORITY of the votes (a split disc keeps the last reading)."""
        seen = sightings.get(name)
        if seen is not None and not seen.lifted and not seen.partial:
            self._resting[name] = seen
        if self.held == name:
            self._resting.pop(name, None)  # taken: where it stood says nothing any more
        if seen is None:
            seen = self._resting.get(name)
        if seen is None or seen.lifted:
            return
        look = self.model.props[name]
        surface = seen.height - look.content_depth
        col, row = intrinsics.project(np.array(seen.position))[0]
        mpp = _mpp(intrinsics, self.geometry.table_height)
        radius = max(1.5, 0.022 / mpp)
        r0, r1 = max(0, int(row - radius)), min(ycc.shape[0], int(row + radius) + 2)
        c0, c1 = max(0, int(col - radius)), min(ycc.shape[1], int(col + radius) + 2)
        rows, cols = np.mgrid[r0:r1, c0:c1]
        disc = (rows - row) ** 2 + (cols - col) ** 2 <= radius ** 2
        level = (np.abs(heights[r0:r1, c0:c1] - surface) < 0.012).astype(np.uint8)
        disc &= cv2.erode(level, np.ones((3, 3), np.uint8)).astype(bool)  # the core: no neighbour above it
        shown = self.model.contents[name]
        names = list(shown)
        prototypes = followed(np.array([shown[n] for n in names], np.float32), gains)
        pixels = ycc[r0:r1, c0:c1][disc]
        if not len(pixels):
            return
        distance = np.abs(pixels[:, None, :] - prototypes[None]).max(axis=2)
        nearest = distance.argmin(axis=1)
        ok = distance[np.arange(len(pixels)), nearest] < CONTENT_TOLERANCE
        if ok.sum() < SEEN_MIN_PIXELS:
            return  # hidden (a spout, a spoon or a hand over it): keep the last reading
        votes = np.bincount(nearest[ok], minlength=len(names))
        if votes.max() < CONTENT_MAJORITY * ok.sum():
            return  # split between two contents: a blurred edge, not a new content
        self.contents[name] = names[int(votes.argmax())]
