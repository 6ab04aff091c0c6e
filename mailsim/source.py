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
from dataclasses import field
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

from mailsim.errors import MailsimError, MapError
from mailsim.frozen import frozen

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


@frozen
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
        problem = exc.problem or exc.context or "invalid YAML"
        if isinstance(exc, yaml.composer.ComposerError) and exc.context:  # e.g. a second document
            problem = f"{exc.context}, {problem}"
        start = exc.context_mark
        if (
            start is not None
            and mark is not None
            and start.line < mark.line
            and _STARTED_EARLIER.search(exc.context or "")
        ):
            # an unclosed quote or bracket, a key without its colon: PyYAML notices it lines later, at the
            # next token; the mistake is where that scalar, key or collection began
            problem = f"{problem} (noticed at line {mark.line + 1})"
            mark = start
        where = f"{name}:{mark.line + 1}" if mark is not None else name
        raise MapError(f"{where}: malformed YAML: {problem}") from None
    except yaml.YAMLError as exc:
        raise MapError(f"{name}: malformed YAML: {exc}") from None
    finally:
        loader.dispose()
    return Document(name, data, lines, text)


_STARTED_EARLIER = re.compile(r"while scanning a (simple key|quoted scalar)|while parsing a flow")
"""PyYAML's contexts for a mistake it notices only at a later token (see :func:`parse_yaml`)."""

MAX_VALUES = 100_000
"""Most values (mappings, lists and scalars, each alias counted again) a YAML file may expand to. A
200-office map has about 2,000; a few lines of nested aliases can expand to billions."""


class _Builder:
    """Plain values from a composed YAML node tree, noting the line of every key path.

    An alias is the node it names, built again where it is used: a node met again inside itself (an
    alias of a collection within that collection) is refused, and so is a tree that expands to more
    than :data:`MAX_VALUES` values, so that no file of a few lines can recurse or fill the memory.
    """

    def __init__(self, loader: yaml.SafeLoader, name: str, lines: dict[KeyPath, int]) -> None:
        self.loader, self.name, self.lines = loader, name, lines
        self.inside: set[int] = set()
        self.values = 0

    def build(self, node: yaml.Node, path: KeyPath, line: int) -> Any:
        # A key path's line is the line of its key, so "line: missing key 'path'" points at "line:".
        import yaml

        self.lines[path] = line
        self.values += 1
        if self.values > MAX_VALUES:
            top = path[:1]  # the top-level entry being built: deeper, the path runs through the aliases
            raise MapError(
                f"{self.name}:{self.lines.get(top, line)}: {format_path(top) or 'top level'}: expands (through its "
                f"aliases) to more than {MAX_VALUES:,} values; expected a map, noise or config file"
            )
        if isinstance(node, yaml.ScalarNode):
            return self.scalar(node, path)
        if id(node) in self.inside:
            raise MapError(
                f"{self.name}:{line}: {format_path(path) or 'top level'}: an alias refers to a collection "
                "that contains it; expected values that do not contain themselves"
            )
        self.inside.add(id(node))
        try:
            if isinstance(node, yaml.MappingNode):
                return self.mapping(node, path)
            return [self.build(item, (*path, i), item.start_mark.line + 1) for i, item in enumerate(node.value)]
        finally:
            self.inside.discard(id(node))

    def mapping(self, node: yaml.MappingNode, path: KeyPath) -> dict[str, Any]:
        import yaml

        out: dict[str, Any] = {}
        for key_node, value_node in node.value:
            key_line = key_node.start_mark.line + 1
            where = f"{self.name}:{key_line}: {format_path(path) or 'top level'}"
            if key_node.tag == "tag:yaml.org,2002:merge":
                raise MapError(f"{where}: merge keys (<<) are not supported")
            if not isinstance(key_node, yaml.ScalarNode):  # shown as written: built as any value is
                shown = _Builder(self.loader, self.name, {}).build(key_node, (), key_line)
                raise MapError(f"{where}: key {shown!r} is not a name")
            key = self.scalar(key_node, path)
            if not isinstance(key, str):
                raise MapError(f"{where}: key {key!r} is not a name")
            if key in out:
                raise MapError(f"{self.name}:{key_line}: {format_path((*path, key))}: duplicate key")
            out[key] = self.build(value_node, (*path, key), key_line)
        return out

    def scalar(self, node: yaml.Node, path: KeyPath) -> Any:
        """The value of the scalar ``node``; a bad tag is a MapError."""
        try:
            return self.loader.construct_object(node)
        except (ValueError, TypeError, KeyError, AttributeError, OverflowError):
            where = f"{self.name}:{node.start_mark.line + 1}: {format_path(path) or 'top level'}"
            kind = node.tag.rsplit(":", 1)[-1]
            raise MapError(f"{where}: {node.value!r} is not a valid {kind}") from None
