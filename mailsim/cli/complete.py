"""Shell completion of option values: bundled map names and map files after ``--map``, config keys after
``--set`` and ``--vary`` (and the planners after ``controller.planner=``), the planners after ``--planner``,
the noise presets and YAML files after ``--noise``. Typer's own machinery (``mailsim --install-completion``)
calls these on every TAB. bash splits a word at ``=``, and click then completes nothing after it: the values
after ``KEY=`` are offered in zsh and fish, the keys in every shell.

What only a completion needs (the planners, the presets) is imported when it is asked for, not at every start.
"""

from __future__ import annotations

import os
from pathlib import Path

from mailsim.config import config_keys
from mailsim.world.bundled import SUFFIXES, bundled_maps

__all__ = ["complete_map", "complete_noise", "complete_planner", "complete_setting", "complete_vary"]

Offers = list[tuple[str, str]]
"""What a completion offers: each value with its help."""


def complete_map(incomplete: str) -> Offers:
    """Bundled map names, then YAML files and folders, that start with ``incomplete``."""
    return [(name, "bundled map") for name in bundled_maps() if name.startswith(incomplete)] + _files(
        incomplete, "map file"
    )


def _files(incomplete: str, kind: str) -> Offers:
    """The YAML files (as ``kind``) and the folders that start with ``incomplete``, a path."""
    folder, sep, prefix = incomplete.rpartition(os.sep)
    base = Path(folder + sep) if sep else Path(".")
    try:
        entries = sorted(base.iterdir())
    except OSError:
        return []
    out = []
    for entry in entries:
        if not entry.name.startswith(prefix) or (entry.name.startswith(".") and not prefix.startswith(".")):
            continue
        shown = f"{folder}{sep}{entry.name}"
        if entry.is_dir():
            out.append((shown + os.sep, "folder"))
        elif entry.suffix in SUFFIXES:
            out.append((shown, kind))
    return out


def complete_setting(incomplete: str) -> Offers:
    """``KEY=`` for every config key that starts with ``incomplete``, with its meaning; after
    ``controller.planner=``, the planners."""
    key, eq, value = incomplete.partition("=")
    if eq:  # a value: the planners for the planner's key, else anything the key's kind accepts
        return [(f"{key}={name}", doc) for name, doc in _values(key) if name.startswith(value)]
    return [(f"{key}=", info.doc) for key, info in config_keys().items() if key.startswith(incomplete)]


def complete_vary(incomplete: str) -> Offers:
    """As :func:`complete_setting`, for ``KEY=V1,V2,...``: a value after each comma too."""
    key, eq, values = incomplete.partition("=")
    if not eq:
        return complete_setting(incomplete)
    given, comma, last = values.rpartition(",")
    head, listed = f"{key}={given}{comma}", given.split(",")
    return [(f"{head}{name}", doc) for name, doc in _values(key) if name.startswith(last) and name not in listed]


def complete_planner(incomplete: str) -> Offers:
    """The shipped planners that start with ``incomplete``, each with what it does."""
    return [(name, doc) for name, doc in _planners() if name.startswith(incomplete)]


def complete_noise(incomplete: str) -> Offers:
    """The noise presets, then YAML files and folders, that start with ``incomplete``."""
    from mailsim.presets import PRESETS

    return [(name, "noise preset") for name in PRESETS if name.startswith(incomplete)] + _files(
        incomplete, "noise file"
    )


def _values(key: str) -> Offers:
    """The values worth offering for config key ``key``: the planners for ``controller.planner``."""
    return _planners() if key == "controller.planner" else []


def _planners() -> Offers:
    """Each shipped planner's name and the first line of its docstring."""
    from mailsim.plan import PLANNERS

    out = []
    for name, make in PLANNERS.items():
        made = getattr(make, "__self__", make)  # a classmethod (LoopPlanner.from_context): its class
        out.append((name, (made.__doc__ or "").strip().splitlines()[0].rstrip(".")))
    return out
