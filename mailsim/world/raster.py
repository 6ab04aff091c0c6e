"""The map rasterised once into the floor image the camera looks at.

The floor is an RGB image with row 0 at the top (largest y) and a second channel holding how much of
each pixel the visible black line covers (0-1), which the line detector reads. Both are drawn with
Pillow at a few times the target resolution and box-filtered down, so edges are anti-aliased and the
camera's readings vary smoothly as it moves.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from PIL import Image, ImageDraw

from mailsim.world.mapspec import FLOOR_MARGIN, MapSpec

__all__ = ["COVER_SCALE", "Floor", "rasterise"]

SUPERSAMPLE = 3
"""Sub-pixels per pixel side when drawing; 3 keeps edges smooth and the scratch image small."""

COVER_SCALE = 255
"""Line coverage in the camera's table: 0 (none) to this (the whole pixel)."""


@dataclass(frozen=True, eq=False)
class Floor:
    """The rasterised floor and its metre <-> pixel transform.

    Pixel ``(row, col)`` covers ``x0 + col*res .. x0 + (col+1)*res`` and ``y1 - (row+1)*res .. y1 - row*res``.
    """

    rgb: np.ndarray
    """(H, W, 3) uint8 colours."""
    line: np.ndarray
    """(H, W) float32 coverage of the visible line, 0-1."""
    office: np.ndarray
    """(H, W) float32: 1 where the pixel's centre is on an office patch, else 0."""
    office_id: np.ndarray
    """(H, W) float32: the id + 1 of that office, else 0."""
    resolution: float
    """Metres per pixel."""
    x0: float
    """World x of the left edge of column 0, metres."""
    y1: float
    """World y of the top edge of row 0, metres."""

    @property
    def shape(self) -> tuple[int, int]:
        return self.line.shape[0], self.line.shape[1]

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) in metres."""
        h, w = self.shape
        return self.x0, self.x0 + w * self.resolution, self.y1 - h * self.resolution, self.y1

    def to_pixel(self, x: float, y: float) -> tuple[float, float]:
        """(col, row) of world point (x, y), as floats."""
        return (x - self.x0) / self.resolution, (self.y1 - y) / self.resolution

    def to_world(self, col: float, row: float) -> tuple[float, float]:
        """World (x, y) of pixel coordinates (col, row)."""
        return self.x0 + col * self.resolution, self.y1 - row * self.resolution

    @cached_property
    def table(self) -> np.ndarray:
        """(H*W, 6) float32 rows ``[r, g, b, line, office, office_id]``: one gather reads all the camera needs.

        Every entry is an integer: RGB 0-255, line coverage 0-255 (:data:`COVER_SCALE` = fully covered),
        office 0/1 and id + 1.

        Built on first use and kept, so every episode on this floor shares it.
        """
        h, w = self.shape
        out = np.empty((h * w, 6), dtype=np.float32)
        out[:, :3] = self.rgb.reshape(-1, 3)
        out[:, 3] = np.rint(self.line.reshape(-1) * COVER_SCALE)  # integers, so the camera's sums are exact
        out[:, 4] = self.office.reshape(-1)
        out[:, 5] = self.office_id.reshape(-1)
        return out


def rasterise(spec: MapSpec, resolution: float | None = None) -> Floor:
    """Draw ``spec`` at ``resolution`` metres per pixel (default: the map's own)."""
    res = spec.resolution if resolution is None else resolution
    xs = [p[0] for p in spec.path]
    ys = [p[1] for p in spec.path]
    reach = max(o.width for o in spec.offices) / 2 + FLOOR_MARGIN
    x0 = math.floor((min(xs) - reach) / res) * res
    y1 = math.ceil((max(ys) + reach) / res) * res
    size = (math.ceil((max(xs) + reach - x0) / res), math.ceil((y1 - (min(ys) - reach)) / res))
    loop = spec.loop
    step = max(res, 0.01)

    def draw(mode: str, background: int | tuple[int, int, int], ss: int, paint: _Painter) -> np.ndarray:
        """One layer drawn at ``ss`` sub-pixels per pixel and box-filtered down to the floor's pixels."""
        scale = ss / res
        # Pillow fills every pixel a polygon touches; insetting by half a sub-pixel makes it fill those
        # whose centres are inside, so areas (and the camera's means) come out right.
        inset = 0.5 / scale

        def px(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
            return [((x - x0) * scale, (y1 - y) * scale) for x, y in points]

        image = Image.new(mode, (size[0] * ss, size[1] * ss), background)
        pen = ImageDraw.Draw(image)
        half = spec.line_width / 2 - inset
        line_polygons = [
            px(loop.ribbon(a, a + seg.length, half, half, step))
            for a, seg in zip(loop.starts, loop.segments, strict=True)
        ]
        joins = [] if spec.corner_radius else [(cx, cy, half * scale) for cx, cy in px(list(spec.path))]
        office_polygons = []
        for office in spec.offices:
            a, b = office.span
            w = office.width / 2 - inset
            office_polygons.append(px(loop.ribbon(a + inset, b - inset, w, w, step)))
        paint(pen, line_polygons, joins, office_polygons)
        return np.asarray(image.reduce(ss) if ss > 1 else image)

    def colours(pen: ImageDraw.ImageDraw, lines: _Polygons, joins: _Joins, offices: _Polygons) -> None:
        _fill_line(pen, lines, joins, spec.line_colour)
        for office, polygon in zip(spec.offices, offices, strict=True):
            pen.polygon(polygon, fill=spec.palette[office.colour])

    def line_cover(pen: ImageDraw.ImageDraw, lines: _Polygons, joins: _Joins, offices: _Polygons) -> None:
        _fill_line(pen, lines, joins, 255)
        for polygon in offices:
            pen.polygon(polygon, fill=0)  # a patch hides the line under it

    def office_ids(pen: ImageDraw.ImageDraw, lines: _Polygons, joins: _Joins, offices: _Polygons) -> None:
        for office, polygon in zip(spec.offices, offices, strict=True):
            pen.polygon(polygon, fill=office.id + 1)

    rgb = draw("RGB", spec.floor, SUPERSAMPLE, colours).astype(np.uint8)
    line = draw("L", 0, SUPERSAMPLE, line_cover).astype(np.float32) / 255.0
    # Office ids are not averaged (a blend of ids means nothing): each pixel holds the id at its centre.
    ids = draw("L", 0, 1, office_ids).astype(np.float32)
    present = (ids > 0).astype(np.float32)
    return Floor(rgb=rgb, line=line, office=present, office_id=ids, resolution=res, x0=x0, y1=y1)


_Polygons = list[list[tuple[float, float]]]
_Joins = list[tuple[float, float, float]]
_Painter = Callable[[ImageDraw.ImageDraw, _Polygons, _Joins, _Polygons], None]


def _fill_line(pen: ImageDraw.ImageDraw, polygons: _Polygons, joins: _Joins, fill: int | tuple[int, int, int]) -> None:
    for polygon in polygons:
        pen.polygon(polygon, fill=fill)
    for cx, cy, r in joins:  # round the sharp corners so the outer side is not notched
        pen.ellipse((cx - r, cy - r, cx + r, cy + r), fill=fill)
