"""YAML documents that remember where each value came from.

:func:`load_yaml` parses a file into plain Python values (dicts, lists, scalars) and keeps, for every
key path, the line it was written on, so that a validator can say ``galbraith.yaml:14: offices[3].colour:
...`` instead of just "invalid map".
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from mailsim.errors import MailsimError, MapError

__all__ = ["Document", "KeyPath", "format_path", "load_yaml", "parse_yaml"]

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


def load_yaml(path: str | Path) -> Document:
    """Read and parse ``path``; any problem is a :class:`MapError` naming the file (and line)."""
    name = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MapError(f"{name}: no such file") from None
    except IsADirectoryError:
        raise MapError(f"{name}: is a directory, expected a YAML file") from None
    except UnicodeDecodeError as exc:
        raise MapError(f"{name}: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise MapError(f"{name}: cannot read: {exc.strerror or exc}") from None
    return parse_yaml(text, name)


def parse_yaml(text: str, name: str = "<string>") -> Document:
    """Parse YAML ``text``; ``name`` is used in error messages."""
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        lines: dict[KeyPath, int] = {}
        data = None if node is None else _build(loader, node, (), lines, name)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"{name}:{mark.line + 1}" if mark is not None else name
        problem = exc.problem or exc.context or "invalid YAML"
        raise MapError(f"{where}: malformed YAML: {problem}") from None
    except yaml.YAMLError as exc:
        raise MapError(f"{name}: malformed YAML: {exc}") from None
    finally:
        loader.dispose()
    return Document(name, data, lines)


def _build(loader: yaml.SafeLoader, node: yaml.Node, path: KeyPath, lines: dict[KeyPath, int], name: str) -> Any:
    lines[path] = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        out: dict[str, Any] = {}
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node)
            where = f"{name}:{key_node.start_mark.line + 1}"
            if not isinstance(key, str):
                raise MapError(f"{where}: {format_path(path) or 'top level'}: key {key!r} is not a name")
            if key in out:
                raise MapError(f"{where}: {format_path((*path, key))}: duplicate key")
            out[key] = _build(loader, value_node, (*path, key), lines, name)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_build(loader, item, (*path, i), lines, name) for i, item in enumerate(node.value)]
    return loader.construct_object(node)
