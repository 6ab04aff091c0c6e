"""The rasterised floor as a picture, with office ids, the doors' side and the default start.

:class:`MapView` is the one metre -> image transform every picture uses: ``mailsim render`` draws the
whole floor with it (:func:`draw_map`), episode pictures a window around the loop (:meth:`MapView.fit`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from functools import lru_cache

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from mailsim.frozen import frozen
from mailsim.sim import World

__all__ = ["INK", "MapView", "draw_map", "font", "world_to_image"]

INK = (40, 40, 40)
START = (220, 40, 40)

Font = ImageFont.FreeTypeFont | ImageFont.ImageFont
XY = tuple[float, float]


@lru_cache(maxsize=32)
def font(size: int) -> Font:
    """Pillow's bundled font at ``size`` pixels (loaded once per size)."""
    return ImageFont.load_default(size=size)


def world_to_image(world: World, x: float, y: float, scale: float = 1.0) -> tuple[float, float]:
    """Image coordinates of world point (x, y) in a picture of the floor drawn at ``scale``."""
    col, row = world.floor.to_pixel(x, y)
    return col * scale, row * scale


@frozen(eq=False)
class MapView:
    """A window onto the floor: the world rectangle from ``x_min`` / ``y_max`` drawn at ``px_per_m``.

    Image column 0 is at ``x_min`` and row 0 at ``y_max`` (rows grow downwards, as in the floor raster).
    """

    world: World
    px_per_m: float
    """image pixels per metre"""
    x_min: float
    """world x of the image's left edge, metres"""
    y_max: float
    """world y of the image's top edge, metres"""
    size: tuple[int, int]
    """(width, height) in pixels"""

    @classmethod
    def full(cls, world: World, scale: float = 1.0) -> MapView:
        """The whole floor at ``scale`` image pixels per floor pixel."""
        floor = world.floor
        rows, cols = floor.shape
        return cls(world, scale / floor.resolution, floor.x0, floor.y1, (round(cols * scale), round(rows * scale)))

    @classmethod
    def fit(cls, world: World, longest: int = 600, margin: float = 0.35) -> MapView:
        """The loop's bounding box plus ``margin`` metres, ``longest`` pixels along its longer side.

        The window is clipped to the drawn floor.
        """
        xs = [p[0] for p in world.spec.path]
        ys = [p[1] for p in world.spec.path]
        fx0, fx1, fy0, fy1 = world.floor.bounds
        x0, x1 = max(min(xs) - margin, fx0), min(max(xs) + margin, fx1)
        y0, y1 = max(min(ys) - margin, fy0), min(max(ys) + margin, fy1)
        k = longest / max(x1 - x0, y1 - y0)
        return cls(world, k, x0, y1, (round((x1 - x0) * k), round((y1 - y0) * k)))

    def to_image(self, x: float, y: float) -> XY:
        """Image (column, row) of world point (x, y), as floats."""
        return (x - self.x_min) * self.px_per_m, (self.y_max - y) * self.px_per_m

    def points(self, xy: np.ndarray) -> np.ndarray:
        """(N, 2) world points -> (N, 2) image points."""
        out = np.empty((len(xy), 2))
        out[:, 0] = (xy[:, 0] - self.x_min) * self.px_per_m
        out[:, 1] = (self.y_max - xy[:, 1]) * self.px_per_m
        return out

    def polygon(self, corners: Iterable[XY]) -> list[XY]:
        """World points -> image points, for ``ImageDraw.polygon``."""
        return [self.to_image(x, y) for x, y in corners]

    def meters(self, m: float) -> float:
        """A length in metres as pixels."""
        return m * self.px_per_m

    def floor_image(self) -> Image.Image:
        """The floor raster resampled into this window."""
        floor = self.world.floor
        image = Image.fromarray(floor.rgb, "RGB")
        res = floor.resolution
        w, h = self.size
        c0, r0 = (self.x_min - floor.x0) / res, (floor.y1 - self.y_max) / res
        c1, r1 = c0 + w / self.px_per_m / res, r0 + h / self.px_per_m / res
        box = (max(c0, 0.0), max(r0, 0.0), min(c1, float(image.width)), min(r1, float(image.height)))
        if (w, h) == image.size and box == (0.0, 0.0, float(image.width), float(image.height)):
            return image
        return image.resize((w, h), Image.Resampling.LANCZOS, box=box)

    def label_at(self, office_id: int, beyond: float = 0.12) -> XY:
        """Image point of an office's id label: ``beyond`` metres past the patch on the doors' side."""
        spec = self.world.spec
        office = spec.offices[office_id]
        offset = spec.inward * (office.width / 2 + beyond)
        x, y, _ = spec.loop.at(office.s)
        nx, ny = spec.loop.normal(office.s)
        return self.to_image(x + offset * nx, y + offset * ny)

    @property
    def label_size(self) -> int:
        """Font size of the office ids, pixels."""
        return max(12, round(0.12 * self.px_per_m))

    def draw_labels(self, draw: ImageDraw.ImageDraw) -> None:
        """Each office's id, beyond its patch on the doors' side, where the office's room would be."""
        label = font(self.label_size)
        for office in self.world.spec.offices:
            draw.text(self.label_at(office.id), str(office.id), fill=INK, font=label, anchor="mm")

    def base(self) -> Image.Image:
        """The floor with the office ids: the static picture every map drawing starts from."""
        image = self.floor_image()
        self.draw_labels(ImageDraw.Draw(image))
        return image

    def draw_arrow(self, draw: ImageDraw.ImageDraw, x: float, y: float, heading: float, size: float = 0.1) -> None:
        """A filled arrowhead at world (x, y) pointing along ``heading``, ``size`` metres long."""
        tip = (x + size * math.cos(heading), y + size * math.sin(heading))
        left = (x + size * 0.6 * math.cos(heading + 2.5), y + size * 0.6 * math.sin(heading + 2.5))
        right = (x + size * 0.6 * math.cos(heading - 2.5), y + size * 0.6 * math.sin(heading - 2.5))
        draw.polygon(self.polygon((tip, left, right)), fill=START)


