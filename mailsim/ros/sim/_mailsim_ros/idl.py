"""Messages as rosidl_generator_py makes them for ROS 2 Jazzy, and their wire form.

Every ROS 2 message type is in the definitions table (:data:`_mailsim_ros.msgdefs_ros2.DEFINITIONS`);
:func:`get` makes a type's class from it the first time it is asked for, and :func:`package` gives a
simulated ``pkg.msg`` module its classes that way. A class behaves as the one rosidl generates:

- keyword-only construction (``String(data='x')``); unknown keywords are refused, and every field checked
  on assignment, only when field checks are on: the ``check_fields`` keyword, else the environment's
  ``ROS_PYTHON_CHECK_FIELDS=1`` as the package was imported (Jazzy's default: off);
- ``__slots__`` of underscore names and ``_check_fields``, a property per field, the constants and the
  ``NAME__DEFAULT`` of a field with a default value as read-only attributes of the class;
- numeric sequences as ``array.array`` and numeric fixed-size arrays as numpy arrays, converted whatever
  is assigned; ``get_fields_and_field_types()``, ``SLOT_TYPES`` (:class:`BasicType`, :class:`Array`, ...),
  ``__eq__`` and ``__repr__`` (``std_msgs.msg.String(data='x')``) as rosidl has them;
- a metaclass per class (``Metaclass_String``) with rclpy's type-support attributes, which
  ``__import_type_support__`` sets (to the type's name: there is no C type support here).

Unlike rosidl's, the classes are not in modules of their own (``std_msgs.msg._string``, which their
``__module__`` names, as rosidl's do): pickle and copy find them by their type's name instead.

numpy is imported when the first class with a numeric fixed-size array is made (``PoseWithCovariance``,
``Imu``, ``CameraInfo``, ...; an ``Odometry`` makes its pose's when constructed); where the node's Python has
none, making it raises ModuleNotFoundError naming the class, as rosidl's module would fail to import.

Messages cross process boundaries as JSON-ready dicts tagged with their type (:func:`to_wire`,
:func:`from_wire`), as ROS 1's do: ``{'_t': 'std_msgs/msg/String', 'data': 'x'}``, a numeric sequence or
array as a list, an octet as an int, a nested message as its own dict. :func:`wrong_field` names the first
field whose value rclpy could not convert for the middleware (with field checks off, anything can be
assigned).
"""

from __future__ import annotations

import array
import os
from sys import intern
from types import FunctionType

from .lazy import message_module
from .msgdefs_ros2 import DEFINITIONS
from .protocol import as_json

TYPES = {}
"""Every message class made so far by its ROS 2 type name, e.g. ``std_msgs/msg/String``."""

CHECK_FIELDS = "ROS_PYTHON_CHECK_FIELDS"
"""The environment variable that turns field checks on (``1``) for the classes of packages imported after."""

_CHECKS = {}
"""Each package's default of ``_check_fields``: the environment's as the package was first imported."""


def _checks_of(package_name):
    checks = _CHECKS.get(package_name)
    if checks is None:
        checks = _CHECKS[package_name] = os.environ.get(CHECK_FIELDS, "") == "1"
    return checks


# rosidl_parser.definition's types, for SLOT_TYPES: each compares equal to another of its kind and values.


class AbstractType:
    __slots__ = ()

    def __eq__(self, other):
        return type(self) is type(other)

    __hash__ = None


class AbstractNestableType(AbstractType):
    __slots__ = ()


class BasicType(AbstractNestableType):
    __slots__ = ("typename",)

    def __init__(self, typename):
        self.typename = typename

    def __eq__(self, other):
        return super().__eq__(other) and self.typename == other.typename


class NamespacedType(AbstractNestableType):
    __slots__ = ("name", "namespaces")

    def __init__(self, namespaces, name):
        self.namespaces = namespaces
        self.name = name

    def namespaced_name(self):
        return (*self.namespaces, self.name)

    def __eq__(self, other):
        return super().__eq__(other) and self.namespaces == other.namespaces and self.name == other.name


class AbstractGenericString(AbstractNestableType):
    __slots__ = ()


class AbstractString(AbstractGenericString):
    __slots__ = ()


