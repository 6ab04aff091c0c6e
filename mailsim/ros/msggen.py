"""Writes the simulated ROS's message definitions (``sim/_mailsim_ros/msgdefs_ros1.py``, ``msgdefs_ros2.py``)
from rosbags' typestores.

    python -m mailsim.ros.msggen          # rewrite the tables
    python -m mailsim.ros.msggen --check  # exit 1 if a table is not what the typestores give

The node's process cannot import rosbags (it runs on any Python from 3.8, standard library only), so the
definitions are written out once, at development time, as plain Python: for ROS 1 (rosbags' ``ros1_noetic``
store) and ROS 2 (``ros2_jazzy``), every message type of :data:`PACKAGES` and of the packages they use, as
its ``.msg`` text, a table for each (a node's process imports only its own). The simulated ``std_msgs``,
``geometry_msgs``, ... of both make their classes from them; ``tests/test_ros_messages.py`` regenerates them
and compares, so that they cannot drift.

The text of a type is one line per constant, ``TYPE NAME=VALUE``, then one per field, ``TYPE NAME``, in the
.msg file's order. Types are as the client library names them: ROS 1's as genpy's ``_slot_types`` have them
(``time``, ``std_msgs/Header``, ``float64[36]``, ``uint8[]``), ROS 2's with their full names
(``builtin_interfaces/msg/Time``) and bounds (``rcl_interfaces/msg/IntegerRange[<=1]``, ``string<=255``). A
ROS 2 field that the .msg gives a default value has it after its name, as a Python literal (the typestores
keep no defaults: :data:`DEFAULTS` says them).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from rosbags.interfaces import Nodetype
from rosbags.typesys import Stores, get_typestore

if TYPE_CHECKING:
    from rosbags.interfaces.typing import Constdefs, Fielddefs, FieldDesc

RUNTIME = Path(__file__).resolve().parent / "sim" / "_mailsim_ros"

TABLES = {Stores.ROS1_NOETIC: RUNTIME / "msgdefs_ros1.py", Stores.ROS2_JAZZY: RUNTIME / "msgdefs_ros2.py"}
"""The generated modules, on the node's path as ``_mailsim_ros.msgdefs_ros1`` and ``_mailsim_ros.msgdefs_ros2``."""

PACKAGES = (
    "std_msgs", "geometry_msgs", "builtin_interfaces", "nav_msgs", "sensor_msgs", "rosgraph_msgs",
    "rcl_interfaces", "visualization_msgs", "tf2_msgs",
)  # fmt: skip
"""The packages whose every message is in the table (of each store, those it has), with what they use."""

DEFAULTS: dict[str, dict[str, str]] = {
    "geometry_msgs/msg/Quaternion": {"x": "0.0", "y": "0.0", "z": "0.0", "w": "1.0"},
    "rcl_interfaces/msg/ParameterDescriptor": {"read_only": "False", "dynamic_typing": "False"},
    "sensor_msgs/msg/NavSatStatus": {"status": "-2"},
}
"""ROS 2 Jazzy's default field values of the table's types (every one in their .msg files, in
ros2/common_interfaces and ros2/rcl_interfaces), by type and field, as Python literals. rosidl makes a
class attribute ``NAME__DEFAULT`` of each, and the constructor's default is that, not the type's zero."""

EMPTY = "structure_needs_at_least_one_member"
"""The field rosbags (after ROS 2's IDL) gives a message with none: not one of its fields in either client
library's classes."""

LINE = 120
"""The project's line length, which the written table keeps to as ``ruff format`` would lay it out."""


def definitions(store: Stores) -> dict[str, str]:
    """The .msg text of every message type of :data:`PACKAGES` in ``store`` and of those they use, by the
    client library's name of the type."""
    ros1 = store is Stores.ROS1_NOETIC
    fielddefs = get_typestore(store).fielddefs
    wanted = sorted(name for name in fielddefs if name.split("/")[0] in PACKAGES)
    seen: set[str] = set()
    while wanted:
        name = wanted.pop()
        if name in seen or (ros1 and name.startswith("builtin_interfaces/")):  # ROS 1's time and duration
            continue
        seen.add(name)
        for _, desc in fielddefs[name][1]:
            used = _message_of(desc)
            if used is not None:
                wanted.append(used)
    return {_type_name(name, ros1): _text(name, fielddefs[name], ros1) for name in sorted(seen)}


def _type_name(name: str, ros1: bool) -> str:
    """``pkg/msg/Name`` as the client library names it: ROS 1's ``pkg/Name``, ``time`` and ``duration``."""
    if not ros1:
        return name
    if name == "builtin_interfaces/msg/Time":
        return "time"
    if name == "builtin_interfaces/msg/Duration":
        return "duration"
    package, _, short = name.split("/")
    return f"{package}/{short}"


