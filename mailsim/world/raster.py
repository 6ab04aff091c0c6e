"""The map rasterised once into the floor image the camera looks at.

The floor is an RGB image with row 0 at the top (largest y) and a second channel holding how much of
each pixel the visible black line covers (0-1), which the line detector reads. Both are drawn with
Pillow at a few times the target resolution and box-filtered down, so edges are anti-aliased and the
camera's readings vary smoothly as it moves.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from mailsim.frozen import frozen
from mailsim.world.mapspec import MapSpec, floor_grid

if TYPE_CHECKING:
    from PIL import ImageDraw

__all__ = ["COVER_SCALE", "RASTER_VERSION", "Floor", "rasterise"]

SUPERSAMPLE = 3
"""Sub-pixels per pixel side when drawing; 3 keeps edges smooth and the scratch image small."""

COVER_SCALE = 255
"""Line coverage in the camera's table: 0 (none) to this (the whole pixel)."""


RASTER_VERSION = 1
"""Changes whenever the rasteriser draws differently, so that floors cached on disk are rebuilt."""


@frozen(eq=False)
class Floor:
    """The rasterised floor and its metre <-> pixel transform.

    Pixel ``(row, col)`` covers ``x0 + col*res .. x0 + (col+1)*res`` and ``y1 - (row+1)*res .. y1 - row*res``.
    The floor is held as the one table the camera gathers from; the per-layer images are views of it,
    made when something (a picture, a test) asks for them.
    """

    table: np.ndarray
    """(H*W, 6) uint8 rows ``[r, g, b, line, office, office_id]``, row-major over the pixels.

    Every entry is an integer: RGB 0-255, line coverage 0-255 (:data:`COVER_SCALE` = fully covered),
    office 0/1 and id + 1, so the camera's sums over it are exact. One byte each is all these need:
    the table is a quarter of a float32 one, and every episode on this floor shares it."""
    shape: tuple[int, int]
    """(H, W) pixels."""
    resolution: float
    """Metres per pixel."""
    x0: float
    """World x of the left edge of column 0, metres."""
    y1: float
    """World y of the top edge of row 0, metres."""

    @property
    def rgb(self) -> np.ndarray:
        """(H, W, 3) uint8 colours (a view of the table)."""
        h, w = self.shape
        return self.table[:, :3].reshape(h, w, 3)

    @property
    def line(self) -> np.ndarray:
        """(H, W) float32 coverage of the visible line, 0-1."""
        coverage: np.ndarray = self._layer(3) / np.float32(COVER_SCALE)
        return coverage

    @property
    def office(self) -> np.ndarray:
        """(H, W) float32: 1 where the pixel's centre is on an office patch, else 0."""
        return self._layer(4)

    @property
    def office_id(self) -> np.ndarray:
        """(H, W) float32: the id + 1 of that office, else 0."""
        return self._layer(5)

    def _layer(self, column: int) -> np.ndarray:
        return self.table[:, column].reshape(self.shape).astype(np.float32)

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


def rasterise(spec: MapSpec, resolution: float | None = None) -> Floor:
    """Draw ``spec`` at ``resolution`` metres per pixel (default: the map's own)."""
    from PIL import Image, ImageDraw  # only when a floor is drawn, not when it comes from the cache

    res = spec.resolution if resolution is None else resolution
    x0, y1, *size = floor_grid(spec.path, max(o.width for o in spec.offices), res)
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

    h, w = size[1], size[0]
    table = np.empty((h * w, 6), dtype=np.uint8)
    table[:, :3] = draw("RGB", spec.floor, SUPERSAMPLE, colours).reshape(-1, 3)
    # Pillow's 8-bit coverage is already in COVER_SCALE steps: 255 is a fully covered pixel.
    table[:, 3] = draw("L", 0, SUPERSAMPLE, line_cover).reshape(-1)
    # Office ids are not averaged (a blend of ids means nothing): each pixel holds the id at its centre.
    ids = draw("L", 0, 1, office_ids).reshape(-1)
    table[:, 4] = ids > 0
    table[:, 5] = ids
    return Floor(table=table, shape=(h, w), resolution=res, x0=x0, y1=y1)


_Polygons = list[list[tuple[float, float]]]
_Joins = list[tuple[float, float, float]]
_Painter = Callable[["ImageDraw.ImageDraw", _Polygons, _Joins, _Polygons], None]


def _fill_line(pen: ImageDraw.ImageDraw, polygons: _Polygons, joins: _Joins, fill: int | tuple[int, int, int]) -> None:
    for polygon in polygons:
        pen.polygon(polygon, fill=fill)
    for cx, cy, r in joins:  # round the sharp corners so the outer side is not notched
        pen.ellipse((cx - r, cy - r, cx + r, cy + r), fill=fill)