class BoundedString(AbstractString):
    __slots__ = ("maximum_size",)

    def __init__(self, maximum_size):
        self.maximum_size = maximum_size

    def has_maximum_size(self):
        return True

    def __eq__(self, other):
        return super().__eq__(other) and self.maximum_size == other.maximum_size


class UnboundedString(AbstractString):
    __slots__ = ()

    def has_maximum_size(self):
        return False


class AbstractNestedType(AbstractType):
    __slots__ = ("value_type",)

    def __init__(self, value_type):
        self.value_type = value_type

    def __eq__(self, other):
        return super().__eq__(other) and self.value_type == other.value_type


class Array(AbstractNestedType):
    __slots__ = ("size",)

    def __init__(self, value_type, size):
        super().__init__(value_type)
        self.size = size

    def has_maximum_size(self):
        return True

    def __eq__(self, other):
        return super().__eq__(other) and self.size == other.size


class AbstractSequence(AbstractNestedType):
    __slots__ = ()


class BoundedSequence(AbstractSequence):
    __slots__ = ("maximum_size",)

    def __init__(self, value_type, maximum_size):
        super().__init__(value_type)
        self.maximum_size = maximum_size

    def has_maximum_size(self):
        return True

    def __eq__(self, other):
        return super().__eq__(other) and self.maximum_size == other.maximum_size


class UnboundedSequence(AbstractSequence):
    __slots__ = ()

    def has_maximum_size(self):
        return False


_IDL = {"bool": "boolean", "byte": "octet", "char": "uint8", "float32": "float", "float64": "double"}
"""The IDL name of a .msg primitive that is named otherwise (rosidl_adapter's MSG_TYPE_TO_IDL)."""

_CODES = {
    "float": "f", "double": "d", "int8": "b", "uint8": "B", "int16": "h", "uint16": "H",
    "int32": "i", "uint32": "I", "int64": "q", "uint64": "Q",
}  # fmt: skip
"""The array.array type code of each numeric type (the types rosidl keeps in array.array and numpy)."""

_DTYPES = {"float": "float32", "double": "float64"}
"""numpy's name of a numeric type named otherwise."""

_FLOAT_BOUNDS = {"float": 3.402823466e38, "double": 1.7976931348623157e308}

# A member's kind: what its value is, and so how it is made, checked, compared and carried.
SCALAR, FLOAT, OCTET, MESSAGE, NUMBERS, NUMPY, LIST = range(7)


class Member:
    """One field of a message class, as rosidl generates its code."""

    __slots__ = (
        "base", "bound", "container", "default", "dtype", "initial", "kind", "name", "nested", "size", "slot",
        "string_bound",
    )  # fmt: skip

    def __init__(self, line, type_name):
        kind, _, rest = line.partition(" ")
        name, _, default = rest.partition(" ")
        self.name = intern(name)  # as a name in source is: the attribute caches take only interned names
        self.slot = intern("_" + name)
        self.size = self.bound = self.string_bound = None
        base, bracket, suffix = kind.partition("[")
        container = None
        if bracket:
            container = "sequence" if suffix[0] in "]<" else "array"
            if suffix[0] == "<":
                self.bound = int(suffix[2:-1])
            elif container == "array":
                self.size = int(suffix[:-1])
        base, bounded, size = base.partition("<=")
        if bounded:
            self.string_bound = int(size)
        self.nested = "/" in base
        self.base = base if self.nested or base == "string" else _IDL.get(base, base)
        numeric = self.base in _CODES
        if container is None:
            self.kind = MESSAGE if self.nested else FLOAT if self.base in _FLOAT_BOUNDS else SCALAR
            if self.base == "octet":
                self.kind = OCTET
        elif numeric:
            self.kind = NUMBERS if container == "sequence" else NUMPY
        else:
            self.kind = LIST
        self.container = container
        self.default = _literal(self.base, default) if default else None
        self.initial = self.default if default else None if self.nested else _zero(self.base)
        self.dtype = getattr(_numpy(type_name), _DTYPES.get(self.base, self.base)) if self.kind == NUMPY else None

    def pytype_name(self):
        """The Python type rosidl checks the field's values against, by name (rosidl's get_python_type)."""
        if self.nested:
            return self.base.rsplit("/", 1)[1]
        if self.base == "string":
            return "str"
        if self.base == "boolean":
            return "bool"
        if self.base == "octet":
            return "bytes"
        return "float" if self.base in _FLOAT_BOUNDS else "int"

    def field_type(self):
        """The field's type as ``get_fields_and_field_types()`` gives it: ``sequence<double>``, ``double[36]``."""
        if self.nested:
            package, _, name = self.base.split("/")
            text = f"{package}/{name}"
        elif self.string_bound is not None:
            text = f"string<{self.string_bound}>"
        else:
            text = self.base
        if self.container == "array":
            return f"{text}[{self.size}]"
        if self.container == "sequence":
            return f"sequence<{text}, {self.bound}>" if self.bound is not None else f"sequence<{text}>"
        return text

    def slot_type(self):
        """The field's type as an entry of SLOT_TYPES."""
        if self.nested:
            package, middle, name = self.base.split("/")
            value = NamespacedType([package, middle], name)
        elif self.base == "string":
            value = UnboundedString() if self.string_bound is None else BoundedString(self.string_bound)
        else:
            value = BasicType(self.base)
        if self.container == "array":
            return Array(value, self.size)
        if self.container == "sequence":
            return UnboundedSequence(value) if self.bound is None else BoundedSequence(value, self.bound)
        return value


