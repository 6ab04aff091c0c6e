"""The rasterised floor as a picture, with office ids, the doors' side and the default start."""

from __future__ import annotations

import math

from PIL import Image, ImageDraw, ImageFont

from mailsim.sim import World

__all__ = ["draw_map", "font", "world_to_image"]

INK = (40, 40, 40)


def font(size: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    """Pillow's bundled font at ``size`` pixels."""
    return ImageFont.load_default(size=size)


def world_to_image(world: World, x: float, y: float, scale: float = 1.0) -> tuple[float, float]:
    """Image coordinates of world point (x, y) in a picture of the floor drawn at ``scale``."""
    col, row = world.floor.to_pixel(x, y)
    return col * scale, row * scale


def draw_map(world: World, *, scale: float = 1.0, start_at: float | None = None) -> Image.Image:
    """The floor at ``scale`` pixels per raster pixel, with each office's id on its door side.

    ``start_at`` (office units) marks a start position with an arrow in the travel direction.
    """
    spec, floor = world.spec, world.floor
    image = Image.fromarray(floor.rgb, "RGB")
    if scale != 1.0:
        rows, cols = floor.shape
        image = image.resize((round(cols * scale), round(rows * scale)), Image.Resampling.LANCZOS)
    draw = ImageDraw.Draw(image)
    px_per_m = scale / floor.resolution
    label = font(max(12, round(0.12 * px_per_m)))
    for office in spec.offices:
        # Put the id beyond the patch on the doors' side, where the office's room would be.
        offset = spec.inward * (office.width / 2 + 0.12)
        x, y, _ = spec.loop.at(office.s)
        nx, ny = spec.loop.normal(office.s)
        draw.text(
            world_to_image(world, x + offset * nx, y + offset * ny, scale),
            str(office.id),
            fill=INK,
            font=label,
            anchor="mm",
        )
    if start_at is not None:
        x, y, h = spec.loop.at(spec.position_s(start_at))
        size = 0.1
        tip = (x + size * math.cos(h), y + size * math.sin(h))
        left = (x + size * 0.6 * math.cos(h + 2.5), y + size * 0.6 * math.sin(h + 2.5))
        right = (x + size * 0.6 * math.cos(h - 2.5), y + size * 0.6 * math.sin(h - 2.5))
        draw.polygon([world_to_image(world, *p, scale) for p in (tip, left, right)], fill=(220, 40, 40))
    title = f"{spec.name}: {len(spec.offices)} offices, {spec.loop.length:.1f} m loop, doors {spec.doors}"
    draw.text((8, 8), title, fill=INK, font=font(max(12, round(0.08 * px_per_m))))
    return image
