"""launch.actions: what a launch file does, visited as ``ros2 launch`` visits it."""

import os

from . import Action, LaunchDescription, unsimulated
from .utilities import normalize_to_list_of_substitutions, perform_substitutions


def _text(context, value):
    return perform_substitutions(context, normalize_to_list_of_substitutions(value))


class DeclareLaunchArgument(Action):
    """A launch argument (``name:=value`` on the command line), its value in the launch configuration ``name``."""

    def __init__(self, name, *, default_value=None, description=None, choices=None, **kwargs):
        super().__init__(**kwargs)
        self.__name = name
        self.__default = None if default_value is None else normalize_to_list_of_substitutions(default_value)
        if choices is not None:
            if len(choices) == 0:
                raise RuntimeError("Provided choices arg is empty. Use None to ignore the choice list.")
            if isinstance(default_value, str) and default_value not in choices:
                raise RuntimeError(f'Provided default_value "{default_value}" is not in provided choices "{choices}".')
        if description is None:
            self.__description = "no description given" if choices is None else "One of: " + str(choices)
        else:
            self.__description = description
            if choices is not None:
                self.__description += ("" if description.endswith(".") else ".") + " Valid choices are: " + str(choices)
        self.__choices = choices
        self._conditionally_included = False

    @property
    def name(self):
        return self.__name

    @property
    def default_value(self):
        return self.__default

    @property
    def description(self):
        return self.__description

    @property
    def choices(self):
        return self.__choices

    def execute(self, context):
        if self.__name not in context.launch_configurations:
            if self.__default is None:
                raise RuntimeError(f'Required launch argument "{self.__name}" was not provided.')
            context.launch_configurations[self.__name] = perform_substitutions(context, self.__default)
        if self.__choices is not None:
            value = context.launch_configurations[self.__name]
            if value not in self.__choices:
                raise RuntimeError(
                    f'Argument "{self.__name}" provided value "{value}" is not valid. Valid options are: '
                    f"{self.__choices}"
                )


class SetLaunchConfiguration(Action):
    def __init__(self, name, value, **kwargs):
        super().__init__(**kwargs)
        self.__name = normalize_to_list_of_substitutions(name)
        self.__value = normalize_to_list_of_substitutions(value)

    def execute(self, context):
        name = perform_substitutions(context, self.__name)
        context.launch_configurations[name] = perform_substitutions(context, self.__value)


class UnsetLaunchConfiguration(Action):
    def __init__(self, name, **kwargs):
        super().__init__(**kwargs)
        self.__name = normalize_to_list_of_substitutions(name)

    def execute(self, context):
        context.launch_configurations.pop(perform_substitutions(context, self.__name), None)


class PushLaunchConfigurations(Action):
    def execute(self, context):
        context._push_launch_configurations()


class PopLaunchConfigurations(Action):
    def execute(self, context):
        context._pop_launch_configurations()


class ResetLaunchConfigurations(Action):
    def __init__(self, launch_configurations=None, **kwargs):
        super().__init__(**kwargs)
        self.__given = launch_configurations

    def execute(self, context):
        keep = {}
        for name, value in (self.__given or {}).items():
            name = perform_substitutions(context, normalize_to_list_of_substitutions(name))
            keep[name] = perform_substitutions(context, normalize_to_list_of_substitutions(value))
        context._reset_launch_configurations(keep)


class GroupAction(Action):
    """Actions together, in a scope of launch configurations of their own (``scoped``, the default)."""

    def __init__(self, actions, *, scoped=True, forwarding=True, launch_configurations=None, **kwargs):
        super().__init__(**kwargs)
        self.__actions = list(actions)
        self.__scoped, self.__forwarding = scoped, forwarding
        self.__configurations = dict(launch_configurations or {})

    def get_sub_entities(self):
        return self.__actions

    def execute(self, context):
        settings = [SetLaunchConfiguration(k, v) for k, v in self.__configurations.items()]
        if not self.__scoped:
            return [*settings, *self.__actions]
        if self.__forwarding:
            return [PushLaunchConfigurations(), *settings, *self.__actions, PopLaunchConfigurations()]
        return [
            PushLaunchConfigurations(),
            ResetLaunchConfigurations(self.__configurations),
            *self.__actions,
            PopLaunchConfigurations(),
        ]