def _literal(base, text):
    """A constant's or a default's value, as rosidl has it in Python, from its text in the table."""
    if base == "string":
        return text
    if base == "boolean":
        return text == "True"
    if base in _FLOAT_BOUNDS:
        return float(text)
    if base == "octet":
        return bytes([int(text)])
    return int(text)


def _module_name(name):
    """The module rosidl generates class ``name`` in, after its package's ``msg``: ``_twist_stamped``,
    ``_u_int32``, ``_float64_multi_array`` (rosidl_pycommon's camel case to lower case with underscores)."""
    out = []
    for i, c in enumerate(name):
        if i and c.isupper():
            before, after = name[i - 1], name[i + 1 : i + 2]
            if after.islower() or before.islower() or before.isdigit():
                out.append("_")
        out.append(c)
    return "_" + "".join(out).lower()


_NUMPY = []


def _numpy(type_name):
    if not _NUMPY:
        try:
            import numpy  # here: only a class with a fixed-size numeric array needs it
        except ImportError:
            name = type_name.replace("/", ".")
            raise ModuleNotFoundError(
                f"No module named 'numpy': {name} holds a numeric fixed-size array, which rosidl's classes keep "
                "in numpy arrays; install numpy for the node's Python",
                name="numpy",
            ) from None
        _NUMPY.append(numpy)
    return _NUMPY[0]


class MessageMeta(type):
    """The base of every message class's metaclass, with the type-support attributes rclpy checks."""

    _CREATE_ROS_MESSAGE = None
    _CONVERT_FROM_PY = None
    _CONVERT_TO_PY = None
    _DESTROY_ROS_MESSAGE = None
    _TYPE_SUPPORT = None

    @classmethod
    def __import_type_support__(cls):
        name = cls._mailsim_type
        cls._CREATE_ROS_MESSAGE = cls._CONVERT_FROM_PY = cls._CONVERT_TO_PY = name
        cls._DESTROY_ROS_MESSAGE = cls._TYPE_SUPPORT = name