def _message_of(desc: FieldDesc) -> str | None:
    """The message type a field of ``desc`` holds (alone, or in an array or sequence), or None."""
    if desc[0] in (Nodetype.ARRAY, Nodetype.SEQUENCE):
        desc = desc[1][0]
    return desc[1] if desc[0] == Nodetype.NAME else None


def _text(name: str, fielddef: tuple[Constdefs, Fielddefs], ros1: bool) -> str:
    constants, fields = fielddef
    lines = [f"{kind} {constant}={value}" for constant, kind, value in constants]
    if [field for field, _ in fields] == [EMPTY]:
        fields = []
    defaults = {} if ros1 else DEFAULTS.get(name, {})
    for field, desc in fields:
        line = f"{_field_type(desc, ros1)} {field}"
        lines.append(f"{line} {defaults[field]}" if field in defaults else line)
    return "\n".join(lines)


def _field_type(desc: FieldDesc, ros1: bool) -> str:
    """A field's type as the table writes it: ``float64``, ``string<=10``, ``std_msgs/Header``, ``float64[36]``,
    ``uint8[]``, ``rcl_interfaces/msg/IntegerRange[<=1]``."""
    if desc[0] == Nodetype.BASE:
        base, bound = desc[1]
        return f"{base}<={bound}" if bound else base
    if desc[0] == Nodetype.NAME:
        return _type_name(desc[1], ros1)
    element, size = desc[1]
    text = _field_type(element, ros1)
    if desc[0] == Nodetype.ARRAY:
        return f"{text}[{size}]"
    return f"{text}[<={size}]" if size else f"{text}[]"


HEADS = {
    Stores.ROS1_NOETIC: '''"""Every message type of the simulated ROS 1 (Noetic), as its .msg text.

Written by ``python -m mailsim.ros.msggen`` from rosbags' ros1_noetic typestore: do not edit.

A type's text is a line per constant, ``TYPE NAME=VALUE``, then a line per field, ``TYPE NAME``, the types as
genpy's ``_slot_types`` have them (``time``, ``std_msgs/Header``, ``float64[36]``, ``uint8[]``).
``_mailsim_ros.message`` makes the classes.
"""

''',
    Stores.ROS2_JAZZY: '''"""Every message type of the simulated ROS 2 (Jazzy), as its .msg text.

Written by ``python -m mailsim.ros.msggen`` from rosbags' ros2_jazzy typestore: do not edit.

A type's text is a line per constant, ``TYPE NAME=VALUE``, then a line per field, ``TYPE NAME``, the types
with their full names and bounds (``builtin_interfaces/msg/Time``, ``rcl_interfaces/msg/IntegerRange[<=1]``,
``float64[36]``, ``uint8[]``); a field with a default value in its .msg has it after its name, as a Python
literal. ``_mailsim_ros.idl`` makes the classes.
"""

''',
}
"""Each table module's docstring."""

EXAMPLES = {Stores.ROS1_NOETIC: "std_msgs/Header", Stores.ROS2_JAZZY: "std_msgs/msg/Header"}


def render(store: Stores) -> str:
    """The text of the table module of ``store``."""
    return "".join(
        [
            HEADS[store],
            _dict("DEFINITIONS", definitions(store)),
            f'"""The message types by their names, ``{EXAMPLES[store]}``."""\n',
        ]
    )


def _dict(name: str, entries: Mapping[str, str]) -> str:
    return f"{name} = {{\n{''.join(_entry(key, text) for key, text in entries.items())}}}\n"


def _entry(key: str, text: str) -> str:
    """One entry laid out as ``ruff format`` lays it out: on one line where it fits, else its string on a
    line of its own, else one of the string's lines a line."""
    whole = _literal(text)
    line = f'    "{key}": {whole},'
    if len(line) <= LINE:
        return line + "\n"
    if len(whole) + 8 <= LINE:
        return f'    "{key}": (\n        {whole}\n    ),\n'
    parts = text.split("\n")
    pieces = [_literal(part + "\n") for part in parts[:-1]] + [_literal(parts[-1])]
    return f'    "{key}": (\n' + "".join(f"        {piece}\n" for piece in pieces) + "    ),\n"


def _literal(text: str) -> str:
    """``text`` as a double-quoted Python string literal (JSON's escapes are Python's)."""
    return json.dumps(text, ensure_ascii=False)


def main(argv: Iterable[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only say whether the tables are up to date")
    args = parser.parse_args(None if argv is None else list(argv))
    status = 0
    for store, path in TABLES.items():
        text = render(store)
        if args.check:
            same = path.exists() and path.read_text(encoding="utf-8") == text
            print(f"{path}: {'up to date' if same else 'differs from the typestore ' + store.value}")
            status = status or (0 if same else 1)
        else:
            path.write_text(text, encoding="utf-8")
            print(f"wrote {path}")
    return status


if __name__ == "__main__":
    sys.exit(main())
