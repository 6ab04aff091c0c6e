"""Validated maps and their rasterised floors, kept on disk so that the next run skips both.

Loading and rasterising a map costs far more than a short episode, and gives the same result every
time for the same file. An entry is keyed by the map's text and the name it was loaded by (error
messages and config origins quote it), the map's resolution, :data:`~mailsim.world.raster.RASTER_VERSION`
and mailsim's version, so an edited map, another resolution or another rasteriser never meets an old
entry. A cached map needs neither PyYAML nor Pillow.

Where: ``$MAILSIM_CACHE_DIR``, else ``$XDG_CACHE_HOME/mailsim``, else ``~/.cache/mailsim`` (one
folder per user, made readable by its owner only). ``MAILSIM_NO_CACHE=1`` (or ``mailsim --no-cache``)
turns the cache off. Each entry is two files of data only, read without running anything they hold:
``<key>.floor.npy`` (the camera's table, loaded with ``allow_pickle=False`` and memory-mapped read-only so
that processes on one machine share its pages) and ``<key>.map.json`` (the validated map and the floor's
transform; the loop is built again from its path). Both are written to a temporary name and renamed into
place, so concurrent runs never see half an entry; an entry that cannot be read, does not parse or does not
fit is rebuilt without a word, and a cache that cannot be written is skipped the same way.

A cache folder that is not the user's own, or that others can write (group or world), is not used: whoever
can write it decides what every later run loads. mailsim says so once (a :class:`~mailsim.errors.MailsimWarning`),
and its own child processes (a sweep's workers) go without it quietly.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from mailsim._version import __version__
from mailsim.config import Setting
from mailsim.errors import MailsimWarning
from mailsim.world.geometry import build_loop
from mailsim.world.mapspec import MapSpec, Office
from mailsim.world.raster import RASTER_VERSION, Floor

__all__ = ["CACHE_DIR_ENV", "NO_CACHE_ENV", "cache_dir", "cache_enabled", "cached_map"]

CACHE_DIR_ENV = "MAILSIM_CACHE_DIR"
NO_CACHE_ENV = "MAILSIM_NO_CACHE"
_REFUSED_ENV = "_MAILSIM_CACHE_REFUSED"
"""the folder this process refused (and warned of), for its child processes to go without quietly"""
FORMAT = 1
"""the layout of a ``.map.json`` entry"""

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
    if not _trusted(folder):
        return build()
    key = entry_key(name, text)
    found = _read(folder, key)
    if found is not None:
        return found
    spec, floor = build()
    _write(folder, key, spec, floor)
    return spec, floor


def _trusted(folder: Path) -> bool:
    """Whether ``folder`` may hold the cache: made (readable by its owner only) when missing, it must be a
    folder of this user's that no one else can write. One that cannot be made is skipped without a word;
    one that is not safe is refused with a warning, once."""
    if os.environ.get(_REFUSED_ENV) == str(folder):
        return False
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
        found = folder.stat()
    except OSError:
        return False  # a cache that cannot be written only costs the next run the time it would have saved
    problem = _unsafe(found)
    if problem is None:
        return True
    os.environ[_REFUSED_ENV] = str(folder)
    warnings.warn(
        f"not using the map cache {folder}: {problem}, and mailsim would load what it holds; maps are loaded "
        f"afresh (set {CACHE_DIR_ENV} to a folder only you can write, or {NO_CACHE_ENV}=1)",
        MailsimWarning,
        stacklevel=2,
    )
    return False


def _unsafe(found: os.stat_result) -> str | None:
    """What makes a cache folder with this ``stat`` unsafe to read from, or None."""
    getuid = getattr(os, "getuid", None)  # (POSIX: Windows folders are guarded by ACLs instead)
    if getuid is not None and found.st_uid != getuid():
        return f"it belongs to another user (uid {found.st_uid})"
    if found.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        return f"others can write it ({stat.filemode(found.st_mode)})"
    return None


def _read(folder: Path, key: str) -> tuple[MapSpec, Floor] | None:
    try:
        data = json.loads((folder / f"{key}.map.json").read_bytes())
        if data["format"] != FORMAT:
            return None
        spec = _spec_from(data["spec"])
        transform = data["floor"]
        h, w = (int(n) for n in transform["shape"])
        # A plain ndarray over the mapped pages: np.memmap's subclass hook would run on every camera gather.
        table = np.load(folder / f"{key}.floor.npy", mmap_mode="r", allow_pickle=False).view(np.ndarray)
        if table.shape != (h * w, 6) or table.dtype != np.uint8:
            return None
        resolution, x0, y1 = (_number(transform[k]) for k in ("resolution", "x0", "y1"))
        return spec, Floor(table=table, shape=(h, w), resolution=resolution, x0=x0, y1=y1)
    except Exception:  # missing, truncated, not JSON, from another layout: any of them means "build it again"
        return None


def _write(folder: Path, key: str, spec: MapSpec, floor: Floor) -> None:
    data = {
        "format": FORMAT,
        "spec": _spec_data(spec),
        "floor": {"shape": list(floor.shape), "resolution": floor.resolution, "x0": floor.x0, "y1": floor.y1},
    }
    try:
        text = json.dumps(data, allow_nan=False, separators=(",", ":"))
        if _spec_from(json.loads(text)["spec"]) != spec:  # (a default's value JSON cannot carry, say)
            return
    except (TypeError, ValueError):
        return
    try:
        # The table first: an entry is only found through its map file, written last.
        _replace(folder / f"{key}.floor.npy", lambda f: np.save(f, np.ascontiguousarray(floor.table)))
        _replace(folder / f"{key}.map.json", lambda f: f.write(text.encode("utf-8")))
    except OSError:
        pass  # a cache that cannot be written only costs the next run the time it would have saved


def _spec_data(spec: MapSpec) -> dict[str, Any]:
    """``spec`` as JSON-ready data (its loop left out: :func:`_spec_from` builds it again from the path)."""
    return {
        "name": spec.name,
        "description": spec.description,
        "source": spec.source,
        "resolution": spec.resolution,
        "floor": list(spec.floor),
        "palette": {name: list(rgb) for name, rgb in spec.palette.items()},
        "line_colour": list(spec.line_colour),
        "line_width": spec.line_width,
        "corner_radius": spec.corner_radius,
        "path": [list(point) for point in spec.path],
        "doors": spec.doors,
        "offices": [[o.id, o.colour, o.s, o.length, o.width] for o in spec.offices],
        "defaults": [[s.key, s.value, s.where, s.label] for s in spec.defaults],
    }


def _spec_from(data: dict[str, Any]) -> MapSpec:
    """The map of :func:`_spec_data`'s ``data``. Raises (KeyError, TypeError, ValueError) for anything else."""
    path = tuple((_number(x), _number(y)) for x, y in data["path"])
    radius = _number(data["corner_radius"])
    return MapSpec(
        name=_text(data["name"]),
        description=_text(data["description"]),
        source=_text(data["source"]),
        resolution=_number(data["resolution"]),
        floor=_rgb(data["floor"]),
        palette={_text(name): _rgb(rgb) for name, rgb in data["palette"].items()},
        line_colour=_rgb(data["line_colour"]),
        line_width=_number(data["line_width"]),
        corner_radius=radius,
        path=path,
        doors=_text(data["doors"]),
        offices=tuple(
            Office(_integer(i), _text(colour), _number(s), _number(length), _number(width))
            for i, colour, s, length, width in data["offices"]
        ),
        defaults=tuple(
            Setting(_text(k), value, _text(where), _text(label)) for k, value, where, label in data["defaults"]
        ),
        loop=build_loop(list(path), radius),
    )


def _text(value: Any) -> str:
    if not isinstance(value, str):
        raise TypeError(value)
    return value


def _integer(value: Any) -> int:
    if not isinstance(value, int) or isinstance(value, bool):
        raise TypeError(value)
    return value


def _number(value: Any) -> float:
    if not isinstance(value, int | float) or isinstance(value, bool):
        raise TypeError(value)
    return float(value)


def _rgb(value: Any) -> tuple[int, int, int]:
    r, g, b = (_integer(c) for c in value)
    return r, g, b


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