class Message(metaclass=MessageMeta):
    """What every message class has (rosidl generates it into each class)."""

    __slots__ = ()
    _mailsim_type = ""
    _fields_and_field_types = {}
    SLOT_TYPES = ()
    _MEMBERS = ()
    _CHECK_DEFAULT = False

    def __init__(self, **kwargs):
        check = self._check_fields = kwargs.get("check_fields", self._CHECK_DEFAULT)
        if check:
            slots = self.__slots__
            unknown = ", ".join(sorted(k for k in kwargs if "_" + k not in slots))
            assert not unknown, f"Invalid arguments passed to constructor: {unknown}"
        for m in self._MEMBERS:
            kind, name = m.kind, m.name
            if kind == MESSAGE:
                value = kwargs[name] if name in kwargs else get(m.base)()
            elif kind == NUMBERS:
                value = array.array(_CODES[m.base], kwargs.get(name, ()))
            elif kind == NUMPY:
                if name not in kwargs:
                    value = _NUMPY[0].zeros(m.size, dtype=m.dtype)
                else:  # as rosidl's: converted, set, then its shape asserted whether field checks are on or not
                    setattr(self, name, _NUMPY[0].array(kwargs[name], dtype=m.dtype))
                    assert getattr(self, m.slot).shape == (m.size,)
                    continue
            elif name in kwargs:
                value = kwargs[name]
            elif kind == LIST:
                value = [] if m.container == "sequence" else [_element(m) for _ in range(m.size)]
            else:
                value = m.initial
            if check:
                setattr(self, name, value)
            else:
                setattr(self, m.slot, value)

    def __repr__(self):
        args = []
        for m in self._MEMBERS:
            field = getattr(self, m.slot)
            text = repr(field)
            if m.kind == NUMBERS:  # array('d', [1.0]) shown as [1.0]
                if len(field) == 0:
                    text = "[]"
                else:
                    if self._check_fields:
                        assert text.startswith("array(")
                    text = text[len("array('X', ") : -1]
            args.append(m.name + "=" + text)
        return f"{self._repr_name}({', '.join(args)})"

    def __eq__(self, other):
        if not isinstance(other, self.__class__):
            return False
        for m in self._MEMBERS:
            if m.kind == NUMPY:
                if all(getattr(self, m.slot) != getattr(other, m.slot)):
                    return False
            elif getattr(self, m.slot) != getattr(other, m.slot):
                return False
        return True

    @classmethod
    def get_fields_and_field_types(cls):
        return dict(cls._fields_and_field_types)

    def __reduce__(self):
        return _rebuild, (self._mailsim_type, tuple(getattr(self, slot) for slot in self.__slots__))


def _rebuild(type_name, values):
    """A message of ``type_name`` with these slot values (the class's ``__slots__`` order): what pickle and
    copy make of one, its class being found by its type's name."""
    cls = get(type_name)
    msg = cls.__new__(cls)
    for slot, value in zip(cls.__slots__, values):
        setattr(msg, slot, value)
    return msg


def _zero(base):
    """The value rosidl starts a field of basic type ``base`` at when its .msg gives it none."""
    if base == "string":
        return ""
    if base == "boolean":
        return False
    if base == "octet":
        return b"\x00"
    return 0.0 if base in _FLOAT_BOUNDS else 0


def _element(m):
    """A new element of the fixed-size array of member ``m`` (not numbers: those are numpy's)."""
    return get(m.base)() if m.nested else m.initial


def _property(m, type_name):
    slot = m.slot

    def getter(self):
        return getattr(self, slot)

    check = _checker(m, type_name)
    kind = m.kind
    if kind == NUMBERS:
        code = _CODES[m.base]
        code_message = f"The '{m.name}' array.array() must have the type code of '{code}'"
        bound_message = f"The '{m.name}' array.array() must have a size <= {m.bound}"

        def setter(self, value):
            if self._check_fields:
                if isinstance(value, array.array):
                    assert value.typecode == code, code_message
                    if m.bound is not None:
                        assert len(value) <= m.bound, bound_message
                    setattr(self, slot, value)
                    return
                check(value)
            setattr(self, slot, array.array(code, value))

    elif kind == NUMPY:
        numpy, dtype = _NUMPY[0], m.dtype
        dtype_message = f"The '{m.name}' numpy.ndarray() must have the dtype of 'numpy.{dtype.__name__}'"
        size_message = f"The '{m.name}' numpy.ndarray() must have a size of {m.size}"

        def setter(self, value):
            if self._check_fields:
                if isinstance(value, numpy.ndarray):
                    assert value.dtype == dtype, dtype_message
                    assert value.size == m.size, size_message
                    setattr(self, slot, value)
                    return
                check(value)
            setattr(self, slot, numpy.array(value, dtype=dtype))

    else:

        def setter(self, value):
            if self._check_fields:
                check(value)
            setattr(self, slot, value)

    return property(getter, setter, None, f"Message field '{m.name}'.")


