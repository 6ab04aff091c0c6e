"""YAML documents that remember where each value came from.

:func:`load_yaml` parses a file into plain Python values (dicts, lists, scalars) and keeps, for every
key path, the line it was written on, so that a validator can say ``galbraith.yaml:14: offices[3].colour:
...`` instead of just "invalid map".
"""

from __future__ import annotations

import os
import re
import stat
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

from mailsim.errors import MailsimError, MapError

if TYPE_CHECKING:
    import yaml

__all__ = [
    "MAX_BYTES",
    "Document",
    "KeyPath",
    "format_path",
    "load_yaml",
    "parse_value",
    "parse_yaml",
    "read_text",
]


@cache
def _loader_class() -> type[yaml.SafeLoader]:
    """:data:`Loader`, made on first use: PyYAML loads only when YAML is read (a cached map needs none)."""
    import yaml

    class Loader(yaml.SafeLoader):
        """PyYAML's safe loader, reading ``1e-3`` as a float as YAML 1.2 does (YAML 1.1 wants ``1.0e-3``)."""

    Loader.add_implicit_resolver(
        "tag:yaml.org,2002:float",
        re.compile(r"^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$"),
        list("-+0123456789."),
    )
    return Loader


def __getattr__(name: str) -> Any:
    """``Loader``: PyYAML's safe loader reading ``1e-3`` as a float, as YAML 1.2 does (PEP 562)."""
    if name == "Loader":
        return _loader_class()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def parse_value(text: str) -> Any:
    """``text`` read as one YAML value (``"5"`` -> 5, ``"1e-3"`` -> 0.001, ``"random"`` -> ``"random"``);
    text that is not valid YAML is returned as it is.

    >>> parse_value("1e-3"), parse_value("[1, 2]"), parse_value("a: b: c")
    (0.001, [1, 2], 'a: b: c')
    """
    import yaml

    try:
        return yaml.load(text, Loader=_loader_class())
    except yaml.YAMLError:
        return text


KeyPath = tuple[str | int, ...]


def format_path(path: KeyPath) -> str:
    """``("offices", 3, "colour")`` -> ``"offices[3].colour"``."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else part
    return out


@dataclass(frozen=True)
class Document:
    """A parsed YAML file: its data and the line of every key path in it."""

    name: str
    data: Any
    lines: Mapping[KeyPath, int] = field(default_factory=dict)
    text: str = ""
    """the YAML text it was parsed from"""

    def line(self, path: KeyPath) -> int | None:
        """The 1-based line of ``path``, or of its nearest ancestor that has one."""
        while True:
            if path in self.lines:
                return self.lines[path]
            if not path:
                return None
            path = path[:-1]

    def where(self, path: KeyPath) -> str:
        """``"file.yaml:14"`` for ``path``."""
        line = self.line(path)
        return f"{self.name}:{line}" if line is not None else self.name

    def error(self, path: KeyPath, message: str, kind: Callable[[str], MailsimError] = MapError) -> MailsimError:
        """An error of ``kind`` that reads ``file:line: key.path: message``."""
        key = format_path(path)
        return kind(f"{self.where(path)}: {key}: {message}" if key else f"{self.where(path)}: {message}")


MAX_BYTES = 4 * 1024 * 1024
"""Largest YAML file mailsim reads (a map, a noise or config file), bytes. The Galbraith map is 3 kB and
a generated map of 200 offices about 15 kB, so 4 MiB is no sane map: it is a wrong file, refused before
it is read to the end."""

_KINDS = (
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISFIFO, "a named pipe (FIFO)"),
    (stat.S_ISSOCK, "a socket"),
)


def load_yaml(path: str | Path) -> Document:
    """Read and parse ``path``; any problem is a :class:`MapError` naming the file (and line).

    Only a regular file of at most :data:`MAX_BYTES` is read: a device (``/dev/zero``), a FIFO or a
    directory is refused before it is opened for reading, so none of them can block or read forever.
    """
    return parse_yaml(read_text(path), str(path))


def read_text(path: str | Path) -> str:
    """The UTF-8 text of ``path``, read as :func:`load_yaml` reads it, with the same errors."""
    name = str(path)
    try:
        data = _read_bounded(Path(path), name, MAX_BYTES)
        text = data.decode("utf-8")
    except FileNotFoundError:
        raise MapError(f"{name}: no such file") from None
    except IsADirectoryError:
        raise MapError(f"{name}: is a directory, expected a YAML file") from None
    except UnicodeDecodeError as exc:
        raise MapError(f"{name}: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise MapError(f"{name}: cannot read: {exc.strerror or exc}") from None
    return text


def _refuse(name: str, info: os.stat_result, limit: int) -> None:
    """A :class:`MapError` unless ``info`` is a regular file of at most ``limit`` bytes."""
    if stat.S_ISDIR(info.st_mode):
        raise IsADirectoryError
    if not stat.S_ISREG(info.st_mode):
        kind = next((k for test, k in _KINDS if test(info.st_mode)), "not a file")
        raise MapError(f"{name}: not a regular file; got {kind}, expected a YAML file")
    if info.st_size > limit:
        _too_large(name, info.st_size, limit)


def _too_large(name: str, size: int, limit: int, more: bool = False) -> None:
    got = f"more than {limit:,}" if more else f"{size:,}"
    mib = f" ({limit >> 20} MiB)" if limit >= 1 << 20 else ""
    raise MapError(f"{name}: too large for a map or config file; got {got} bytes, expected at most {limit:,}{mib}")


def _read_bounded(path: Path, name: str, limit: int) -> bytes:
    """The bytes of the regular file ``path``, reading at most ``limit + 1`` of them."""
    _refuse(name, os.stat(path), limit)  # before opening: opening a FIFO blocks, a device may act
    # O_NONBLOCK: should the path have been swapped for a FIFO since, opening it still does not block.
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    with os.fdopen(fd, "rb") as f:
        _refuse(name, os.fstat(f.fileno()), limit)
        data = f.read(limit + 1)
    if len(data) > limit:  # it grew while being read, or its size was not what stat said
        _too_large(name, len(data), limit, more=True)
    return data


def parse_yaml(text: str, name: str = "<string>") -> Document:
    """Parse YAML ``text``; ``name`` is used in error messages."""
    import yaml

    loader = _loader_class()(text)
    try:
        node = loader.get_single_node()
        lines: dict[KeyPath, int] = {}
        data = None if node is None else _Builder(loader, name, lines).build(node, (), node.start_mark.line + 1)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"{name}:{mark.line + 1}" if mark is not None else name
        problem = exc.problem or exc.context or "invalid YAML"
        if isinstance(exc, yaml.composer.ComposerError) and exc.context:  # e.g. a second document
            problem = f"{exc.context}, {problem}"
        raise MapError(f"{where}: malformed YAML: {problem}") from None
    except yaml.YAMLError as exc:
        raise MapError(f"{name}: malformed YAML: {exc}") from None
    finally:
        loader.dispose()
    return Document(name, data, lines, text)


class _Builder:
    """Plain values from a composed YAML node tree, noting the line of every key path."""

    def __init__(self, loader: yaml.SafeLoader, name: str, lines: dict[KeyPath, int]) -> None:
        self.loader, self.name, self.lines = loader, name, lines

    def build(self, node: yaml.Node, path: KeyPath, line: int) -> Any:
        # A key path's line is the line of its key, so "line: missing key 'path'" points at "line:".
        import yaml

        self.lines[path] = line
        if isinstance(node, yaml.MappingNode):
            out: dict[str, Any] = {}
            for key_node, value_node in node.value:
                key_line = key_node.start_mark.line + 1
                where = f"{self.name}:{key_line}"
                if key_node.tag == "tag:yaml.org,2002:merge":
                    raise MapError(f"{where}: {format_path(path) or 'top level'}: merge keys (<<) are not supported")
                key = self.scalar(key_node, path)
                if not isinstance(key, str):
                    raise MapError(f"{where}: {format_path(path) or 'top level'}: key {key!r} is not a name")
                if key in out:
                    raise MapError(f"{where}: {format_path((*path, key))}: duplicate key")
                out[key] = self.build(value_node, (*path, key), key_line)
            return out
        if isinstance(node, yaml.SequenceNode):
            return [self.build(item, (*path, i), item.start_mark.line + 1) for i, item in enumerate(node.value)]
        return self.scalar(node, path)

    def scalar(self, node: yaml.Node, path: KeyPath) -> Any:
        """The value of ``node`` (deeply, for a collection used as a key); a bad tag is a MapError."""
        try:
            return self.loader.construct_object(node, deep=True)
        except (ValueError, TypeError, KeyError, AttributeError, OverflowError):
            where = f"{self.name}:{node.start_mark.line + 1}: {format_path(path) or 'top level'}"
            kind = node.tag.rsplit(":", 1)[-1]
            raise MapError(f"{where}: {node.value!r} is not a valid {kind}") from None
