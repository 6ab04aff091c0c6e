"""The grid of a sweep: ``--vary KEY=V1,V2,...`` options parsed into axes, and axes into cells.

Each ``--vary`` is one axis; its values are read as YAML (``2,4,8``, ``random,0.5``,
``[0,0.05,0.95],[0,0.1,0.9]``) and checked against the key's type by :mod:`mailsim.config`, so a bad
one is refused before any episode runs. The cells are the cartesian product of the axes in the order
they were given, the last axis varying fastest (as :func:`itertools.product`); a sweep without
``--vary`` has one cell.

>>> grid = parse_vary(["camera.rgb_noise=2,4", "controller.confidence=0.8,0.92"])
>>> len(grid), grid.keys
(4, ('camera.rgb_noise', 'controller.confidence'))
>>> grid.values(1)
(2.0, 0.92)
>>> grid.values(2)
(4.0, 0.8)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from mailsim.config import Setting, check_value, lookup
from mailsim.errors import ConfigError, param
from mailsim.frozen import frozen
from mailsim.source import parse_value

__all__ = ["Axis", "Grid", "format_value", "json_value", "parse_vary"]


@frozen
class Axis:
    """One varied key and its values, each already checked against the key's type."""

    key: str
    values: tuple[Any, ...]


@frozen
class Grid:
    """The axes of a sweep; cell ``i`` is the ``i``-th combination of their values."""

    axes: tuple[Axis, ...] = ()

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(axis.key for axis in self.axes)

    def __len__(self) -> int:
        return math.prod(len(axis.values) for axis in self.axes)

    def values(self, cell: int) -> tuple[Any, ...]:
        """The value of each axis in ``cell``."""
        if not 0 <= cell < len(self):
            raise IndexError(f"cell {cell} is not in a grid of {len(self)} cells")
        out = []
        for axis in reversed(self.axes):
            cell, i = divmod(cell, len(axis.values))
            out.append(axis.values[i])
        return tuple(reversed(out))

    def settings(self, cell: int) -> list[Setting]:
        """The settings that make ``cell``, as ``--vary`` would apply them."""
        return [Setting(key, value, param("vary")) for key, value in zip(self.keys, self.values(cell), strict=True)]

    def to_json(self) -> dict[str, list[Any]]:
        """``{key: [values]}`` in axis order, JSON-ready."""
        return {axis.key: [json_value(v) for v in axis.values] for axis in self.axes}


def parse_vary(texts: Sequence[str]) -> Grid:
    """The grid of ``--vary`` options; any problem is a one-line :class:`ConfigError`."""
    axes: list[Axis] = []
    for text in texts:
        axis = _parse_axis(text)
        if any(a.key == axis.key for a in axes):
            raise ConfigError(
                f"{param('vary')} {axis.key}: key given twice; list all its values in one {param('vary')}"
            )
        axes.append(axis)
    return Grid(tuple(axes))


def _parse_axis(text: str) -> Axis:
    key, sep, raw = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ConfigError(f"{param('vary')} {text}: expected KEY=V1,V2,..., e.g. camera.rgb_noise=2,4,8")
    info = lookup(key, f"{param('vary')} {text}")
    example = f"e.g. {key}={_example(info.default)}"
    if not raw.strip():
        raise ConfigError(f"{param('vary')} {text}: expected at least one value after '=', {example}")
    compact = raw.replace(" ", "")
    if compact.startswith(",") or compact.endswith(",") or ",," in compact:  # YAML would drop it silently
        raise ConfigError(f"{param('vary')} {text}: a value between commas is empty, {example}")
    items = parse_value(f"[{raw}]")
    if not isinstance(items, list):
        raise ConfigError(f"{param('vary')} {text}: cannot read {raw!r} as a comma-separated list of values, {example}")
    if not items:
        raise ConfigError(f"{param('vary')} {text}: expected at least one value after '=', {example}")
    values: list[Any] = []
    for item in items:
        value = check_value(info, item, f"{param('vary')} {key}")
        if value in values:
            raise ConfigError(f"{param('vary')} {key}: value {format_value(value)} is listed twice")
        values.append(value)
    return Axis(key, tuple(values))


def _example(default: Any) -> str:
    if isinstance(default, float) and not isinstance(default, bool):
        return f"{default:g},{default * 2:g}" if default else "0,1"
    if isinstance(default, tuple):
        return "[" + ",".join(f"{v:g}" for v in default) + "]"
    return "random,0.5" if isinstance(default, str) else format_value(default)


def format_value(value: Any) -> str:
    """``value`` as ``--set KEY=<it>`` reads it back (floats in full precision).

    >>> format_value(0.1), format_value(1e-05), format_value("random"), format_value((0.0, 0.05, 0.95))
    ('0.1', '1e-05', 'random', '0.0,0.05,0.95')
    """
    if value is None:
        return "null"
    if isinstance(value, tuple | list):
        return ",".join(format_value(v) for v in value)
    if isinstance(value, float):
        return repr(value)
    return str(value)


def json_value(value: Any) -> Any:
    """``value`` as JSON holds it: tuples become lists."""
    return [json_value(v) for v in value] if isinstance(value, tuple | list) else value