class IncludeLaunchDescription(Action):
    """Another launch file's description, with ``launch_arguments`` ((name, value) pairs) as its arguments."""

    def __init__(self, launch_description_source, *, launch_arguments=None, **kwargs):
        super().__init__(**kwargs)
        if isinstance(launch_description_source, LaunchDescription):
            from . import LaunchDescriptionSource

            launch_description_source = LaunchDescriptionSource(launch_description_source)
        self.__source = launch_description_source
        self.__arguments = [] if launch_arguments is None else list(launch_arguments)

    @property
    def launch_description_source(self):
        return self.__source

    @property
    def launch_arguments(self):
        return self.__arguments

    def execute(self, context):
        description = self.__source.get_launch_description(context)
        location = os.path.abspath(self.__source.location)
        context.extend_locals({
            "current_launch_file_path": location,
            "current_launch_file_directory": os.path.dirname(location),
        })  # fmt: skip
        given = [_text(context, name) for name, _ in self.__arguments]
        for argument in description.get_launch_arguments():
            if argument._conditionally_included or argument.default_value is not None:
                continue
            if argument.name not in given:
                error = RuntimeError(
                    f"Included launch description missing required argument '{argument.name}' (description: "
                    f"'{argument.description}'), given: [{', '.join(given)}]"
                )
                error.where = argument._where
                raise error
        settings = [SetLaunchConfiguration(name, value) for name, value in self.__arguments]
        return [*settings, description]


class LogInfo(Action):
    """A line ros2 launch logs (``[INFO] [launch.user]: ...``)."""

    def __init__(self, *, msg, **kwargs):
        super().__init__(**kwargs)
        self.__msg = normalize_to_list_of_substitutions(msg)

    @property
    def msg(self):
        return self.__msg

    def execute(self, context):
        context.logs.append(("launch.user", perform_substitutions(context, self.__msg)))


class OpaqueFunction(Action):
    """``function(context, *args, **kwargs)``, called as it is visited; the entities it returns are visited next."""

    def __init__(self, *, function, args=None, kwargs=None, **left_over_kwargs):
        super().__init__(**left_over_kwargs)
        if not callable(function):
            raise TypeError(f"OpaqueFunction expected a callable for 'function', got '{type(function)}'")
        self.__function, self.__args, self.__kwargs = function, list(args or []), dict(kwargs or {})

    def execute(self, context):
        return self.__function(context, *self.__args, **self.__kwargs)


_PROCESSES = "mailsim starts the launch_ros.actions.Node actions of a launch file, and no other processes"
_EVENTS = "events and their handlers are not simulated: mailsim starts every node as the launch begins"
_ENVIRONMENT = "the nodes run in mailsim's environment"

ExecuteProcess = unsimulated(Action, "launch.actions.ExecuteProcess", _PROCESSES)
ExecuteLocal = unsimulated(Action, "launch.actions.ExecuteLocal", _PROCESSES)
TimerAction = unsimulated(Action, "launch.actions.TimerAction", "mailsim starts every node as the launch begins")
RegisterEventHandler = unsimulated(Action, "launch.actions.RegisterEventHandler", _EVENTS)
UnregisterEventHandler = unsimulated(Action, "launch.actions.UnregisterEventHandler", _EVENTS)
EmitEvent = unsimulated(Action, "launch.actions.EmitEvent", _EVENTS)
Shutdown = unsimulated(Action, "launch.actions.Shutdown", "the episode ends the launch")
OpaqueCoroutine = unsimulated(Action, "launch.actions.OpaqueCoroutine", _EVENTS)
SetEnvironmentVariable = unsimulated(Action, "launch.actions.SetEnvironmentVariable", _ENVIRONMENT)
AppendEnvironmentVariable = unsimulated(Action, "launch.actions.AppendEnvironmentVariable", _ENVIRONMENT)
UnsetEnvironmentVariable = unsimulated(Action, "launch.actions.UnsetEnvironmentVariable", _ENVIRONMENT)
PushEnvironment = unsimulated(Action, "launch.actions.PushEnvironment", _ENVIRONMENT)
PopEnvironment = unsimulated(Action, "launch.actions.PopEnvironment", _ENVIRONMENT)
ResetEnvironment = unsimulated(Action, "launch.actions.ResetEnvironment", _ENVIRONMENT)

__all__ = [
    "AppendEnvironmentVariable",
    "DeclareLaunchArgument",
    "EmitEvent",
    "ExecuteLocal",
    "ExecuteProcess",
    "GroupAction",
    "IncludeLaunchDescription",
    "LogInfo",
    "OpaqueCoroutine",
    "OpaqueFunction",
    "PopEnvironment",
    "PopLaunchConfigurations",
    "PushEnvironment",
    "PushLaunchConfigurations",
    "RegisterEventHandler",
    "ResetEnvironment",
    "ResetLaunchConfigurations",
    "SetEnvironmentVariable",
    "SetLaunchConfiguration",
    "Shutdown",
    "TimerAction",
    "UnregisterEventHandler",
    "UnsetEnvironmentVariable",
    "UnsetLaunchConfiguration",
]
