"""The rasterised floor as a picture, with office ids, the doors' side and the default start.

:class:`MapView` is the one metre -> image transform every picture uses: ``mailsim render`` draws the
whole floor with it (:func:`draw_map`), episode pictures a window around the loop (:meth:`MapView.fit`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import replace
from functools import lru_cache

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from mailsim.frozen import frozen
from mailsim.sim import World

__all__ = ["INK", "Label", "MapView", "draw_map", "font", "map_labels", "world_to_image"]

INK = (40, 40, 40)
START = (220, 40, 40)

Font = ImageFont.FreeTypeFont | ImageFont.ImageFont
XY = tuple[float, float]


Box = tuple[float, float, float, float]
"""(left, top, right, bottom) in image pixels"""


@lru_cache(maxsize=32)
def font(size: int) -> Font:
    """Pillow's bundled font at ``size`` pixels (loaded once per size)."""
    return ImageFont.load_default(size=size)


def world_to_image(world: World, x: float, y: float, scale: float = 1.0) -> tuple[float, float]:
    """Image coordinates of world point (x, y) in a picture of the floor drawn at ``scale``."""
    col, row = world.floor.to_pixel(x, y)
    return col * scale, row * scale


@frozen
class Label:
    """A text drawn on a map: at ``xy`` (image pixels) by Pillow's ``anchor``, ``size`` pixels high; a
    ``halo`` of that many white pixels keeps it readable over lines."""

    text: str
    xy: XY
    size: int
    anchor: str = "la"
    halo: int = 0
    fill: tuple[int, int, int] = INK

    @property
    def box(self) -> Box:
        """Where its ink (halo included) falls, image pixels."""
        left, top, right, bottom = font(self.size).getbbox(self.text, anchor=self.anchor, stroke_width=self.halo)
        return self.xy[0] + left, self.xy[1] + top, self.xy[0] + right, self.xy[1] + bottom

    def moved_into(self, width: int, height: int, margin: float = 2.0) -> Label:
        """The same label shifted, as little as it takes, to lie wholly inside a ``width`` x ``height`` picture."""
        left, top, right, bottom = self.box
        dx = max(margin - left, 0.0) - max(right - (width - margin), 0.0)
        dy = max(margin - top, 0.0) - max(bottom - (height - margin), 0.0)
        return replace(self, xy=(self.xy[0] + dx, self.xy[1] + dy)) if dx or dy else self

    def draw(self, draw: ImageDraw.ImageDraw) -> None:
        draw.text(
            self.xy, self.text, fill=self.fill, font=font(self.size), anchor=self.anchor,
            stroke_width=self.halo, stroke_fill=(255, 255, 255),
        )  # fmt: skip


def overlap(a: Box, b: Box) -> bool:
    """Whether two boxes share any area.

    >>> overlap((0, 0, 10, 10), (9, 9, 20, 20)), overlap((0, 0, 10, 10), (10, 0, 20, 10))
    (True, False)
    """
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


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
        return self.beside(office_id, self.world.spec.inward, beyond)

    def beside(self, office_id: int, side: float, beyond: float) -> XY:
        """Image point ``beyond`` metres past an office's patch, on the doors' side (``side`` +1) or the other
        (-1), level with its centre."""
        spec = self.world.spec
        office = spec.offices[office_id]
        offset = side * (office.width / 2 + beyond)
        x, y, _ = spec.loop.at(office.s)
        nx, ny = spec.loop.normal(office.s)
        return self.to_image(x + offset * nx, y + offset * ny)

    @property
    def label_size(self) -> int:
        """Font size of the office ids, pixels."""
        return max(12, round(0.12 * self.px_per_m))

    def id_labels(self) -> list[Label]:
        """Each office's id, beyond its patch on the doors' side, where the office's room would be."""
        return [Label(str(o.id), self.label_at(o.id), self.label_size, "mm") for o in self.world.spec.offices]

    def draw_labels(self, draw: ImageDraw.ImageDraw) -> None:
        """Draw :meth:`id_labels`."""
        for label in self.id_labels():
            label.draw(draw)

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
    """For map authors: grid lines every 0.5 m (every metre darker), a 1 m scale bar, and a cross at each
    office's centre on the line; :func:`grid_labels` writes their numbers."""
    w, h = view.size
    x0, y1 = view.x_min, view.y_max
    x1, y0 = x0 + w / view.px_per_m, y1 - h / view.px_per_m
    for k in range(math.ceil(2 * x0), math.floor(2 * x1) + 1):
        col = view.to_image(k / 2, 0.0)[0]
        draw.line([(col, 0), (col, h)], fill=GRID_MAJOR if k % 2 == 0 else GRID, width=1)
    for k in range(math.ceil(2 * y0), math.floor(2 * y1) + 1):
        row = view.to_image(0.0, k / 2)[1]
        draw.line([(0, row), (w, row)], fill=GRID_MAJOR if k % 2 == 0 else GRID, width=1)
    left, base = _scale_bar(view)
    bar = view.meters(1.0)
    draw.line([(left, base), (left + bar, base)], fill=INK, width=3)
    for end in (left, left + bar):
        draw.line([(end, base - 5), (end, base + 5)], fill=INK, width=2)
    spec = view.world.spec
    for office in spec.offices:
        c, r = view.to_image(*spec.loop.at(office.s)[:2])
        draw.line([(c - 5, r), (c + 5, r)], fill=INK, width=1)
        draw.line([(c, r - 5), (c, r + 5)], fill=INK, width=1)


