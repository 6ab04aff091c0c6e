"""Colours and small marks shared by the episode pictures: the robot, its camera, badges, ticks, crosses.

Pillow's bundled font has ASCII glyphs only, so ticks, crosses and triangles are drawn as shapes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from PIL import ImageDraw

from mailsim.config import CameraConfig
from mailsim.render.mapimage import INK, XY, Font, MapView, font
from mailsim.render.timeline import TargetStatus
from mailsim.robot import AXLE_TO_CENTRE, FOOTPRINT, Pose

__all__ = [
    "BAD",
    "BODY",
    "CAMERA",
    "GOOD",
    "HEADING",
    "INK",
    "MUTED",
    "PANEL",
    "STATE_COLOURS",
    "TRACK",
    "TRAIL",
    "badge",
    "camera_outline",
    "cross",
    "dashed",
    "disc",
    "end_mark",
    "map_badges",
    "robot_outline",
    "tick",
    "triangle",
]

RGB = tuple[int, int, int]

BODY: RGB = (36, 84, 160)
"""the robot's body; no other mark uses it, so tests can find the robot by it"""
BODY_EDGE: RGB = (18, 40, 82)
HEADING: RGB = (250, 215, 80)
CAMERA: RGB = (214, 39, 160)
TRAIL: RGB = (60, 140, 240)
GOOD: RGB = (30, 150, 60)
BAD: RGB = (215, 40, 40)
MUTED: RGB = (120, 120, 120)
PANEL: RGB = (248, 248, 246)
TRACK: RGB = (226, 226, 222)
WHITE: RGB = (255, 255, 255)

STATE_COLOURS: dict[str, RGB] = {
    "following": (70, 130, 200),
    "crossing": (120, 120, 120),
    "measuring": (205, 140, 20),
    "delivering": GOOD,
    "done": INK,
    "turning": (150, 90, 180),
}
"""chip colour of each controller state; unknown states are drawn in MUTED"""

OVERLAY_COLOURS: tuple[RGB, ...] = (
    BODY,
    BODY_EDGE,
    HEADING,
    CAMERA,
    TRAIL,
    GOOD,
    BAD,
    MUTED,
    PANEL,
    TRACK,
    WHITE,
    INK,
    *STATE_COLOURS.values(),
)
"""every colour the overlays draw with, so a GIF palette can hold them exactly; any two are more than
11 apart in RGB, so Pillow's palette lookup cannot confuse them"""


def _box(pose: Pose, ahead: float, length: float, width: float) -> list[XY]:
    """World corners of a ``length`` x ``width`` rectangle centred ``ahead`` metres in front of the axle."""
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    corners = []
    for da, db in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
        a, b = ahead + da * length / 2, db * width / 2
        corners.append((x + a * c - b * s, y + a * s + b * c))
    return corners


def robot_outline(pose: Pose) -> list[XY]:
    """World corners of the Waffle Pi's footprint at ``pose`` (axle pose).

    >>> [tuple(round(v, 4) for v in p) for p in robot_outline(Pose(0.0, 0.0, 0.0))][:2]
    [(0.0765, 0.153), (-0.2045, 0.153)]
    """
    length, width = FOOTPRINT
    return _box(pose, AXLE_TO_CENTRE, length, width)


def heading_mark(pose: Pose) -> list[XY]:
    """World corners of the arrowhead drawn at the front of the body, clear of the axle."""
    length, width = FOOTPRINT
    front = AXLE_TO_CENTRE + length / 2
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    pts = ((front - 0.012, 0.0), (0.3 * front, 0.35 * width), (0.3 * front, -0.35 * width))
    return [(x + a * c - b * s, y + a * s + b * c) for a, b in pts]


def camera_outline(pose: Pose, camera: CameraConfig) -> list[XY]:
    """World corners of the camera's footprint at ``pose``."""
    return _box(pose, camera.ahead, camera.length, camera.width)


def tick(draw: ImageDraw.ImageDraw, centre: XY, r: float, fill: RGB, width: int = 2) -> None:
    """A check mark of half-size ``r`` pixels."""
    x, y = centre
    draw.line([(x - r, y), (x - 0.3 * r, y + 0.7 * r), (x + r, y - 0.7 * r)], fill=fill, width=width, joint="curve")


