"""launch_ros.parameter_descriptions: a parameter's value, a parameter, a parameters file."""

import os

from launch.utilities import normalize_to_list_of_substitutions, perform_substitutions

from .utilities import yaml_value


class ParameterValue:
    """A parameter's value; ``value_type`` coerces a substitution's text (``str`` keeps it a string)."""

    def __init__(self, value, *, value_type=None):
        self.__value, self.__value_type = value, value_type

    @property
    def value(self):
        return self.__value

    @property
    def value_type(self):
        return self.__value_type

    def evaluate(self, context):
        value = self.__value
        if isinstance(value, (bool, int, float)):
            return value
        if isinstance(value, (list, tuple)) and all(isinstance(v, (bool, int, float)) for v in value):
            return list(value)
        text = perform_substitutions(context, normalize_to_list_of_substitutions(value))
        kind = self.__value_type
        if kind is str:
            return text
        read = yaml_value(text) if text else ""
        if kind in (int, float) and not isinstance(read, bool):
            return kind(read)
        if kind is bool and isinstance(read, bool):
            return read
        if kind is None:
            return read
        raise TypeError(f"cannot read {text!r} as a {getattr(kind, '__name__', kind)}")


class Parameter:
    """One parameter (``name``, ``value``), given to the node as ``-p name:=value``."""

    def __init__(self, name, value, *, value_type=None):
        self.__name = normalize_to_list_of_substitutions(name)
        self.__value = ParameterValue(value, value_type=value_type)

    @property
    def name(self):
        return self.__name

    @property
    def value(self):
        return self.__value.value

    def evaluate(self, context):
        return perform_substitutions(context, self.__name), self.__value.evaluate(context)


class ParameterFile:
    """A parameters file (YAML); ``allow_substs`` is not simulated."""

    def __init__(self, param_file, *, allow_substs=False):
        path = isinstance(param_file, os.PathLike)
        self.__file = param_file if path else normalize_to_list_of_substitutions(param_file)
        self.__allow_substs = allow_substs

    @property
    def param_file(self):
        return self.__file

    def evaluate(self, context):
        if self.__allow_substs not in (False, None):
            from launch import NotSimulated, where

            raise NotSimulated("ParameterFile(allow_substs=True)", where(), "give the parameters file as it is")
        if isinstance(self.__file, os.PathLike):
            return os.fspath(self.__file)
        return perform_substitutions(context, self.__file)


__all__ = ["Parameter", "ParameterFile", "ParameterValue"]