def _checker(m, type_name):
    """The assertions rosidl's setter of member ``m`` makes of a value when field checks are on."""
    name, base, pytype = m.name, m.base, m.pytype_name()
    if m.kind == MESSAGE or (m.nested and m.kind == LIST):
        nested = m.base

        def pyclass():
            return get(nested)

    else:
        pyclass = _constant_of({"str": str, "bool": bool, "bytes": bytes, "float": float, "int": int}[pytype])
    within, each_within, range_message, each_range = _range(m)
    if m.container is not None:
        suffixes = ["a set or sequence"]
        if m.string_bound is not None:
            suffixes.append(f"and each string value not longer than {m.string_bound}")
        if m.bound is not None:
            suffixes.insert(1, f"with length <= {m.bound}")
        elif m.size is not None:
            suffixes.insert(1, f"with length {m.size}")
        suffixes.append(f"and each value of type '{pytype}'")
        if each_range:
            suffixes.append(each_range)
        message = f"The '{name}' field must be " + " ".join(suffixes)

        def check(value):
            from collections import UserList, UserString
            from collections.abc import Sequence, Set

            cls = pyclass()
            ok = (  # in rosidl's order: a string's length is taken before its type is checked
                isinstance(value, (Sequence, Set, UserList))
                and not isinstance(value, (str, UserString))
                and (m.string_bound is None or all(len(val) <= m.string_bound for val in value))
                and (m.bound is None or len(value) <= m.bound)
                and (m.size is None or len(value) == m.size)
                and all(isinstance(v, cls) for v in value)
                and each_within(value)
            )
            assert ok, message

        return check
    if m.kind == MESSAGE:
        message = f"The '{name}' field must be a sub message of type '{pytype}'"

        def check(value):
            assert isinstance(value, pyclass()), message

        return check
    if base == "octet":
        message = f"The '{name}' field must be of type 'bytes' or 'ByteString' with length 1"

        def check(value):
            ok = isinstance(value, (bytes, bytearray)) and len(value) == 1
            assert ok, message

        return check
    if base == "string" and m.string_bound is not None:
        message = f"The '{name}' field must be string value not longer than {m.string_bound}"

        def check(value):
            from collections import UserString

            ok = isinstance(value, (str, UserString)) and len(value) <= m.string_bound
            assert ok, message

        return check
    cls = pyclass()
    message = f"The '{name}' field must be of type '{pytype}'"

    def check(value):
        assert isinstance(value, cls), message
        assert within(value), range_message

    return check


def _constant_of(value):
    return lambda: value


def _reads(value):
    """A property's getter that reads ``value``."""
    return lambda self: value


def _always(value):
    return True


def _range(m):
    """(value in range, every value in range, the scalar's message, the sequence's phrase) of ``m``'s type."""
    base = m.base
    if base in _FLOAT_BOUNDS:
        import math

        bound = _FLOAT_BOUNDS[base]
        word = "float" if base == "float" else "double"

        def within(value):
            return not (value < -bound or value > bound) or math.isinf(value)

        return (
            within,
            lambda values: all(within(val) for val in values),
            f"The '{m.name}' field must be a {word} in [{-bound}, {bound}]",
            f"and each {word} in [{-bound:f}, {bound:f}]",
        )
    if base.startswith("int"):
        bound = 2 ** (int(base[3:]) - 1)
        return (
            lambda value: value >= -bound and value < bound,
            lambda values: all(val >= -bound and val < bound for val in values),
            f"The '{m.name}' field must be an integer in [{-bound}, {bound - 1}]",
            f"and each integer in [{-bound}, {bound - 1}]",
        )
    if base.startswith("uint"):
        bound = 2 ** int(base[4:])
        return (
            lambda value: value >= 0 and value < bound,
            lambda values: all(val >= 0 and val < bound for val in values),
            f"The '{m.name}' field must be an unsigned integer in [0, {bound - 1}]",
            f"and each unsigned integer in [0, {bound - 1}]",
        )
    return _always, _always, "", None


def get(type_name):
    """The class of the ROS 2 message type ``type_name`` (``std_msgs/msg/String``), made from the
    definitions table the first time; KeyError for a type the table does not have."""
    cls = TYPES.get(type_name)
    if cls is None:
        cls = _make(type_name, DEFINITIONS[type_name])
    return cls


