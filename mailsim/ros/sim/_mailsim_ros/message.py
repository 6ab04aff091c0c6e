"""Messages as genpy makes them: slots with types, positional or keyword fields, genpy's defaults.

A message type is declared by its ROS name and fields (``("data", "string")``); :func:`message`
builds the class. Messages cross process boundaries as plain JSON-ready values (:func:`to_wire`,
:func:`from_wire`), tagged with their type.
"""

from __future__ import annotations

from .rostime import Duration, Time

TYPES = {}
"""Every declared message class by its ROS type name, e.g. ``std_msgs/String``."""

INTEGER = {"int8", "int16", "int32", "int64", "uint8", "uint16", "uint32", "uint64", "byte", "char"}
FLOAT = {"float32", "float64"}


def _default(slot_type):
    if slot_type.endswith("[]"):
        return []
    if slot_type in INTEGER:
        return 0
    if slot_type in FLOAT:
        return 0.0
    if slot_type == "string":
        return ""
    if slot_type == "bool":
        return False
    if slot_type == "time":
        return Time()
    if slot_type == "duration":
        return Duration()
    return TYPES[slot_type]()


class Message:
    """The base of every message class (genpy.Message's behaviour)."""

    __slots__ = ()
    _type = ""
    _md5sum = "*"
    _has_header = False
    _full_text = ""
    _slot_types = []

    def __init__(self, *args, **kwds):
        if args and kwds:
            raise TypeError(f"{self._type}: give fields either positionally or by keyword, not both")
        if len(args) > len(self.__slots__):
            raise TypeError(f"{self._type} takes {len(self.__slots__)} fields, got {len(args)}")
        for name, value in zip(self.__slots__, args):
            setattr(self, name, value)
        for name in kwds:
            if name not in self.__slots__:
                raise AttributeError(f"{self._type} has no field {name!r}; its fields: {', '.join(self.__slots__)}")
        for name, slot_type in zip(self.__slots__, self._slot_types):
            if name in kwds:
                setattr(self, name, kwds[name])
            elif len(args) <= self.__slots__.index(name):
                setattr(self, name, _default(slot_type))

    def __eq__(self, other):
        return type(other) is type(self) and all(getattr(self, n) == getattr(other, n) for n in self.__slots__)

    def __ne__(self, other):
        return not self == other

    __hash__ = None

    def __repr__(self):
        return self._text(0)

    __str__ = __repr__

    def _text(self, indent):
        lines = []
        pad = "  " * indent
        for name in self.__slots__:
            value = getattr(self, name)
            if isinstance(value, Message):
                lines.append(f"{pad}{name}: \n{value._text(indent + 1)}")
            else:
                shown = f'"{value}"' if isinstance(value, str) else value
                lines.append(f"{pad}{name}: {shown}")
        return "\n".join(lines)

    def __getstate__(self):
        return [getattr(self, n) for n in self.__slots__]

    def __setstate__(self, state):
        for name, value in zip(self.__slots__, state):
            setattr(self, name, value)


def message(type_name, fields, module):
    """Declare the message class ``type_name`` (``pkg/Name``) with ``fields`` of (name, type)."""
    names = tuple(name for name, _ in fields)
    cls = type(
        type_name.split("/")[1],
        (Message,),
        {
            "__slots__": names,
            "_type": type_name,
            "_slot_types": [t for _, t in fields],
            "_has_header": bool(fields) and fields[0] == ("header", "std_msgs/Header"),
            "__module__": module,
        },
    )
    TYPES[type_name] = cls
    return cls


def to_wire(value):
    """A message (or field value) as JSON-ready data."""
    if isinstance(value, Message):
        return {"_t": value._type, **{n: to_wire(getattr(value, n)) for n in value.__slots__}}
    if isinstance(value, Time):
        return {"_time": value.to_nsec()}
    if isinstance(value, Duration):
        return {"_dur": value.to_nsec()}
    if isinstance(value, (list, tuple)):
        return [to_wire(v) for v in value]
    if isinstance(value, (bytes, bytearray)):
        return list(value)
    if hasattr(value, "tolist"):  # a numpy value or array a node put in a field
        return value.tolist()
    return value


def from_wire(data):
    """The message (or value) :func:`to_wire` made."""
    if isinstance(data, dict):
        if "_t" in data:
            cls = TYPES[data["_t"]]
            return cls(**{n: from_wire(data[n]) for n in cls.__slots__})
        if "_time" in data:
            return Time(0, data["_time"])
        if "_dur" in data:
            return Duration(0, data["_dur"])
    if isinstance(data, list):
        return [from_wire(v) for v in data]
    return data
