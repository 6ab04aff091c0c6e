"""``mailsim maps check|list|new`` and ``mailsim render``: validating, listing, generating and drawing maps."""

import itertools
import os
from pathlib import Path
from typing import Annotated, Any

import typer

from mailsim.cli.common import JsonOption, MapOption, cli_message, err, print_json
from mailsim.cli.complete import complete_map
from mailsim.errors import MailsimError, OutputError
from mailsim.files import check_output, save_atomic
from mailsim.world.bundled import bundled_maps
from mailsim.world.generate import CLEARANCE, SHAPES, generate_map
from mailsim.world.mapspec import MapSpec, load_map

maps_app = typer.Typer(help="Work with map files and the bundled maps.", no_args_is_help=True, add_completion=False)


@maps_app.command("check")
def check(
    paths: Annotated[
        list[Path],
        typer.Argument(
            metavar="PATH|NAME...",
            help="Map files or bundled map names to validate.",
            show_default=False,
            autocompletion=complete_map,
        ),
    ],
) -> int:
    """Validate map files: one line per valid file, one per problem of an invalid one; exit 2 if any is
    invalid.

    A valid file is also warned of (exit status still 0) where the line would read as an office, where an
    office is closer than 0.7 m to a curve, and where two palette colours are read for each other."""
    from mailsim.plan.colours import confusions  # the simulator loads only when a map is checked
    from mailsim.sim import World

    bad = 0
    for path in paths:
        try:
            world = World.load(path)
        except MailsimError as exc:
            for problem in exc.problems or (exc,):  # every problem the file has, not only the first
                err(f"mailsim: error: {cli_message(problem)}")
            bad += 1
            continue
        spec = world.spec
        config = world.config()
        threshold = config.controller.office_threshold
        names = list(spec.palette)
        misread = confusions(list(spec.palette.values()), config.camera)
        for t, c in itertools.combinations(range(len(names)), 2):
            p = max(misread[c, t], misread[t, c])
            if p >= CONFUSED:
                err(
                    f"mailsim: warning: {path}: palette colours {names[t]} {list(spec.palette[names[t]])} and "
                    f"{names[c]} {list(spec.palette[names[c]])} are read for each other {p:.1%} of the time under the "
                    "map's camera noise: the localizer cannot tell them apart; move them apart in RGB"
                )
        for x, y, darkest in world.phantom_offices():
            err(
                f"mailsim: warning: {path}: at [{x:.2f}, {y:.2f}] the line reads {darkest:.0f} in one channel, "
                f"at or below controller.office_threshold {threshold:g}: the seed controller would see an office "
                "there; a larger line.corner_radius (or a thinner line) avoids it"
            )
        straight = config.controller.straight_time
        for office, d in spec.near_bends(CLEARANCE):
            x, y, _ = spec.loop.at(office.s)
            where = f"sits {-d:.2f} m into a curve of the line" if d < 0 else f"is {d:.2f} m from a curve of the line"
            err(
                f"mailsim: warning: {path}: office {office.id} at [{x:.2f}, {y:.2f}] {where}, where the report's "
                f"timings need at least {CLEARANCE:g} m (the seed controller drives straight for "
                f"controller.straight_time {straight:g} s after it detects an office, so it must detect it on a "
                "straight it is lined up with): move it along the line, away from the curve"
            )
        print(
            f"ok  {path}: {spec.name}, {len(spec.offices)} offices, {spec.loop.length:.2f} m loop, "
            f"{len(spec.palette)} colours, doors {spec.doors}"
        )
    return 2 if bad else 0


CONFUSED = 0.01
"""How often two palette colours may be read for each other, under a map's own camera noise, before
``maps check`` warns: the seed's palette is far from it."""


def map_summary(spec: MapSpec, file: Path) -> dict[str, Any]:
    """What ``maps list --json`` says about one map."""
    return {
        "name": spec.name,
        "offices": len(spec.offices),
        "colours": list(spec.colour_names),
        "palette": {name: list(rgb) for name, rgb in spec.palette.items()},
        "loop_m": round(spec.loop.length, 3),
        "doors": spec.doors,
        "description": spec.description,
        "path": str(file),
    }


