"""Shared fixtures: the shipped map (loaded once), a writer for small YAML maps, and the CLI."""

from __future__ import annotations

import os
import textwrap
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from hypothesis import settings
from support import GALBRAITH, SMALL_MAP, CliResult

from mailsim.cli import main
from mailsim.sim import World

__all__ = ["GALBRAITH", "SMALL_MAP", "CliResult"]

# The property tests draw the same examples at every run, as the rest of the suite runs the same seeds: a change is
# judged by what it changed, not by a draw. MAILSIM_HYPOTHESIS=explore draws afresh, to look for new failures.
settings.register_profile("repeatable", derandomize=True, database=None)
settings.register_profile("explore")
settings.load_profile("explore" if os.environ.get("MAILSIM_HYPOTHESIS") == "explore" else "repeatable")


@pytest.fixture(scope="session", autouse=True)
def _cache_in_tmp(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """Maps cached by the tests (and by the commands they start) go to a folder of their own."""
    before = os.environ.get("MAILSIM_CACHE_DIR")
    os.environ["MAILSIM_CACHE_DIR"] = str(tmp_path_factory.mktemp("cache"))
    yield
    if before is None:
        del os.environ["MAILSIM_CACHE_DIR"]
    else:
        os.environ["MAILSIM_CACHE_DIR"] = before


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


@pytest.fixture
def cli(capsys: pytest.CaptureFixture[str]) -> Callable[..., CliResult]:
    """Run ``mailsim ARGS...`` in-process through the real entry point; returns code, stdout, stderr."""

    def run(*args: str | Path) -> CliResult:
        code = main([str(a) for a in args])
        captured = capsys.readouterr()
        return CliResult(code, captured.out, captured.err)

    return run
