"""Writing output files: checked before any work, replaced only once complete.

Every picture and table mailsim writes goes through :func:`save_atomic`, so a file half-written when
something fails is never left under the name the user asked for.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path

from mailsim.errors import OutputError
from mailsim.stops import held

__all__ = ["check_output", "save_atomic"]


def _name(path: Path, what: str) -> str:
    return f"{what} {path}" if what else str(path)


def check_output(path: Path, suffixes: Sequence[str], what: str = "") -> str:
    """``path``'s suffix (lower case) if it is one of ``suffixes`` and its folder is writable.

    Otherwise an :class:`OutputError`, e.g. ``--out map.gif: unsupported extension '.gif'; expected .png``;
    ``what`` names the option the path came from.
    """
    name = _name(path, what)
    suffix = path.suffix.lower()
    if suffix not in suffixes:
        raise OutputError(f"{name}: unsupported extension {path.suffix or '(none)'!r}; expected {', '.join(suffixes)}")
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise OutputError(f"{name}: folder {str(folder)!r} does not exist")
    if path.is_dir():
        raise OutputError(f"{name}: is a directory")
    _probe(folder, path, name)
    return suffix


def _probe(folder: Path, path: Path, name: str) -> None:
    """Refuse a ``folder`` that a file cannot be made in, by making one (and removing it): the permission bits
    do not tell for root, nor for a read-only file system."""
    import tempfile  # here, not at the top: most runs write no file

    probe = None
    try:
        with held():  # a stop cannot fall between making the file and knowing its name
            fd, probe = tempfile.mkstemp(prefix=f".{path.name}.", dir=folder)
            os.close(fd)
    except OSError as exc:
        raise OutputError(f"{name}: folder {str(folder)!r} is not writable ({exc.strerror or exc})") from None
    finally:
        if probe is not None:
            os.unlink(probe)


def save_atomic(path: Path, write: Callable[[Path], object], what: str = "") -> None:
    """Run ``write(tmp)`` on a temporary file beside ``path``, then move it to ``path``.

    The file is synced to disk before it replaces ``path``, so after a crash ``path`` holds either the
    old content or the new. An OS error becomes an :class:`OutputError`; the temporary file never
    outlives the call.
    """
    import tempfile  # here, not at the top: most runs write no file

    folder = path.parent if str(path.parent) else Path(".")
    tmp = None
    try:
        with held():  # a stop cannot fall between making the file and knowing its name
            fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=folder)
            os.close(fd)
            tmp = Path(name)
        write(tmp)
        with tmp.open("rb") as f:
            os.fsync(f.fileno())
        # mkstemp makes the file readable by its owner only; give it the mode a plain open() would.
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except OSError as exc:
        raise OutputError(f"{_name(path, what)}: cannot write: {exc.strerror or exc}") from None
    finally:
        if tmp is not None:
            tmp.unlink(missing_ok=True)


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask
