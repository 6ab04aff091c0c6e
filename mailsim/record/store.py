"""Standard ROS messages from JSON-ready dicts, with rosbags' typestores: ROS 2 Jazzy's for a ``.mcap``, ROS 1
Noetic's for a ``.bag``.

Messages come from two places, in one form: a ROS node's, as the simulated client libraries put them on the
wire (``{"_t": "std_msgs/Float64", "data": 1.0}``, times as ``{"_time": ns}`` in ROS 1, as
``builtin_interfaces/msg/Time`` in ROS 2), and the recording's own (:mod:`mailsim.record.topics`). A
:class:`Store` makes either into its typestore's message class by the fields the typestore defines for the
type: a field the dict lacks takes its zero value (ROS 1's ``Header.seq`` in a ROS 2 node's message, ROS 2's
``Marker.texture`` in the recording's), a field the typestore lacks is left out. One builder is compiled per
type, the first time it is met.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from rosbags.interfaces import Nodetype
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

__all__ = ["Store", "ros2_name"]

_MISSING: Any = object()
Build = Callable[[Any], object]

TF_MESSAGE = "geometry_msgs/TransformStamped[] transforms\n"
"""tf2_msgs/TFMessage, which rosbags' Noetic store lacks (its ROS 2 stores have it)."""

_TIMES = {"builtin_interfaces/msg/Time": "_time", "builtin_interfaces/msg/Duration": "_dur"}
"""ROS 1's time and duration, which the simulated rospy sends as ``{"_time": ns}`` / ``{"_dur": ns}``."""


def ros2_name(type_name: str) -> str:
    """A message type's full name, as rosbags' typestores name them in either ROS.

    >>> ros2_name("std_msgs/Float64"), ros2_name("std_msgs/msg/Float64")
    ('std_msgs/msg/Float64', 'std_msgs/msg/Float64')
    """
    package, _, name = type_name.rpartition("/")
    return type_name if package.endswith("/msg") else f"{package}/msg/{name}"


class Store:
    """One ROS's standard messages: ``ros2`` for Jazzy's (a ``.mcap``), else Noetic's (a ``.bag``)."""

    def __init__(self, ros2: bool) -> None:
        self.ros2 = ros2
        self.types = get_typestore(Stores.ROS2_JAZZY if ros2 else Stores.ROS1_NOETIC)
        if "tf2_msgs/msg/TFMessage" not in self.types.fielddefs:
            self.types.register(get_types_from_msg(TF_MESSAGE, "tf2_msgs/msg/TFMessage"))
        self._builders: dict[str, Build] = {}
        self._serialize: dict[str, Callable[[object], memoryview]] = {}

    def has(self, type_name: str) -> bool:
        """Whether this ROS has the message type ``type_name`` (named in either form)."""
        return ros2_name(type_name) in self.types.fielddefs

    def build(self, type_name: str, value: dict[str, Any]) -> object:
        """The message of type ``type_name`` whose fields ``value`` gives (see the module's description)."""
        name = ros2_name(type_name)
        build = self._builders.get(name)
        if build is None:
            build = self._builder(name)
        return build(value)

    def serialize(self, type_name: str, message: object) -> memoryview:
        """``message`` as this ROS puts it in a bag: CDR (little-endian, as on every machine) or ROS 1's."""
        serialize = self._serialize.get(type_name)
        if serialize is None:
            serialize = self._serialize[type_name] = self._serializer(ros2_name(type_name))
        return serialize(message)

    def _serializer(self, name: str) -> Callable[[object], memoryview]:
        store = self.types
        if self.ros2:
            return lambda message: store.serialize_cdr(message, name, little_endian=True)
        return lambda message: store.serialize_ros1(message, name)

    # --- builders ------------------------------------------------------------------------------

    def _builder(self, name: str) -> Build:
        cls: Any = self.types.types[name]
        _, fields = self.types.fielddefs[name]
        self._builders[name] = lambda value: build(value)  # a type that holds itself (none do) finds this
        converters = [(field, self._field(kind, desc)) for field, (kind, desc) in fields]
        wire_time = _TIMES.get(name)

        def build(value: Any) -> object:
            if value is _MISSING:
                value = {}
            elif wire_time is not None and wire_time in value:  # ROS 1's {"_time": ns}
                sec, nanosec = divmod(int(value[wire_time]), 1_000_000_000)
                return cls(sec, nanosec)
            get = value.get
            return cls(*[convert(get(field, _MISSING)) for field, convert in converters])

        self._builders[name] = build
        return build

    def _field(self, kind: Nodetype, desc: Any) -> Build:
        """The converter of one field's value (``_MISSING``: the field's zero value)."""
        if kind == Nodetype.NAME:
            return self._builders.get(desc) or self._builder(desc)
        if kind == Nodetype.BASE:
            return _base(desc[0])
        (item_kind, item_desc), length = desc
        if item_kind == Nodetype.BASE and item_desc[0] != "string":
            dtype = np.dtype({"bool": "bool_", "char": "uint8"}.get(item_desc[0], item_desc[0]))
            size = length if kind == Nodetype.ARRAY else 0

            def array(value: Any) -> np.ndarray:
                if value is _MISSING:
                    return np.zeros(size, dtype)
                return np.asarray(value, dtype)

            return array
        item = self._field(item_kind, item_desc)
        count = length if kind == Nodetype.ARRAY else 0

        def sequence(value: Any) -> list[Any]:
            if value is _MISSING:
                return [item(_MISSING) for _ in range(count)]
            return [item(v) for v in value]

        return sequence


def _base(type_name: str) -> Build:
    """The converter of a field of a primitive type: its value as it is, or its zero value."""
    zero: Any = "" if type_name == "string" else False if type_name == "bool" else 0

    def base(value: Any) -> Any:
        return zero if value is _MISSING else value

    return base
