"""launch.substitutions: the values of a launch file worked out as it is visited."""

import os

from . import Substitution, unsimulated
from .utilities import normalize_to_list_of_substitutions, perform_substitutions, yaml_value


class SubstitutionFailure(RuntimeError):
    pass


class TextSubstitution(Substitution):
    def __init__(self, *, text):
        if not isinstance(text, str):
            raise TypeError(f"TextSubstitution expected text to be a str, got {type(text).__name__!r}")
        self.__text = text

    @property
    def text(self):
        return self.__text

    def perform(self, context):
        return self.__text

    def describe(self):
        return repr(self.__text)


class LaunchConfiguration(Substitution):
    """The value of a launch configuration: a launch argument's, or one set by ``SetLaunchConfiguration``."""

    def __init__(self, variable_name, *, default=None):
        self.__variable_name = normalize_to_list_of_substitutions(variable_name)
        if default is None:
            self.__default = None
        else:
            items = default if isinstance(default, (list, tuple)) else [default]
            self.__default = normalize_to_list_of_substitutions(
                [item if isinstance(item, (str, Substitution)) else str(item) for item in items]
            )

    @property
    def variable_name(self):
        return self.__variable_name

    def perform(self, context):
        name = perform_substitutions(context, self.__variable_name)
        if name not in context.launch_configurations:
            if self.__default is None:
                raise SubstitutionFailure(f"launch configuration '{name}' does not exist")
            return perform_substitutions(context, self.__default)
        return context.launch_configurations[name]

    def describe(self):
        return f"LaunchConfig('{' + '.join(s.describe() for s in self.__variable_name)}')"


class PathJoinSubstitution(Substitution):
    """Paths joined as ``os.path.join`` joins them."""

    def __init__(self, substitutions):
        self.__substitutions = normalize_to_list_of_substitutions(substitutions)

    @property
    def substitutions(self):
        return self.__substitutions

    def perform(self, context):
        return os.path.join(*[sub.perform(context) for sub in self.__substitutions])

    def __truediv__(self, additional_path):
        return PathJoinSubstitution([*self.__substitutions, *normalize_to_list_of_substitutions(additional_path)])

    def describe(self):
        return f"PathJoin('{' + '.join(s.describe() for s in self.__substitutions)}')"


class ThisLaunchFileDir(Substitution):
    def perform(self, context):
        return _local(context, "current_launch_file_directory")


class ThisLaunchFile(Substitution):
    def perform(self, context):
        return _local(context, "current_launch_file_path")


def _local(context, name):
    value = context.get_locals_as_dict().get(name)
    if value is None:
        raise SubstitutionFailure(f"{name} not found in context")
    return value


class EnvironmentVariable(Substitution):
    """The value of an environment variable of mailsim's (as of ros2 launch's) environment."""

    def __init__(self, name, *, default_value=None):
        self.__name = normalize_to_list_of_substitutions(name)
        self.__default = None if default_value is None else normalize_to_list_of_substitutions(default_value)

    def perform(self, context):
        name = perform_substitutions(context, self.__name)
        default = None if self.__default is None else perform_substitutions(context, self.__default)
        value = os.environ.get(name, default)
        if value is None:
            raise SubstitutionFailure(f"environment variable '{name}' does not exist")
        return value


class LocalSubstitution(Substitution):
    def __init__(self, expression, description=None):
        self.__expression = expression

    def perform(self, context):
        try:
            return str(eval("context.locals." + self.__expression, {"context": context}))
        except AttributeError:
            raise SubstitutionFailure(f"local '{self.__expression}' not found in context") from None


class PythonExpression(Substitution):
    """The text of a Python expression's value, evaluated as launch evaluates it (``math``'s names at hand)."""

    def __init__(self, expression, python_modules=("math",)):
        self.__expression = normalize_to_list_of_substitutions(expression)
        self.__modules = [normalize_to_list_of_substitutions(m) for m in python_modules]

    def perform(self, context):
        import importlib

        names = {}
        for module in self.__modules:
            loaded = importlib.import_module(perform_substitutions(context, module))
            if loaded.__name__ == "math":
                names.update(vars(loaded))
            names[loaded.__name__] = loaded
        return str(eval(perform_substitutions(context, self.__expression), {}, names))


def _truth(context, subs):
    from .conditions import evaluate_condition_expression

    return evaluate_condition_expression(context, subs)


class NotSubstitution(Substitution):
    def __init__(self, value):
        self.__value = normalize_to_list_of_substitutions(value)

    def perform(self, context):
        return str(not _truth(context, self.__value)).lower()


class AndSubstitution(Substitution):
    def __init__(self, left, right):
        self.__left, self.__right = (normalize_to_list_of_substitutions(x) for x in (left, right))

    def perform(self, context):
        return str(_truth(context, self.__left) and _truth(context, self.__right)).lower()


class OrSubstitution(Substitution):
    def __init__(self, left, right):
        self.__left, self.__right = (normalize_to_list_of_substitutions(x) for x in (left, right))

    def perform(self, context):
        return str(_truth(context, self.__left) or _truth(context, self.__right)).lower()


class EqualsSubstitution(Substitution):
    """``true`` when both sides perform to the same text (or the same value, read as launch reads them)."""

    def __init__(self, left, right):
        self.__left, self.__right = left, right

    def perform(self, context):
        left, right = (_performed(context, side) for side in (self.__left, self.__right))
        return str(left == right).lower()


class NotEqualsSubstitution(EqualsSubstitution):
    def perform(self, context):
        return "false" if super().perform(context) == "true" else "true"


def _performed(context, side):
    if isinstance(side, (Substitution, list, tuple)) and not isinstance(side, str):
        text = perform_substitutions(context, normalize_to_list_of_substitutions(side))
    else:
        text = str(side) if not isinstance(side, bool) else str(side).lower()
    return yaml_value(text)


class IfElseSubstitution(Substitution):
    def __init__(self, condition, if_value="", else_value=""):
        self.__condition = normalize_to_list_of_substitutions(condition)
        self.__if = normalize_to_list_of_substitutions(if_value)
        self.__else = normalize_to_list_of_substitutions(else_value)

    def perform(self, context):
        chosen = self.__if if _truth(context, self.__condition) else self.__else
        return perform_substitutions(context, chosen)


Command = unsimulated(
    Substitution, "launch.substitutions.Command", "a launch file's commands are not run: give the value itself"
)
FindExecutable = unsimulated(
    Substitution, "launch.substitutions.FindExecutable", "a launch file's commands are not run"
)
AnonName = unsimulated(
    Substitution, "launch.substitutions.AnonName", "anonymous names are not simulated in launch files: name the node"
)
FileContent = unsimulated(
    Substitution, "launch.substitutions.FileContent", "give the value itself, or the file as a parameters file"
)
LaunchLogDir = unsimulated(
    Substitution, "launch.substitutions.LaunchLogDir", "ros2 launch's log folder is not simulated"
)

__all__ = [
    "AndSubstitution",
    "AnonName",
    "Command",
    "EnvironmentVariable",
    "EqualsSubstitution",
    "FileContent",
    "FindExecutable",
    "IfElseSubstitution",
    "LaunchConfiguration",
    "LaunchLogDir",
    "LocalSubstitution",
    "NotEqualsSubstitution",
    "NotSubstitution",
    "OrSubstitution",
    "PathJoinSubstitution",
    "PythonExpression",
    "SubstitutionFailure",
    "TextSubstitution",
    "ThisLaunchFile",
    "ThisLaunchFileDir",
]
