"""Shell completion of option values: bundled map names and map files after ``--map``, config keys after
``--set``. Typer's own machinery (``mailsim --install-completion``) calls these on every TAB."""

from __future__ import annotations

import os
from pathlib import Path

from mailsim.config import config_keys
from mailsim.world.bundled import SUFFIXES, bundled_maps

__all__ = ["complete_map", "complete_setting"]


def complete_map(incomplete: str) -> list[tuple[str, str]]:
    """Bundled map names, then YAML files and folders, that start with ``incomplete``."""
    out = [(name, "bundled map") for name in bundled_maps() if name.startswith(incomplete)]
    folder, sep, prefix = incomplete.rpartition(os.sep)
    base = Path(folder + sep) if sep else Path(".")
    try:
        entries = sorted(base.iterdir())
    except OSError:
        return out
    for entry in entries:
        if not entry.name.startswith(prefix) or (entry.name.startswith(".") and not prefix.startswith(".")):
            continue
        shown = f"{folder}{sep}{entry.name}"
        if entry.is_dir():
            out.append((shown + os.sep, "folder"))
        elif entry.suffix in SUFFIXES:
            out.append((shown, "map file"))
    return out


def complete_setting(incomplete: str) -> list[tuple[str, str]]:
    """``KEY=`` for every config key that starts with ``incomplete``, with its meaning."""
    if "=" in incomplete:
        return []  # a value: anything the key's kind accepts
    return [(f"{key}=", info.doc) for key, info in config_keys().items() if key.startswith(incomplete)]