def _make(type_name, text):
    package_name, _, name = type_name.split("/")
    constants, members = {}, []
    for line in text.split("\n") if text else ():
        kind, _, rest = line.partition(" ")
        constant, equals, value = rest.partition("=")
        if equals and " " not in constant:
            constants[constant] = _literal(_IDL.get(kind, kind), value)
        else:
            members.append(Member(line, type_name))
    module = f"{package_name}.msg.{_module_name(name)}"
    defaults = {m.name.upper() + "__DEFAULT": m.default for m in members if m.default is not None}
    meta_space = {"__module__": module, "__doc__": f"Metaclass of message '{name}'.", "_mailsim_type": type_name}
    meta_space[f"_Metaclass_{name}__constants"] = dict(constants)
    for constant, value in constants.items():
        meta_space[constant] = property(_reads(value), None, None, f"Message constant '{constant}'.")
    for default, value in defaults.items():
        field = default[: -len("__DEFAULT")].lower()
        meta_space[default] = property(_reads(value), None, None, f"Return default value for message field '{field}'.")
    meta = type(f"Metaclass_{name}", (MessageMeta,), meta_space)
    if constants:
        listed = "".join(f"      {constant}\n" for constant in constants)
        doc = f"\n    Message class '{name}'.\n\n    Constants:\n{listed}    "
    else:
        doc = f"Message class '{name}'."
    init = FunctionType(Message.__init__.__code__, Message.__init__.__globals__, "__init__")
    init.__qualname__ = f"{name}.__init__"
    space = {
        **constants,
        **defaults,
        "__module__": module,
        "__doc__": doc,
        "__slots__": [m.slot for m in members] + ["_check_fields"],
        "_fields_and_field_types": {m.name: m.field_type() for m in members},
        "SLOT_TYPES": tuple(m.slot_type() for m in members),
        "__init__": init,
        "_MEMBERS": tuple(members),
        "_CHECK_DEFAULT": _checks_of(package_name),
        "_mailsim_type": type_name,
        "_repr_name": f"{package_name}.msg.{name}",
        "_WIRE": None,
    }
    for m in members:
        space[m.name] = _property(m, type_name)
    cls = meta(name, (Message,), space)
    TYPES[type_name] = cls
    return cls


def is_message_class(value):
    """Whether ``value`` is a ROS 2 message class made here."""
    return isinstance(value, MessageMeta) and value is not Message


def type_name_of(cls):
    """The ROS 2 type name of message class ``cls``: ``std_msgs/msg/String``."""
    return cls._mailsim_type


def package(module, namespace):
    """``__getattr__`` and ``__dir__`` for the simulated message module ``module`` (``std_msgs.msg``), whose
    globals are ``namespace``: each of the package's classes is made when the node first uses it. Field
    checks are on for the package's classes if the environment says so now, as the package is imported."""
    package_name = module.split(".")[0]
    prefix = package_name + "/msg/"
    names = [key[len(prefix) :] for key in DEFINITIONS if key.startswith(prefix)]
    _checks_of(package_name)
    return message_module(module, namespace, names, lambda name: get(prefix + name))


_PLAIN = frozenset({str, int, float, bool, type(None)})
"""Types that are their own wire form (exactly these: a subclass, such as numpy's float64, is converted)."""


def _plan(cls):
    """How the fields of ``cls`` cross the wire: (name, slot, kind, what the kind needs), made once."""
    plan = []
    for m in cls._MEMBERS:
        extra = None
        kind = m.kind
        if kind == MESSAGE:
            extra = get(m.base)
        elif kind == NUMBERS:
            extra = _CODES[m.base]
        elif kind == NUMPY:
            extra = m.dtype
        elif kind == LIST:
            extra = get(m.base) if m.nested else OCTET if m.base == "octet" else SCALAR
        plan.append((m.name, m.slot, kind, extra))
    cls._WIRE = plan = tuple(plan)
    return plan


def _plain(value):
    """A field's value that is not its own wire form, as one (numpy's scalars, bytes)."""
    if isinstance(value, (bytes, bytearray)):
        return list(value)
    if hasattr(value, "tolist"):
        return value.tolist()
    return as_json(value)


