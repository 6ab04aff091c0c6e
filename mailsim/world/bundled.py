"""The maps that ship with mailsim, and ``--map PATH|NAME`` resolved to a file.

The repository keeps the maps in its top-level ``maps/`` folder; the wheel installs that folder as the
package ``mailsim.maps`` (``package-dir`` in ``pyproject.toml``), so the import system finds
them in an editable install and in an installed wheel alike. A source checkout that was never installed
falls back to the ``maps/`` folder beside the ``mailsim`` package.

A reference resolves the same way for every command: a path that exists is that file (whatever it is:
:func:`mailsim.source.load_yaml` refuses what is not a regular file); otherwise a bare name, with or
without ``.yaml``, is the bundled map of that name; otherwise it is an error that names the bundled maps
(and suggests ``m.yaml`` for ``m`` when that file exists).
"""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

from mailsim.errors import MapError, closest

__all__ = ["MAPS_PACKAGE", "bundled_maps", "map_name", "resolve_map"]

MAPS_PACKAGE = "mailsim.maps"
"""The package the wheel installs the repository's ``maps/`` folder as."""
SUFFIXES = (".yaml", ".yml")


def _maps_folder() -> Path | None:
    # The package's folder as the import system locates it, without importing importlib.resources
    # (and the zipfile and tempfile it brings) at every start: the maps are files in a folder or nowhere.
    spec = importlib.util.find_spec(MAPS_PACKAGE)
    locations = spec.submodule_search_locations if spec is not None else None
    for location in locations or ():
        root = Path(location)
        if root.is_dir():
            return root
    checkout = Path(__file__).resolve().parent.parent.parent / "maps"  # a checkout that was never installed
    return checkout if checkout.is_dir() else None


def bundled_maps() -> dict[str, Path]:
    """Every bundled map: its name (the file's stem) -> its file, sorted by name."""
    folder = _maps_folder()
    if folder is None:
        return {}
    files = [p for p in folder.iterdir() if p.suffix in SUFFIXES and p.is_file() and not p.name.startswith(".")]
    return {p.stem: p for p in sorted(files, key=lambda p: p.stem)}


def map_name(ref: str | os.PathLike[str]) -> str | None:
    """The bundled map's name ``ref`` spells (``"galbraith"`` or ``"galbraith.yaml"``), or None.

    >>> map_name("galbraith.yaml"), map_name("maps/galbraith.yaml"), map_name("no-such-map")
    ('galbraith', None, None)
    """
    text = os.fspath(ref)
    if not text or os.sep in text or (os.altsep and os.altsep in text):
        return None  # a path with a folder in it names a file, never a bundled map
    stem = text
    for suffix in SUFFIXES:
        if text.endswith(suffix):
            stem = text[: -len(suffix)]
    return stem if stem in bundled_maps() else None


def resolve_map(ref: str | os.PathLike[str]) -> Path:
    """The file ``ref`` names: a path that exists, else the bundled map of that name.

    A miss is a :class:`MapError` that lists the bundled maps, with "did you mean" when one is close.
    """
    path = Path(ref)
    if os.path.lexists(path):
        return path
    name = map_name(ref)
    maps = bundled_maps()
    if name is not None:
        return maps[name]
    stem = path.name
    for suffix in SUFFIXES:
        stem = stem.removesuffix(suffix)
    # a map file beside the name (m.yaml for m) first: it is what a user who wrote --map m most likely meant
    files = [] if path.name.endswith(SUFFIXES) else [f"{path}{s}" for s in SUFFIXES if Path(f"{path}{s}").is_file()]
    match = files[0] if files else closest(stem, maps)
    hint = f" Did you mean {match!r}?" if match else ""
    listed = ", ".join(maps) if maps else "none are installed"
    raise MapError(
        f"{os.fspath(ref)}: no such file, nor a bundled map of that name; "
        f"expected a map file or a bundled map ({listed}).{hint}"
    )
