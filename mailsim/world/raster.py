"""The map rasterised once into the floor image the camera looks at.

The floor is an RGB image with row 0 at the top (largest y) and a second channel holding how much of
each pixel the visible black line covers (0-1), which the line detector reads. Both are drawn with
Pillow at a few times the target resolution and box-filtered down, so edges are anti-aliased and the
camera's readings vary smoothly as it moves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from PIL import Image, ImageDraw

from mailsim.world.mapspec import MapSpec

__all__ = ["Floor", "rasterise"]

SUPERSAMPLE = 3
"""Sub-pixels per pixel side when drawing; 3 keeps edges smooth and the scratch image small."""

MARGIN = 0.75
"""Floor drawn around the loop's outline, metres: room for the robot and its camera to stray."""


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
    """(H, W) float32 coverage of office patches, 0-1."""
    office_id: np.ndarray
    """(H, W) float32 (office id + 1) times its coverage: id = office_id / office - 1 where covered."""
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

        Built on first use and kept, so every episode on this floor shares it.
        """
        h, w = self.shape
        out = np.empty((h * w, 6), dtype=np.float32)
        out[:, :3] = self.rgb.reshape(-1, 3)
        out[:, 3] = self.line.reshape(-1)
        out[:, 4] = self.office.reshape(-1)
        out[:, 5] = self.office_id.reshape(-1)
        return out


def rasterise(spec: MapSpec, resolution: float | None = None) -> Floor:
    """Draw ``spec`` at ``resolution`` metres per pixel (default: the map's own)."""
    res = spec.resolution if resolution is None else resolution
    xs = [p[0] for p in spec.path]
    ys = [p[1] for p in spec.path]
    reach = max(o.width for o in spec.offices) / 2 + MARGIN
    x0 = math.floor((min(xs) - reach) / res) * res
    y1 = math.ceil((max(ys) + reach) / res) * res
    width = math.ceil((max(xs) + reach - x0) / res)
    height = math.ceil((y1 - (min(ys) - reach)) / res)
    scale = SUPERSAMPLE / res

    def px(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
        return [((x - x0) * scale, (y1 - y) * scale) for x, y in points]

    size = (width * SUPERSAMPLE, height * SUPERSAMPLE)
    colour = Image.new("RGB", size, spec.floor)
    line = Image.new("L", size, 0)
    office_mask = Image.new("L", size, 0)
    office_ids = Image.new("F", size, 0.0)
    paint, cover = ImageDraw.Draw(colour), ImageDraw.Draw(line)
    mask, ids = ImageDraw.Draw(office_mask), ImageDraw.Draw(office_ids)
    # Pillow fills every pixel a polygon touches; insetting by half a sub-pixel makes it fill those whose
    # centres are inside, so areas (and the camera's means) come out right.
    inset = 0.5 / scale
    loop, half = spec.loop, spec.line_width / 2 - inset
    step = max(res, 0.01)
    for start, seg in zip(loop.starts, loop.segments, strict=True):
        poly = px(loop.ribbon(start, start + seg.length, half, half, step))
        paint.polygon(poly, fill=spec.line_colour)
        cover.polygon(poly, fill=255)
    if spec.corner_radius == 0:  # round the sharp joins so the outer corner is not notched
        r = half * scale
        for cx, cy in px(list(spec.path)):
            paint.ellipse((cx - r, cy - r, cx + r, cy + r), fill=spec.line_colour)
            cover.ellipse((cx - r, cy - r, cx + r, cy + r), fill=255)
    for office in spec.offices:
        a, b = office.span
        w = office.width / 2 - inset
        poly = px(loop.ribbon(a + inset, b - inset, w, w, step))
        paint.polygon(poly, fill=spec.palette[office.colour])
        cover.polygon(poly, fill=0)
        mask.polygon(poly, fill=255)
        ids.polygon(poly, fill=float(office.id + 1))
    rgb = np.asarray(colour.reduce(SUPERSAMPLE), dtype=np.uint8)
    coverage = np.asarray(line.reduce(SUPERSAMPLE), dtype=np.float32) / 255.0
    offices = np.asarray(office_mask.reduce(SUPERSAMPLE), dtype=np.float32) / 255.0
    office_id = np.asarray(office_ids.reduce(SUPERSAMPLE), dtype=np.float32)
    return Floor(rgb=rgb, line=coverage, office=offices, office_id=office_id, resolution=res, x0=x0, y1=y1)
