"""Constants and types the tests share (importable: ``tests`` is on pytest's ``pythonpath``)."""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

ROOT = Path(__file__).resolve().parent.parent
GALBRAITH = ROOT / "maps" / "galbraith.yaml"
REQUIREMENTS = ROOT / "tests" / "requirements"
"""the constraints files: tested.txt (the README's test command installs with it) and lowest.txt"""

_NOT_SOURCE = shutil.ignore_patterns(
    ".git", "build", "dist", "*.egg-info", "__pycache__", ".*_cache", ".venv", "images", "results*", "out"
)


def copy_tree(dest: Path) -> Path:
    """A copy of this tree's sources at ``dest``, to build from without leaving a build/ folder, stale or
    new, in the tree."""
    shutil.copytree(ROOT, dest, ignore=_NOT_SOURCE)
    return dest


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


@dataclass
class CliResult:
    code: int
    out: str
    err: str


def pins(name: str) -> dict[str, Version]:
    """The ``name==version`` lines of the constraints file ``name`` in :data:`REQUIREMENTS`, by canonical name."""
    out: dict[str, Version] = {}
    for line in (REQUIREMENTS / name).read_text(encoding="utf-8").splitlines():
        text = line.split("#", 1)[0].strip()
        if not text:
            continue
        requirement = Requirement(text)
        (spec,) = requirement.specifier  # one exact version a line
        assert spec.operator == "==", line
        out[canonicalize_name(requirement.name)] = Version(spec.version)
    return out
