"""Messages as genpy makes them: slots with types, positional or keyword fields, genpy's defaults.

Every ROS 1 message type is in the definitions table (:data:`_mailsim_ros.msgdefs_ros1.DEFINITIONS`);
:func:`get` makes a type's class from it the first time it is asked for (:func:`message` builds it), and
:func:`package` gives a simulated ``pkg.msg`` module its classes that way, so that a node's process makes
only the classes it uses. Messages cross process boundaries as plain JSON-ready values (:func:`to_wire`,
:func:`from_wire`), tagged with their type.
"""

from __future__ import annotations

from sys import intern

from .lazy import message_module
from .msgdefs_ros1 import DEFINITIONS
from .protocol import as_json
from .rostime import Duration, Time

TYPES = {}
"""Every message class made so far by its ROS type name, e.g. ``std_msgs/String``."""

INTEGER = {"int8", "int16", "int32", "int64", "uint8", "uint16", "uint32", "uint64", "byte", "char"}
FLOAT = {"float32", "float64"}


_RANGES = {
    **{f"int{b}": (-(2 ** (b - 1)), 2 ** (b - 1) - 1) for b in (8, 16, 32, 64)},
    **{f"uint{b}": (0, 2**b - 1) for b in (8, 16, 32, 64)},
    "byte": (-128, 127),
    "char": (0, 255),
    "bool": (0, 255),
}
"""What each integer field type's struct code packs (genpy packs a bool as an unsigned byte)."""

_SCALAR_DEFAULTS = {**dict.fromkeys(INTEGER, 0), **dict.fromkeys(FLOAT, 0.0), "string": "", "bool": False}
"""The (immutable) default of each scalar field type."""

_MISSING = object()


def _default(slot_type):
    value = _SCALAR_DEFAULTS.get(slot_type, _MISSING)
    if value is not _MISSING:
        return value
    if slot_type.endswith("[]"):
        return []
    if slot_type.endswith("]"):  # a fixed-size array, e.g. float64[36]: that many defaults, as genpy gives
        element, _, size = slot_type[:-1].partition("[")
        return [_default(element) for _ in range(int(size))]
    if slot_type == "time":
        return Time()
    if slot_type == "duration":
        return Duration()
    try:
        cls = TYPES[slot_type]
    except KeyError:  # a type whose class is not made yet
        cls = get(slot_type)
    return cls()


class Message:
    """The base of every message class (genpy.Message's behaviour)."""

    __slots__ = ()
    _type = ""
    _md5sum = "*"
    _has_header = False
    _full_text = ""
    _slot_types = []

    def __init__(self, *args, **kwds):
        # genpy.Message.__init__'s rules and words; a field given as None takes its default, as genpy's
        # generated classes give it
        slots, slot_types = self.__slots__, self._slot_types
        if args and kwds:
            raise TypeError("Message constructor may only use args OR keywords, not both")
        if args:
            if len(args) != len(slots):
                raise TypeError(f"Invalid number of arguments, args should be {list(slots)} args are{args}")
            for name, slot_type, value in zip(slots, slot_types, args):
                setattr(self, name, _default(slot_type) if value is None else value)
        elif kwds:
            for name in kwds:
                if name not in slots:
                    raise AttributeError(f"{name} is not an attribute of {type(self).__name__}")
            for name, slot_type in zip(slots, slot_types):
                value = kwds.get(name)
                setattr(self, name, _default(slot_type) if value is None else value)
        else:
            for name, slot_type in zip(slots, slot_types):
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


def message(type_name, fields, module, constants=()):
    """Declare the message class ``type_name`` (``pkg/Name``) with ``fields`` of (name, type) and
    ``constants`` of (name, value), its class attributes."""
    names = tuple(name for name, _ in fields)
    cls = type(
        type_name.split("/")[1],
        (Message,),
        {
            **dict(constants),
            "__slots__": names,
            "_type": type_name,
            "_slot_types": [t for _, t in fields],
            "_has_header": bool(fields) and fields[0] == ("header", "std_msgs/Header"),
            "__module__": module,
        },
    )
    TYPES[type_name] = cls
    return cls


def get(type_name):
    """The class of the message type ``type_name`` (``std_msgs/String``), made from the definitions table
    the first time; KeyError for a type the table does not have."""
    cls = TYPES.get(type_name)
    if cls is None:
        text = DEFINITIONS[type_name]
        fields, constants = [], []
        for line in text.split("\n") if text else ():
            kind, _, rest = line.partition(" ")
            name, equals, value = rest.partition("=")
            if equals:
                constants.append((name, _constant(kind, value)))
            else:  # interned, as names in source are: attribute caches and dicts find those fastest
                fields.append((intern(name), intern(kind)))
        cls = message(intern(type_name), fields, type_name.split("/")[0] + ".msg", constants)
    return cls


def _constant(kind, text):
    """A constant's value, as genpy has it, from its text in the table."""
    if kind in INTEGER:
        return int(text)
    if kind in FLOAT:
        return float(text)
    if kind == "bool":
        return text == "True"
    return text


