"""Pieces every command shares: option types, config layering, output helpers."""

from __future__ import annotations

import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Any, TextIO

import typer

from mailsim.cli.complete import complete_map, complete_setting
from mailsim.config import Config, Setting, parse_setting
from mailsim.presets import noise_settings
from mailsim.sim import World

MapOption = Annotated[
    Path,
    typer.Option(
        "--map",
        metavar="PATH|NAME",
        help="Map file (YAML), or a bundled map's name (see 'mailsim maps list'), e.g. galbraith.",
        show_default=False,
        autocompletion=complete_map,
    ),
]
SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        metavar="KEY=VALUE",
        help="Set a config key (see 'mailsim config'); repeatable.",
        autocompletion=complete_setting,
    ),
]
NoiseOption = Annotated[
    str | None,
    typer.Option(
        "--noise", metavar="NAME|FILE", help="Noise preset (none, default, seed, harsh) or a YAML config file."
    ),
]
DeliverOption = Annotated[
    list[int],
    typer.Option(
        "--deliver", metavar="ID...", help="Office ids to deliver to, e.g. --deliver 7 9 0.", show_default=False
    ),
]
ControllerOption = Annotated[
    str,
    typer.Option(
        "--controller", metavar="NAME|module:Class", help="Controller to run: a name, module:Class or file.py:Class."
    ),
]
MaxTimeOption = Annotated[
    float | None, typer.Option("--max-time", metavar="S", help="Give up an episode after this many simulated seconds.")
]
JsonOption = Annotated[bool, typer.Option("--json", help="Print one JSON object on stdout; logs go to stderr.")]


def layered_config(
    world: World, sets: Sequence[str] | None, extra: Sequence[Setting] = (), noise: str | None = None
) -> Config:
    """Defaults, the map's ``defaults:``, the ``--noise`` preset, each ``--set`` in order, then ``extra``."""
    settings = noise_settings(noise) if noise else []
    settings += [parse_setting(text) for text in sets or ()]
    return world.config([*settings, *extra])


def err(line: str) -> None:
    """One line on stderr."""
    print(line, file=sys.stderr, flush=True)


def print_json(obj: Any, out: TextIO | None = None) -> None:
    """``obj`` as one JSON object on stdout (no NaN or Infinity: they are not JSON)."""
    json.dump(obj, out or sys.stdout, allow_nan=False, separators=(",", ":"))
    (out or sys.stdout).write("\n")
