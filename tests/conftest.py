"""Shared fixtures: the shipped map (loaded once), a writer for small YAML maps, and the CLI."""

from __future__ import annotations

import textwrap
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from mailsim.cli import main
from mailsim.sim import World

ROOT = Path(__file__).resolve().parent.parent
GALBRAITH = ROOT / "maps" / "galbraith.yaml"

SMALL_MAP = """\
name: small
resolution: 0.01
palette:
  red: [255, 0, 0]
  blue: [0, 0, 255]
line:
  width: 0.03
  corner_radius: 0.3
  path: [[0, 0], [3, 0], [3, 2], [0, 2], [0, 0]]
offices:
  - {colour: red, at: [1, 0]}
  - {colour: blue, at: [2, 0]}
  - {colour: red, at: [3, 1]}
  - {colour: blue, at: [1.5, 2]}
"""
"""A valid small map: a 3 x 2 m counter-clockwise loop with four offices of two colours."""


@pytest.fixture(scope="session")
def galbraith() -> World:
    """The shipped Galbraith map, loaded and rasterised once for the whole session."""
    return World.load(GALBRAITH)


@pytest.fixture
def write_map(tmp_path: Path) -> Callable[[str], Path]:
    """Write YAML text (dedented) to a file in ``tmp_path`` and return its path."""
    counter = iter(range(1_000_000))

    def write(text: str, name: str | None = None) -> Path:
        path = tmp_path / (name or f"map{next(counter)}.yaml")
        path.write_text(textwrap.dedent(text), encoding="utf-8")
        return path

    return write


@dataclass
class CliResult:
    code: int
    out: str
    err: str


@pytest.fixture
def cli(capsys: pytest.CaptureFixture[str]) -> Callable[..., CliResult]:
    """Run ``mailsim ARGS...`` in-process through the real entry point; returns code, stdout, stderr."""

    def run(*args: str | Path) -> CliResult:
        code = main([str(a) for a in args])
        captured = capsys.readouterr()
        return CliResult(code, captured.out, captured.err)

    return run