GRID = (170, 190, 215)
GRID_MAJOR = (110, 135, 175)


def draw_grid(draw: ImageDraw.ImageDraw, view: MapView) -> None:
    """For map authors: grid lines every 0.5 m (every metre darker) with their coordinates in metres
    along the top and left edges, a 1 m scale bar, and each office's centre on the line with its
    ``[x, y]``, the point to write as its ``at``."""
    w, h = view.size
    x0, y1 = view.x_min, view.y_max
    x1, y0 = x0 + w / view.px_per_m, y1 - h / view.px_per_m
    small = font(max(11, round(0.065 * view.px_per_m)))
    for k in range(math.ceil(2 * x0), math.floor(2 * x1) + 1):
        col = view.to_image(k / 2, 0.0)[0]
        major = k % 2 == 0
        draw.line([(col, 0), (col, h)], fill=GRID_MAJOR if major else GRID, width=1)
        if major:
            draw.text((col + 2, 2), f"{k // 2} m", fill=GRID_MAJOR, font=small)
    for k in range(math.ceil(2 * y0), math.floor(2 * y1) + 1):
        row = view.to_image(0.0, k / 2)[1]
        major = k % 2 == 0
        draw.line([(0, row), (w, row)], fill=GRID_MAJOR if major else GRID, width=1)
        if major:
            draw.text((2, row - 2), f"{k // 2} m", fill=GRID_MAJOR, font=small, anchor="lb")
    bar = view.meters(1.0)
    left, base = 12.0, h - 14.0
    draw.line([(left, base), (left + bar, base)], fill=INK, width=3)
    for end in (left, left + bar):
        draw.line([(end, base - 5), (end, base + 5)], fill=INK, width=2)
    draw.text((left + bar / 2, base - 6), "1 m", fill=INK, font=small, anchor="mb")
    spec = view.world.spec
    for office in spec.offices:
        x, y, _ = spec.loop.at(office.s)
        c, r = view.to_image(x, y)
        draw.line([(c - 5, r), (c + 5, r)], fill=INK, width=1)
        draw.line([(c, r - 5), (c, r + 5)], fill=INK, width=1)
        draw.text(
            (c + 4, r + 4), f"[{x:.2f}, {y:.2f}]", fill=INK, font=small, stroke_width=2, stroke_fill=(255, 255, 255)
        )


def draw_map(world: World, *, scale: float = 1.0, start_at: float | None = None, grid: bool = False) -> Image.Image:
    """The floor at ``scale`` pixels per raster pixel, with each office's id on its door side.

    ``start_at`` (office units) marks a start position with an arrow in the travel direction;
    ``grid`` adds :func:`draw_grid`'s coordinates, for placing offices.
    """
    spec = world.spec
    view = MapView.full(world, scale)
    image = view.base()
    draw = ImageDraw.Draw(image)
    if grid:
        draw_grid(draw, view)
    if start_at is not None:
        view.draw_arrow(draw, *spec.loop.at(spec.position_s(start_at)))
    title = f"{spec.name}: {len(spec.offices)} offices, {spec.loop.length:.1f} m loop, doors {spec.doors}"
    draw.text((8, 8), title, fill=INK, font=font(max(12, round(0.08 * view.px_per_m))))
    return image