def cross(draw: ImageDraw.ImageDraw, centre: XY, r: float, fill: RGB, width: int = 2) -> None:
    """An X of half-size ``r`` pixels."""
    x, y = centre
    draw.line([(x - r, y - r), (x + r, y + r)], fill=fill, width=width)
    draw.line([(x - r, y + r), (x + r, y - r)], fill=fill, width=width)


def dashed(draw: ImageDraw.ImageDraw, x0: float, x1: float, y: float, fill: RGB, dash: float = 5) -> None:
    """A horizontal dashed line from ``x0`` to ``x1`` at row ``y``."""
    x = x0
    while x < x1:
        draw.line([(x, y), (min(x + dash, x1), y)], fill=fill, width=1)
        x += 1.8 * dash


def disc(draw: ImageDraw.ImageDraw, centre: XY, r: float, fill: RGB, correct: bool = True) -> None:
    """A measurement: a disc of radius ``r`` pixels in ``fill``; a wrong one sits in a red ring."""
    x, y = centre
    if not correct:
        draw.ellipse((x - r - 3, y - r - 3, x + r + 3, y + r + 3), fill=BAD)
    draw.ellipse((x - r, y - r, x + r, y + r), fill=fill, outline=INK)


def triangle(draw: ImageDraw.ImageDraw, centre: XY, r: float, fill: RGB) -> None:
    """An upward-pointing filled triangle of half-size ``r`` pixels."""
    x, y = centre
    draw.polygon([(x, y - r), (x + r, y + r), (x - r, y + r)], fill=fill)


def badge(draw: ImageDraw.ImageDraw, centre: XY, r: float, text: str, kind: str, label: Font) -> None:
    """An office id in a circle: ``target`` (pending: ring), ``delivered`` (green disc), ``wrong`` (red disc).

    Any other ``kind`` draws the plain id.
    """
    x, y = centre
    box = (x - r, y - r, x + r, y + r)
    colour = INK
    if kind == "target":
        draw.ellipse(box, outline=INK, width=2)
    elif kind in ("delivered", "wrong"):
        draw.ellipse(box, fill=GOOD if kind == "delivered" else BAD)
        colour = WHITE
    draw.text(centre, text, fill=colour, font=label, anchor="mm")


def map_badges(draw: ImageDraw.ImageDraw, view: MapView, targets: Sequence[TargetStatus]) -> None:
    """Badge the targets' ids on the map by status, and the offices of wrong deliveries in red."""
    label = font(view.label_size)
    r = 0.09 * view.px_per_m
    for status in targets:
        badge(draw, view.label_at(status.target), r, str(status.target), status.kind, label)
        for office in status.wrong_at:
            if office is not None:
                badge(draw, view.label_at(office), r, str(office), "wrong", label)


OUTCOME_WORDS = {
    "success": "delivered",
    "wrong_delivery": "wrong office",
    "missed": "stopped with mail left",
    "timeout": "time ran out",
    "left_map": "left the map",
}
"""The label at the spot where an episode ended, by outcome."""

INSET = 14.0
"""pixels between an end mark and the map's edge"""


def end_mark(draw: ImageDraw.ImageDraw, view: MapView, pose: Pose, outcome: str, success: bool) -> XY:
    """Mark where an episode ended: a ring (a cross when it left the map) at the robot's last pose, held
    inside the map so that a robot past the edge is marked where it crossed it, and the outcome beside it
    on the map's side. Returns the mark's centre."""
    w, h = view.size
    x, y = view.to_image(pose.x, pose.y)
    x, y = min(max(x, INSET), w - INSET), min(max(y, INSET), h - INSET)
    colour = GOOD if success else BAD
    if outcome == "left_map":
        cross(draw, (x, y), 9, colour, width=4)
    else:
        draw.ellipse((x - 11, y - 11, x + 11, y + 11), outline=colour, width=3)
    label = font(view.label_size)
    text = OUTCOME_WORDS.get(outcome, outcome.replace("_", " "))
    half = draw.textlength(text, font=label) / 2 + 4
    tx = min(max(x, half), w - half)
    ty = y + 24 if y < h / 2 else y - 24  # towards the middle: never past the edge
    draw.text((tx, ty), text, fill=colour, font=label, anchor="mm", stroke_width=3, stroke_fill=WHITE)
    return x, y
