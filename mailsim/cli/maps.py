"""``mailsim maps check`` and ``mailsim render``: validating and drawing maps."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from mailsim.cli.common import MapOption, err
from mailsim.errors import MailsimError
from mailsim.files import check_output, save_atomic
from mailsim.sim import World

maps_app = typer.Typer(help="Work with map files.", no_args_is_help=True, add_completion=False)


@maps_app.command("check")
def check(
    paths: Annotated[list[Path], typer.Argument(metavar="PATH...", help="Map files to validate.", show_default=False)],
) -> int:
    """Validate map files: one line per file (and a warning where the line would read as an office);
    exit 2 if any is invalid."""
    bad = 0
    for path in paths:
        try:
            world = World.load(path)
        except MailsimError as exc:
            err(f"mailsim: error: {exc}")
            bad += 1
            continue
        spec = world.spec
        threshold = world.config().controller.office_threshold
        for x, y, darkest in world.phantom_offices():
            err(
                f"mailsim: warning: {path}: at [{x:.2f}, {y:.2f}] the line reads {darkest:.0f} in one channel, "
                f"at or below controller.office_threshold {threshold:g}: the seed controller would see an office "
                "there; a larger line.corner_radius (or a thinner line) avoids it"
            )
        print(
            f"ok  {path}: {spec.name}, {len(spec.offices)} offices, {spec.loop.length:.2f} m loop, "
            f"{len(spec.palette)} colours, doors {spec.doors}"
        )
    return 2 if bad else 0


def render(
    map_path: MapOption,
    out: Annotated[Path, typer.Option("--out", metavar="FILE.png", help="Picture to write.", show_default=False)],
    scale: Annotated[float, typer.Option("--scale", min=0.1, max=8.0, help="Image pixels per floor pixel.")] = 1.0,
) -> int:
    """Draw the rasterised map with its office ids and default start."""
    from mailsim.render.mapimage import draw_map  # drawing code loads only for this command

    check_output(out, (".png",), "--out")
    world = World.load(map_path)
    start = world.config().start.at
    image = draw_map(world, scale=scale, start_at=start if isinstance(start, float) else None)
    save_atomic(out, lambda tmp: image.save(tmp, format="PNG"), "--out")
    print(f"wrote {out} ({image.width}x{image.height})")
    return 0


def register(app: typer.Typer) -> None:
    app.add_typer(maps_app, name="maps")
    app.command("render")(render)