def to_wire(msg):
    """Message ``msg`` as JSON-ready data (see the module's docstring)."""
    cls = type(msg)
    wire = {"_t": cls._mailsim_type}
    for name, slot, kind, extra in cls._WIRE or _plan(cls):
        value = getattr(msg, slot)
        if kind <= FLOAT:
            wire[name] = value if type(value) in _PLAIN else _plain(value)
        elif kind == MESSAGE:
            wire[name] = to_wire(value)
        elif kind in (NUMBERS, NUMPY):
            wire[name] = value.tolist()
        elif kind == OCTET:
            wire[name] = value[0]
        elif extra == OCTET:
            wire[name] = [v[0] for v in value]
        elif extra == SCALAR:
            wire[name] = [v if type(v) in _PLAIN else _plain(v) for v in value]
        else:
            wire[name] = [to_wire(v) for v in value]
    return wire


def from_wire(data):
    """The message :func:`to_wire` made, its fields of their types: numeric sequences ``array.array``,
    numeric arrays numpy's, floats float, octets bytes."""
    name = data["_t"]
    return _decode(TYPES.get(name) or get(name), data)


def _decode(cls, data):
    msg = cls.__new__(cls)  # every field is set here, as a received message's are
    msg._check_fields = cls._CHECK_DEFAULT
    for name, slot, kind, extra in cls._WIRE or _plan(cls):
        value = data[name]
        if kind == SCALAR:
            pass
        elif kind == FLOAT:
            if type(value) is not float:
                value = float(value)
        elif kind == MESSAGE:
            value = _decode(extra, value)
        elif kind == NUMBERS:
            value = array.array(extra, value)
        elif kind == NUMPY:
            value = _NUMPY[0].array(value, dtype=extra)
        elif kind == OCTET:
            value = bytes((value,))
        elif extra == SCALAR:
            value = list(value)
        elif extra == OCTET:
            value = [bytes((v,)) for v in value]
        else:
            value = [_decode(extra, v) for v in value]
        setattr(msg, slot, value)
    return msg


def wrong_field(msg, path=""):
    """The first field of ``msg`` whose value rclpy's conversion to the middleware's message could not
    take (it asserts each field's Python type), in words (``"field linear.x must be a float, got int 1"``);
    None when every field's can be."""
    for m in type(msg)._MEMBERS:
        problem = _wrong(getattr(msg, m.slot), m, path + m.name)
        if problem is not None:
            return problem
    return None


def _wrong(value, m, where):
    kind = m.kind
    if kind == FLOAT:
        return None if isinstance(value, float) else _got(where, "a float", value)
    if kind == SCALAR:
        return _wrong_scalar(value, m.base, where)
    if kind == OCTET:
        return None if isinstance(value, bytes) else _got(where, "a bytes of length 1", value)
    if kind == MESSAGE:
        return _wrong_message(value, m.base, where)
    if kind != LIST:  # array.array and numpy arrays: their setters made them so
        return None
    if isinstance(value, (str, bytes, dict)) or not hasattr(value, "__len__") or not hasattr(value, "__iter__"):
        return _got(where, f"a list of {m.pytype_name()}", value)
    if m.size is not None and len(value) != m.size:
        return _got(where, f"a list of {m.size} {m.pytype_name()}", value)
    for k, item in enumerate(value):
        at = f"{where}[{k}]"
        if m.nested:
            problem = _wrong_message(item, m.base, at)
        elif m.base == "octet":
            problem = None if isinstance(item, bytes) else _got(at, "a bytes of length 1", item)
        else:
            problem = _wrong_scalar(item, m.base, at)
        if problem is not None:
            return problem
    return None


def _wrong_scalar(value, base, where):
    if base == "string":
        return None if isinstance(value, str) else _got(where, "a str", value)
    if base == "boolean":
        return None if isinstance(value, bool) else _got(where, "a bool", value)
    if base in _FLOAT_BOUNDS:
        return None if isinstance(value, float) else _got(where, "a float", value)
    return None if isinstance(value, int) else _got(where, "an int", value)


def _wrong_message(value, base, where):
    cls = get(base)
    if not isinstance(value, cls):
        return _got(where, "a " + cls._repr_name, value)
    return wrong_field(value, where + ".")


def _got(where, expected, value):
    shown = repr(value)
    return f"field {where} must be {expected}, got {type(value).__name__} {shown[:60]}"
