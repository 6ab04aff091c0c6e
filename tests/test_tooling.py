"""The project's own checks run with the tests, so a lint or type error fails CI like a broken test."""

from __future__ import annotations

import importlib.metadata
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from support import ROOT


def _tool(name: str) -> list[str]:
    # Beside the interpreter running the tests first: that is the environment the test extra went into.
    found = shutil.which(name, path=str(Path(sys.executable).parent)) or shutil.which(name)
    if found is None:
        pytest.fail(f"{name} is not installed; install the test extra: pip install -e '.[test]'")
    return [found]


@pytest.mark.parametrize(
    "command",
    [["ruff", "check", "."], ["ruff", "format", "--check", "."], ["mypy"]],
    ids=["ruff-check", "ruff-format", "mypy"],
)
def test_tool_is_clean(command: list[str]) -> None:
    done = subprocess.run([*_tool(command[0]), *command[1:]], cwd=ROOT, capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stdout + done.stderr


def test_public_api_is_importable() -> None:
    import mailsim

    missing = [name for name in mailsim.__all__ if not hasattr(mailsim, name)]
    assert missing == []
    assert set(mailsim.__all__) == {*mailsim._WHERE, "__version__"}  # every lazily loaded name is public


def test_the_installed_version_is_the_packages() -> None:
    import mailsim

    assert importlib.metadata.version("mailsim") == mailsim.__version__