def _scale_bar(view: MapView) -> XY:
    """Image point of the 1 m scale bar's left end, at the picture's bottom left."""
    return 12.0, view.size[1] - 14.0


def grid_labels(view: MapView, placed: list[Label], top: float = 0.0) -> list[Label]:
    """The grid's text, none over another nor over any of ``placed`` (the title, the office ids): each
    office's ``[x, y]`` (the point to write as its ``at``) past its patch on the side away from its id, the
    scale bar's "1 m", and the metres along the top edge (below ``top``, the title's foot) and the left
    edge. An edge's label that would cover other text is left out: its grid line is there, and the next
    one is labelled."""
    w, h = view.size
    small = max(11, round(0.065 * view.px_per_m))
    spec = view.world.spec
    labels: list[Label] = []
    for office in spec.offices:
        x, y, _ = spec.loop.at(office.s)
        cx, cy = view.to_image(x, y)
        px, py = view.beside(office.id, -spec.inward, 0.03)  # past the patch, on the side without the id
        dx, dy = px - cx, py - cy
        anchor = ("lm" if dx > 0 else "rm") if abs(dx) >= abs(dy) else ("mt" if dy > 0 else "mb")
        labels.append(Label(f"[{x:.2f}, {y:.2f}]", (px, py), small, anchor, halo=2).moved_into(w, h))
    left, base = _scale_bar(view)
    labels.append(Label("1 m", (left + view.meters(1.0) / 2, base - 6), small, "mb"))
    x0, y1 = view.x_min, view.y_max
    x1, y0 = x0 + w / view.px_per_m, y1 - h / view.px_per_m
    edges = [
        Label(f"{k} m", (view.to_image(k, 0.0)[0] + 2, top + 2), small, fill=GRID_MAJOR)
        for k in range(math.ceil(x0), math.floor(x1) + 1)
    ] + [
        Label(f"{k} m", (2, view.to_image(0.0, k)[1] - 2), small, "lb", fill=GRID_MAJOR)
        for k in range(math.ceil(y0), math.floor(y1) + 1)
    ]
    for label in edges:
        if not any(overlap(label.box, other.box) for other in [*placed, *labels]):
            labels.append(label)
    return labels


def draw_map(world: World, *, scale: float = 1.0, start_at: float | None = None, grid: bool = False) -> Image.Image:
    """The floor at ``scale`` pixels per raster pixel, with each office's id on its door side.

    ``start_at`` (office units) marks a start position with an arrow in the travel direction;
    ``grid`` adds :func:`draw_grid`'s lines and :func:`grid_labels`' coordinates, for placing offices.
    """
    spec = world.spec
    view = MapView.full(world, scale)
    image = view.floor_image()
    draw = ImageDraw.Draw(image)
    if grid:
        draw_grid(draw, view)  # under the text
    if start_at is not None:
        view.draw_arrow(draw, *spec.loop.at(spec.position_s(start_at)))
    for label in map_labels(view, grid):
        label.draw(draw)
    return image


def map_labels(view: MapView, grid: bool = False) -> list[Label]:
    """Every text of :func:`draw_map`'s picture: the title, the office ids, and with ``grid`` :func:`grid_labels`."""
    spec = view.world.spec
    title = f"{spec.name}: {len(spec.offices)} offices, {spec.loop.length:.1f} m loop, doors {spec.doors}"
    heading = Label(title, (8, 8), max(12, round(0.08 * view.px_per_m)))
    placed = [heading, *view.id_labels()]
    return [*placed, *grid_labels(view, placed, top=heading.box[3])] if grid else placed