@maps_app.command("list")
def list_maps(json_out: JsonOption = False) -> int:
    """List the bundled maps: name, offices, colours, loop length, doors and description."""
    rows = [map_summary(load_map(file), file) for file in bundled_maps().values()]
    if json_out:
        print_json({"maps": rows})
        return 0
    name_w = max([len("name"), *(len(r["name"]) for r in rows)])
    colour_w = max([len("colours"), *(len(", ".join(r["colours"])) for r in rows)])
    print(f"{'name':<{name_w}}  offices  {'colours':<{colour_w}}  loop (m)  doors    description")
    for r in rows:
        print(
            f"{r['name']:<{name_w}}  {r['offices']:>7}  {', '.join(r['colours']):<{colour_w}}  "
            f"{r['loop_m']:>8.2f}  {r['doors']:<7}  {r['description']}"
        )
    print(f"\n{len(rows)} bundled maps; use one with --map NAME, e.g. --map {rows[0]['name'] if rows else 'galbraith'}")
    return 0


@maps_app.command("new")
def new(
    offices: Annotated[int, typer.Option("--offices", metavar="N", help="Number of offices.", show_default=False)],
    colours: Annotated[
        int, typer.Option("--colours", metavar="K", help="Number of colours, 2 to 8.", show_default=False)
    ],
    seed: Annotated[
        int, typer.Option("--seed", metavar="S", min=0, help="Seed the colours are drawn from.", show_default=False)
    ],
    out: Annotated[Path, typer.Option("--out", metavar="FILE.yaml", help="Map file to write.", show_default=False)],
    size: Annotated[
        tuple[float, float] | None,
        typer.Option(
            "--size",
            metavar="W H",
            help="Width and height of the loop in metres (default: the smallest square that holds the offices).",
            show_default=False,
        ),
    ] = None,
    shape: Annotated[
        str, typer.Option("--shape", metavar="|".join(SHAPES), help="rectangle, or L: one concave corner.")
    ] = "rectangle",
    doors: Annotated[
        str, typer.Option("--doors", metavar="inside|outside", help="The side of the loop the robot delivers to.")
    ] = "inside",
    force: Annotated[bool, typer.Option("--force", help="Replace FILE.yaml if it exists.")] = False,
) -> int:
    """Generate a map: offices spaced for the report's timings, coloured from the seed; exit 2 on bad input."""
    # the parameters first: an existing file is worth a --force only for a map that can be made
    text = generate_map(offices=offices, colours=colours, seed=seed, size=size, shape=shape, doors=doors, name=out.stem)
    check_output(out, (".yaml", ".yml"), "--out")
    if not force and os.path.lexists(out):
        raise OutputError(f"--out {out}: the file exists; pass --force to replace it")
    save_atomic(out, lambda tmp: tmp.write_text(text, encoding="utf-8"), "--out")
    print(f"wrote {out}: {offices} offices, {colours} colours, seed {seed}; run it with --map {out}")
    return 0


def render(
    map_path: MapOption,
    out: Annotated[Path, typer.Option("--out", metavar="FILE.png", help="Picture to write.", show_default=False)],
    scale: Annotated[float, typer.Option("--scale", min=0.1, max=8.0, help="Image pixels per floor pixel.")] = 1.0,
    grid: Annotated[
        bool,
        typer.Option("--grid", help="Add a 0.5 m grid with coordinates, a scale bar and each office's centre (x, y)."),
    ] = False,
) -> int:
    """Draw the rasterised map with its office ids and default start."""
    from mailsim.render.mapimage import draw_map  # drawing code loads only for this command
    from mailsim.sim import World

    check_output(out, (".png",), "--out")
    world = World.load(map_path)
    start = world.config().start.at
    image = draw_map(world, scale=scale, start_at=start if isinstance(start, float) else None, grid=grid)
    save_atomic(out, lambda tmp: image.save(tmp, format="PNG"), "--out")
    print(f"wrote {out} ({image.width}x{image.height})")
    return 0


def register(app: typer.Typer) -> None:
    app.add_typer(maps_app, name="maps")
    app.command("render")(render)
