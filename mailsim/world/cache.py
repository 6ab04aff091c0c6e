"""Validated maps and their rasterised floors, kept on disk so that the next run skips both.

Loading and rasterising a map costs far more than a short episode, and gives the same result every
time for the same file. An entry is keyed by the map's text and the name it was loaded by (error
messages and config origins quote it), the map's resolution, :data:`~mailsim.world.raster.RASTER_VERSION`
and mailsim's version, so an edited map, another resolution or another rasteriser never meets an old
entry. A cached map needs neither PyYAML nor Pillow.

Where: ``$MAILSIM_CACHE_DIR``, else ``$XDG_CACHE_HOME/mailsim``, else ``~/.cache/mailsim`` (one
folder per user, made readable by its owner only). ``MAILSIM_NO_CACHE=1`` (or ``mailsim --no-cache``)
turns the cache off. Each entry is two files, ``<key>.floor.npy`` (the camera's table, memory-mapped
read-only so that processes on one machine share its pages) and ``<key>.map.pickle`` (the validated map
and the floor's transform). Both are written to a temporary name and renamed into place, so concurrent
runs never see half an entry; an entry that cannot be read or does not fit is rebuilt without a word,
and a cache that cannot be written is skipped the same way.
"""

from __future__ import annotations

import hashlib
import os
import pickle
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO

import numpy as np

from mailsim._version import __version__
from mailsim.world.mapspec import MapSpec
from mailsim.world.raster import RASTER_VERSION, Floor

__all__ = ["CACHE_DIR_ENV", "NO_CACHE_ENV", "cache_dir", "cache_enabled", "cached_map"]

CACHE_DIR_ENV = "MAILSIM_CACHE_DIR"
NO_CACHE_ENV = "MAILSIM_NO_CACHE"

Build = Callable[[], tuple[MapSpec, Floor]]


def cache_dir() -> Path:
    """The folder of this user's cache (it may not exist yet)."""
    given = os.environ.get(CACHE_DIR_ENV)
    if given:
        return Path(given)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "mailsim"


def cache_enabled() -> bool:
    """False when ``MAILSIM_NO_CACHE`` is set to anything but ``""`` or ``0``."""
    return os.environ.get(NO_CACHE_ENV, "") in ("", "0")


def entry_key(name: str, text: str, resolution: float | None = None) -> str:
    """The entry of the map ``text`` loaded as ``name``, drawn at ``resolution`` (None: the map's own)."""
    digest = hashlib.sha256()
    for part in ("mailsim floor", __version__, str(RASTER_VERSION), repr(resolution), name, text):
        digest.update(part.encode("utf-8"))
        digest.update(b"\0")
    return digest.hexdigest()[:40]


def cached_map(name: str, text: str, build: Build) -> tuple[MapSpec, Floor]:
    """The validated map and floor of ``text`` (loaded as ``name``): from the cache, or ``build()``-t and
    stored. ``build`` raises for an invalid map, which is then never stored."""
    if not cache_enabled():
        return build()
    folder = cache_dir()
    key = entry_key(name, text)
    found = _read(folder, key)
    if found is not None:
        return found
    spec, floor = build()
    _write(folder, key, spec, floor)
    return spec, floor


def _read(folder: Path, key: str) -> tuple[MapSpec, Floor] | None:
    try:
        with (folder / f"{key}.map.pickle").open("rb") as f:
            spec, shape, resolution, x0, y1 = pickle.load(f)
        # A plain ndarray over the mapped pages: np.memmap's subclass hook would run on every camera gather.
        table = np.load(folder / f"{key}.floor.npy", mmap_mode="r", allow_pickle=False).view(np.ndarray)
        h, w = shape
        if not isinstance(spec, MapSpec) or table.shape != (h * w, 6) or table.dtype != np.uint8:
            return None
        return spec, Floor(table=table, shape=(h, w), resolution=resolution, x0=x0, y1=y1)
    except Exception:  # missing, truncated, from another layout: any of them means "build it again"
        return None


def _write(folder: Path, key: str, spec: MapSpec, floor: Floor) -> None:
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
        # The table first: an entry is only found through its map file, written last.
        _replace(folder / f"{key}.floor.npy", lambda f: np.save(f, np.ascontiguousarray(floor.table)))
        meta = (spec, floor.shape, floor.resolution, floor.x0, floor.y1)
        _replace(folder / f"{key}.map.pickle", lambda f: pickle.dump(meta, f, protocol=pickle.HIGHEST_PROTOCOL))
    except (OSError, pickle.PicklingError):
        pass  # a cache that cannot be written only costs the next run the time it would have saved


def _replace(path: Path, write: Callable[[BinaryIO], object]) -> None:
    """Write ``path`` under a temporary name beside it, then rename it into place."""
    import tempfile  # here, not at the top: a run that reads a warm cache writes nothing

    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
        os.replace(tmp, path)
    finally:
        Path(tmp).unlink(missing_ok=True)
