"""What the recording draws for RViz and Foxglove: ``visualization_msgs/MarkerArray`` contents as dicts.

Every marker is in the ``map`` frame, except the camera's view, which is locked to the
``camera`` frame (the centre of the camera's footprint on the floor). Colours are RGBA in 0-1.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from mailsim.messages import RGB, Pose
from mailsim.sim import World

__all__ = ["camera_view", "delivery_flags", "map_markers", "trail"]

ARROW, CUBE, CYLINDER, LINE_STRIP, TEXT, TRIANGLES = 0, 1, 3, 4, 9, 11
"""visualization_msgs/Marker types"""
STEP = 0.02
"""metres between the points that draw the line and the patches"""
TRAIL_SPACING = 0.1
"""metres between the trail's points"""
RIGHT, WRONG = (40, 170, 60), (220, 40, 40)
TRAIL_COLOUR = (30, 120, 220)
TRAIL_HEIGHT = 0.003
"""metres above the floor: over the line and the patches"""
VIEW_ALPHA = 0.9

Dict = dict[str, Any]


def colour(rgb: Sequence[float], alpha: float = 1.0) -> Dict:
    """``std_msgs/ColorRGBA`` of an RGB colour (0-255)."""
    r, g, b = (min(max(float(c) / 255.0, 0.0), 1.0) for c in rgb)
    return {"r": r, "g": g, "b": b, "a": alpha}


def point(x: float, y: float, z: float = 0.0) -> Dict:
    return {"x": x, "y": y, "z": z}


def pose(x: float, y: float, z: float = 0.0, theta: float = 0.0) -> Dict:
    """``geometry_msgs/Pose`` at ``(x, y, z)`` turned ``theta`` about the vertical."""
    return {
        "position": point(x, y, z),
        "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(theta / 2), "w": math.cos(theta / 2)},
    }


def marker(header: Dict, ns: str, id: int, kind: int, **fields: Any) -> Dict:
    return {"header": header, "ns": ns, "id": id, "type": kind, "action": 0, "pose": pose(0.0, 0.0), **fields}


def map_markers(world: World, header: Dict) -> list[Dict]:
    """The floor, the line, each office's patch in its colour and its id."""
    spec, (x0, x1, y0, y1) = world.spec, world.floor.bounds
    loop = spec.loop
    n = math.ceil(loop.length / STEP)
    line = [point(*loop.at(loop.length * k / n)[:2]) for k in range(n + 1)]
    markers = [
        marker(
            header,
            "floor",
            0,
            CUBE,
            pose=pose((x0 + x1) / 2, (y0 + y1) / 2, -0.002),
            scale=point(x1 - x0, y1 - y0, 0.002),
            color=colour(spec.floor),
        ),
        marker(
            header,
            "line",
            0,
            LINE_STRIP,
            scale=point(spec.line_width, 0.0, 0.0),
            color=colour(spec.line_colour),
            points=line,
        ),
    ]
    for office in spec.offices:
        a, b = office.span
        outline = loop.ribbon(a, b, office.width / 2, office.width / 2, STEP)
        rgb: RGB = spec.palette[office.colour]
        markers.append(
            marker(
                header,
                "offices",
                office.id,
                TRIANGLES,
                scale=point(1.0, 1.0, 1.0),
                color=colour(rgb),
                points=_triangles(outline, 0.001),
            )
        )
        x, y, _ = loop.at(office.s)
        ink = (0, 0, 0) if sum(rgb) > 3 * 128 else (255, 255, 255)
        markers.append(
            marker(
                header,
                "office_ids",
                office.id,
                TEXT,
                pose=pose(x, y, 0.02),
                scale=point(0.0, 0.0, 0.08),
                color=colour(ink),
                text=str(office.id),
            )
        )
    return markers


def _triangles(outline: list[tuple[float, float]], z: float) -> list[Dict]:
    """A ribbon's polygon (its left side, then its right side backwards) as a triangle list."""
    n = len(outline) // 2
    left, right = outline[:n], outline[n:][::-1]
    points = []
    for i in range(n - 1):
        for x, y in (left[i], right[i], left[i + 1], left[i + 1], right[i], right[i + 1]):
            points.append(point(x, y, z))
    return points


def camera_view(header: Dict, length: float, width: float, rgb: Sequence[float]) -> list[Dict]:
    """The camera's footprint, tinted by the mean colour it reads (``header`` in the ``camera`` frame)."""
    return [
        marker(
            header,
            "camera_view",
            0,
            CUBE,
            scale=point(length, width, 0.002),
            color=colour(rgb, VIEW_ALPHA),
            frame_locked=True,
        )
    ]


def trail(header: Dict, poses: Sequence[Pose]) -> list[Dict]:
    """The path driven through ``poses``."""
    return [
        marker(
            header,
            "trail",
            0,
            LINE_STRIP,
            scale=point(0.01, 0.0, 0.0),
            color=colour(TRAIL_COLOUR),
            points=[point(p.x, p.y, TRAIL_HEIGHT) for p in poses],
        )
    ]


def delivery_flags(header: Dict, deliveries: Sequence[tuple[Pose, int, bool]]) -> list[Dict]:
    """A flag where each delivery was made, for its target's office: green at the right office, red at a wrong
    one."""
    markers = []
    for k, (where, target, correct) in enumerate(deliveries):
        ink = colour(RIGHT if correct else WRONG)
        markers.append(
            marker(
                header,
                "deliveries",
                2 * k,
                CYLINDER,
                pose=pose(where.x, where.y, 0.15),
                scale=point(0.02, 0.02, 0.3),
                color=ink,
            )
        )
        markers.append(
            marker(
                header,
                "deliveries",
                2 * k + 1,
                TEXT,
                pose=pose(where.x, where.y, 0.36),
                scale=point(0.0, 0.0, 0.1),
                color=ink,
                text=f"{target} {'right' if correct else 'WRONG'}",
            )
        )
    return markers
