"""Pieces every command shares: option types, config layering, output helpers."""

from __future__ import annotations

import json
import os
import sys
import tempfile
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any, TextIO

import typer

from mailsim.config import Config, Setting, apply_settings, parse_setting
from mailsim.errors import OutputError
from mailsim.presets import noise_settings
from mailsim.sim import World

MapOption = Annotated[
    Path, typer.Option("--map", help="Map file (YAML), e.g. maps/galbraith.yaml.", show_default=False)
]
SetOption = Annotated[
    list[str] | None,
    typer.Option("--set", metavar="KEY=VALUE", help="Set a config key (see 'mailsim config'); repeatable."),
]
NoiseOption = Annotated[
    str | None,
    typer.Option(
        "--noise", metavar="NAME|FILE", help="Noise preset (none, default, seed, harsh) or a YAML config file."
    ),
]
JsonOption = Annotated[bool, typer.Option("--json", help="Print one JSON object on stdout; logs go to stderr.")]


def layered_config(
    world: World, sets: Sequence[str] | None, extra: Sequence[Setting] = (), noise: str | None = None
) -> Config:
    """Defaults, the map's ``defaults:``, the ``--noise`` preset, each ``--set`` in order, then ``extra``."""
    settings = noise_settings(noise) if noise else []
    settings += [parse_setting(text) for text in sets or ()]
    return apply_settings(world.config(), [*settings, *extra])


def err(line: str) -> None:
    """One line on stderr."""
    print(line, file=sys.stderr, flush=True)


def print_json(obj: Any, out: TextIO | None = None) -> None:
    """``obj`` as one JSON object on stdout (no NaN or Infinity: they are not JSON)."""
    json.dump(obj, out or sys.stdout, allow_nan=False, separators=(",", ":"))
    (out or sys.stdout).write("\n")


def check_output(path: Path, suffixes: Sequence[str], what: str) -> None:
    """Refuse, before any work, an output path with the wrong extension or an unwritable folder."""
    if path.suffix.lower() not in suffixes:
        raise OutputError(
            f"{what} {path}: unsupported extension {path.suffix or '(none)'!r}; expected {', '.join(suffixes)}"
        )
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise OutputError(f"{what} {path}: folder {str(folder)!r} does not exist")
    if not os.access(folder, os.W_OK):
        raise OutputError(f"{what} {path}: folder {str(folder)!r} is not writable")
    if path.is_dir():
        raise OutputError(f"{what} {path}: is a directory")


@contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """A temporary file beside ``path`` that replaces it only if the block succeeds.

    A picture half-written when something fails is never left under the name the user asked for.
    """
    fd, tmp = tempfile.mkstemp(
        prefix=f".{path.name}.", suffix=path.suffix, dir=path.parent if str(path.parent) else "."
    )
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_atomic(path: Path, write: Callable[[Path], None], what: str) -> None:
    """Run ``write(tmp)`` and move the result to ``path``; an OS error is an :class:`OutputError`."""
    try:
        with atomic_path(path) as tmp:
            write(tmp)
    except OSError as exc:
        raise OutputError(f"{what} {path}: cannot write: {exc.strerror or exc}") from None