def package(module, namespace):
    """``__getattr__`` and ``__dir__`` for the simulated message module ``module`` (``std_msgs.msg``), whose
    globals are ``namespace``: each of the package's classes is made when the node first uses it."""
    prefix = module.split(".")[0] + "/"
    names = [key[len(prefix) :] for key in DEFINITIONS if key.startswith(prefix)]
    return message_module(module, namespace, names, lambda name: get(prefix + name))


def wrong_field(msg, path=""):
    """The first field of ``msg`` whose value genpy could not serialise as the field's type, in words
    (``"field linear must be a geometry_msgs/Vector3, got float 0.1"``); None when every field can be."""
    for name, slot_type in zip(msg.__slots__, msg._slot_types):
        problem = _wrong(getattr(msg, name), slot_type, path + name)
        if problem is not None:
            return problem
    return None


def checked_wire(msg):
    """``to_wire(msg)`` when ``wrong_field(msg)`` is None, else None: both in one pass over the fields, the common
    ones (a float or an int where a float goes, a str where a string goes, a message of the field's own class)
    without building the path of each field's name that a problem would be reported with."""
    wire = {"_t": msg._type}
    for name, slot_type in zip(msg.__slots__, msg._slot_types):
        value = getattr(msg, name)
        kind = type(value)
        if kind is float or kind is int:
            if slot_type in FLOAT:
                wire[name] = value
                continue
        elif kind is str:
            if slot_type == "string":
                wire[name] = value
                continue
        elif kind is TYPES.get(slot_type):
            value = checked_wire(value)
            if value is None:
                return None
            wire[name] = value
            continue
        if _wrong(value, slot_type, name) is not None:
            return None
        wire[name] = value if kind in _PLAIN else to_wire(value)
    return wire


def _wrong(value, slot_type, where):
    kind = type(value)  # the common cases first, without the calls below: a float or an int where one goes
    if (kind is float and slot_type in FLOAT) or (kind is int and slot_type in FLOAT):
        return None
    if slot_type in FLOAT:  # struct's "d" and "f": a number, or anything with __float__ (numpy's scalars)
        ok = not isinstance(value, (str, bytes)) and hasattr(value, "__float__")
        return None if ok else _got(where, "a float", value)
    if slot_type in INTEGER or slot_type == "bool":  # struct's integer codes: anything with __index__, in range
        if not hasattr(value, "__index__"):
            return _got(where, "an integer", value)
        lo, hi = _RANGES[slot_type]
        number = value.__index__()
        if not lo <= number <= hi:
            return f"field {where} must be an integer from {lo} to {hi} ({slot_type}), got {number}"
        return None
    if slot_type == "string":
        return None if isinstance(value, (str, bytes)) else _got(where, "a str", value)
    if slot_type in ("time", "duration"):
        kind = Time if slot_type == "time" else Duration
        return None if isinstance(value, kind) else _got(where, f"a rospy.{kind.__name__}", value)
    if slot_type.endswith("]"):
        element, _, size = slot_type[:-1].partition("[")
        if isinstance(value, (bytes, bytearray)) and element in ("uint8", "char", "byte"):
            return None
        if not hasattr(value, "__len__") or isinstance(value, (str, dict)):
            return _got(where, f"a list of {element}", value)
        if size and len(value) != int(size):  # genpy's "Expecting 36 items but found 35 when writing ..."
            return f"field {where} must hold {size} items ({slot_type}), got {len(value)}"
        for k, item in enumerate(value):
            problem = _wrong(item, element, f"{where}[{k}]")
            if problem is not None:
                return problem
        return None
    cls = TYPES.get(slot_type)
    if cls is None:
        if slot_type not in DEFINITIONS:
            return None
        cls = get(slot_type)
    if not isinstance(value, cls):
        return _got(where, f"a {slot_type}", value)
    return wrong_field(value, where + ".")


def _got(where, expected, value):
    shown = repr(value)
    return f"field {where} must be {expected}, got {type(value).__name__} {shown[:60]}"


_PLAIN = frozenset({str, int, float, bool, type(None)})
"""Types that are their own wire form (exactly these: a subclass, such as numpy's float64, is converted)."""


def to_wire(value):
    """A message (or field value) as JSON-ready data."""
    if type(value) in _PLAIN:
        return value
    if isinstance(value, Message):
        wire = {"_t": value._type}
        for name in value.__slots__:
            field = getattr(value, name)
            wire[name] = field if type(field) in _PLAIN else to_wire(field)
        return wire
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
    return as_json(value)


_CONTAINERS = frozenset({dict, list})
"""The wire types :func:`from_wire` converts; every other value is its own message value."""


def from_wire(data):
    """The message (or value) :func:`to_wire` made."""
    kind = type(data)
    if kind is dict:
        if "_t" in data:
            try:
                cls = TYPES[data["_t"]]
            except KeyError:  # a type whose class is not made yet
                cls = get(data["_t"])
            msg = cls.__new__(cls)  # every field is set here: what __init__ would do with them all as keywords
            for name in cls.__slots__:
                field = data[name]
                setattr(msg, name, from_wire(field) if type(field) in _CONTAINERS else field)
            return msg
        if "_time" in data:
            return Time(0, data["_time"])
        if "_dur" in data:
            return Duration(0, data["_dur"])
        return data
    if kind is list:
        return [from_wire(v) for v in data]
    return data
