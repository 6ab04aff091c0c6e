"""rclpy.parameter: a node's parameters, typed by their value."""

from __future__ import annotations

import array
from enum import Enum

from _mailsim_ros.plain import plain_value

PARAMETER_SEPARATOR_STRING = "."


class Parameter:
    class Type(Enum):
        NOT_SET = 0
        BOOL = 1
        INTEGER = 2
        DOUBLE = 3
        STRING = 4
        BYTE_ARRAY = 5
        BOOL_ARRAY = 6
        INTEGER_ARRAY = 7
        DOUBLE_ARRAY = 8
        STRING_ARRAY = 9

        @classmethod
        def from_parameter_value(cls, parameter_value):
            """The type of ``parameter_value``; TypeError if it can have none."""
            if parameter_value is None:
                return cls.NOT_SET
            if isinstance(parameter_value, bool):
                return cls.BOOL
            if isinstance(parameter_value, int):
                return cls.INTEGER
            if isinstance(parameter_value, float):
                return cls.DOUBLE
            if isinstance(parameter_value, str):
                return cls.STRING
            if isinstance(parameter_value, (list, tuple, array.array)):
                for kind, element in ((cls.BYTE_ARRAY, bytes), (cls.BOOL_ARRAY, bool), (cls.INTEGER_ARRAY, int),
                                      (cls.DOUBLE_ARRAY, float), (cls.STRING_ARRAY, str)):  # fmt: skip
                    if all(isinstance(v, element) for v in parameter_value):
                        return kind
                raise TypeError(f"The given value is not a list of one of the allowed types '{parameter_value}'.")
            raise TypeError(f"The given value is not one of the allowed types '{parameter_value}'.")

        def check(self, parameter_value):
            cls = type(self)
            if self is cls.NOT_SET:
                return parameter_value is None
            scalar = {cls.BOOL: bool, cls.INTEGER: int, cls.DOUBLE: float, cls.STRING: str}.get(self)
            if scalar is not None:
                return isinstance(parameter_value, scalar)
            sequences = (list, tuple, array.array) if self in (cls.INTEGER_ARRAY, cls.DOUBLE_ARRAY) else (list, tuple)
            element = {cls.BYTE_ARRAY: bytes, cls.BOOL_ARRAY: bool, cls.INTEGER_ARRAY: int,
                       cls.DOUBLE_ARRAY: float, cls.STRING_ARRAY: str}[self]  # fmt: skip
            return isinstance(parameter_value, sequences) and all(isinstance(v, element) for v in parameter_value)

    @classmethod
    def from_parameter_msg(cls, param_msg):
        type_ = Parameter.Type(param_msg.value.type)
        return cls(param_msg.name, type_, parameter_value_to_python(param_msg.value) if type_.value else None)

    def __init__(self, name, type_=None, value=None):
        if type_ is None:
            type_ = Parameter.Type.from_parameter_value(value)
        if not isinstance(type_, Parameter.Type):
            raise TypeError(f"type must be an instance of '{Parameter.Type!r}'")
        if not type_.check(value):
            raise ValueError(f"Type '{type_}' and value '{value}' do not agree")
        self._type_, self._name, self._value = type_, name, value

    @property
    def name(self):
        return self._name

    @property
    def type_(self):
        return self._type_

    @property
    def value(self):
        return self._value

    def __repr__(self):
        return f"Parameter(name={self._name!r}, type_={self._type_}, value={self._value!r})"

    def get_parameter_value(self):
        from rcl_interfaces.msg import ParameterValue

        value = ParameterValue(type=self._type_.value)
        field = _FIELDS.get(self._type_)
        if field is not None:
            setattr(value, field, self._value)
        return value

    def to_parameter_msg(self):
        from rcl_interfaces.msg import Parameter as ParameterMsg

        return ParameterMsg(name=self._name, value=self.get_parameter_value())


_FIELDS = {
    Parameter.Type.BOOL: "bool_value",
    Parameter.Type.INTEGER: "integer_value",
    Parameter.Type.DOUBLE: "double_value",
    Parameter.Type.STRING: "string_value",
    Parameter.Type.BYTE_ARRAY: "byte_array_value",
    Parameter.Type.BOOL_ARRAY: "bool_array_value",
    Parameter.Type.INTEGER_ARRAY: "integer_array_value",
    Parameter.Type.DOUBLE_ARRAY: "double_array_value",
    Parameter.Type.STRING_ARRAY: "string_array_value",
}


def parameter_value_to_python(parameter_value):
    """The Python value of an ``rcl_interfaces/msg/ParameterValue``."""
    type_ = Parameter.Type(parameter_value.type)
    if type_ is Parameter.Type.NOT_SET:
        return None
    value = getattr(parameter_value, _FIELDS[type_])
    return list(value) if type_.name.endswith("ARRAY") else value


def get_parameter_value(string_value):
    """An ``rcl_interfaces/msg/ParameterValue`` guessed from ``string_value`` read as YAML."""
    from rcl_interfaces.msg import ParameterValue

    value = yaml_value(string_value)
    try:
        type_ = Parameter.Type.from_parameter_value(value)
    except TypeError:
        type_, value = Parameter.Type.STRING, string_value
    if type_ is Parameter.Type.NOT_SET:
        type_, value = Parameter.Type.STRING, string_value
    result = ParameterValue(type=type_.value)
    setattr(result, _FIELDS[type_], value)
    return result


def yaml_value(text):
    """``text`` read as a YAML value, as rcl reads ``-p name:=value`` (``1`` an int, ``[1, 2]`` a list, ``x`` a
    string); an interpreter without PyYAML reads numbers and true/false alone."""
    try:
        import yaml
    except ImportError:
        return plain_value(text)
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text
