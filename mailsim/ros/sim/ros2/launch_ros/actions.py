"""launch_ros.actions: nodes, and the namespaces, parameters and remappings of their scope.

``Node`` records, as it is visited, the node process ``ros2 launch`` would start: its package and executable,
name, namespace (pushed namespaces before it), its arguments, parameters (dicts evaluated as launch_ros
evaluates them, files, single parameters; those ``SetParameter`` set in its scope first) and remappings (those
``SetRemap`` set first). mailsim builds its command line from that record as launch_ros builds it.
"""

from launch import Action, NotSimulated, unsimulated
from launch.conditions import evaluate_condition_expression
from launch.utilities import normalize_to_list_of_substitutions, perform_substitutions

from .parameter_descriptions import Parameter, ParameterFile
from .utilities import (
    evaluate_parameter_dict,
    make_namespace_absolute,
    normalize_parameter_dict,
    prefix_namespace,
    yaml_text,
)

_IGNORED = {"output", "emulate_tty", "sigterm_timeout", "sigkill_timeout", "output_format", "cached_output", "log_cmd"}
"""ExecuteProcess options that change how ros2 launch shows or stops a process, not what it runs: read, and left."""

_REFUSED = {
    "cwd": "a node runs in its package's folder",
    "env": "the nodes run in mailsim's environment",
    "additional_env": "the nodes run in mailsim's environment",
    "shell": "a node's process is started without a shell",
    "prefix": "a node's process is started as it is, without a prefix command",
    "on_exit": "events and their handlers are not simulated",
    "respawn": "a node that ends is not started again",
    "respawn_delay": "a node that ends is not started again",
    "respawn_max_retries": "a node that ends is not started again",
}
"""ExecuteProcess options mailsim does not simulate, refused when given (respawn only when true)."""


def _text(context, value):
    return perform_substitutions(context, normalize_to_list_of_substitutions(value))


class Node(Action):
    """A ROS node's process, started from a package's executable (see the module's description)."""

    def __init__(self, *, executable, package=None, name=None, namespace=None, exec_name=None, parameters=None,
                 remappings=None, ros_arguments=None, arguments=None, condition=None, **kwargs):  # fmt: skip
        super().__init__(condition=condition)
        unknown = sorted(set(kwargs) - _IGNORED - set(_REFUSED))
        if unknown:
            import difflib

            known = ["executable", "package", "name", "namespace", "exec_name", "parameters", "remappings",
                     "ros_arguments", "arguments", "condition", *_IGNORED, *_REFUSED]  # fmt: skip
            close = difflib.get_close_matches(unknown[0], known, 1)
            hint = f" Did you mean {close[0]!r}?" if close else ""
            raise TypeError(f"Node.__init__() got an unexpected keyword argument {unknown[0]!r}.{hint}".rstrip("."))
        self.__options = kwargs
        self.__package, self.__executable, self.__name = package, executable, name
        self.__namespace, self.__exec_name = namespace, exec_name
        if parameters is not None and not isinstance(parameters, (list, tuple)):
            raise TypeError(f"Expecting list of parameters, got {parameters!r}")
        self.__parameters = [self._normalized(p) for p in (parameters or [])]
        self.__remappings = [
            (normalize_to_list_of_substitutions(src), normalize_to_list_of_substitutions(dst))
            for src, dst in (remappings or [])
        ]
        self.__ros_arguments = None if ros_arguments is None else list(ros_arguments)
        self.__arguments = [] if arguments is None else list(arguments)

    @staticmethod
    def _normalized(parameter):
        if isinstance(parameter, dict):
            return ("dict", normalize_parameter_dict(parameter))
        if isinstance(parameter, (Parameter, ParameterFile)):
            return ("description", parameter)
        return ("file", ParameterFile(parameter))

    @property
    def node_package(self):
        return self.__package

    @property
    def node_executable(self):
        return self.__executable

    def execute(self, context):
        for option, instead in sorted(_REFUSED.items()):
            value = self.__options.get(option)
            if option == "respawn" and value is not None and not isinstance(value, bool):
                value = evaluate_condition_expression(context, normalize_to_list_of_substitutions(value))
            if value not in (None, False):
                raise NotSimulated(f"launch_ros.actions.Node({option}=...)", self._where, instead)
        if self.__package is None:
            raise NotSimulated(
                "launch_ros.actions.Node without a package", self._where, "mailsim runs the executables of packages"
            )
        namespace = None if self.__namespace is None else _text(context, self.__namespace)
        pushed = context.launch_configurations.get("ros_namespace")
        namespace = make_namespace_absolute(prefix_namespace(pushed, namespace))
        parameters = []
        for parameter in context.launch_configurations.get("global_params", []):
            if isinstance(parameter, tuple):
                parameters.append(["rule", f"{parameter[0]}:={parameter[1]}"])
            else:
                parameters.append(["file", parameter])
        for kind, parameter in self.__parameters:
            if kind == "dict":
                parameters.append(["dict", evaluate_parameter_dict(context, parameter)])
            elif isinstance(parameter, Parameter):
                name, value = parameter.evaluate(context)
                parameters.append(["rule", f"{name}:={yaml_text(value)}"])
            else:
                parameters.append(["file", parameter.evaluate(context)])
        ros_arguments = self.__ros_arguments or []
        remaps = [list(r) for r in context.launch_configurations.get("ros_remaps", [])]
        remaps += [[_text(context, src), _text(context, dst)] for src, dst in self.__remappings]
        context.nodes.append({
            "where": self._where,
            "package": _text(context, self.__package),
            "executable": _text(context, self.__executable),
            "exec_name": None if self.__exec_name is None else _text(context, self.__exec_name),
            "name": None if self.__name is None else _text(context, self.__name),
            "namespace": namespace,
            "arguments": [_text(context, a) for a in self.__arguments],
            "ros_arguments": None if self.__ros_arguments is None else [_text(context, a) for a in ros_arguments],
            "parameters": parameters,
            "remappings": remaps,
        })  # fmt: skip


class PushROSNamespace(Action):
    """The namespace of the nodes after it in its scope, pushed under the one before."""

    def __init__(self, namespace, **kwargs):
        super().__init__(**kwargs)
        self.__namespace = normalize_to_list_of_substitutions(namespace)

    def execute(self, context):
        pushed = perform_substitutions(context, self.__namespace)
        before = context.launch_configurations.get("ros_namespace")
        context.launch_configurations["ros_namespace"] = make_namespace_absolute(prefix_namespace(before, pushed))


PushRosNamespace = PushROSNamespace


class SetParameter(Action):
    """A parameter given to every node after it in its scope."""

    def __init__(self, name, value, **kwargs):
        super().__init__(**kwargs)
        self.__parameters = normalize_parameter_dict({name: value})

    def execute(self, context):
        evaluated = evaluate_parameter_dict(context, self.__parameters)
        given = list(context.launch_configurations.get("global_params", []))
        context.launch_configurations["global_params"] = [*given, *evaluated.items()]


class SetUseSimTime(SetParameter):
    def __init__(self, value, **kwargs):
        super().__init__("use_sim_time", value, **kwargs)


class SetParametersFromFile(Action):
    """A parameters file given to every node after it in its scope."""

    def __init__(self, filename, **kwargs):
        super().__init__(**kwargs)
        self.__file = ParameterFile(filename)

    def execute(self, context):
        given = list(context.launch_configurations.get("global_params", []))
        context.launch_configurations["global_params"] = [*given, self.__file.evaluate(context)]


class SetRemap(Action):
    """A remapping given to every node after it in its scope."""

    def __init__(self, src, dst, **kwargs):
        super().__init__(**kwargs)
        self.__src = normalize_to_list_of_substitutions(src)
        self.__dst = normalize_to_list_of_substitutions(dst)

    def execute(self, context):
        given = list(context.launch_configurations.get("ros_remaps", []))
        remap = (perform_substitutions(context, self.__src), perform_substitutions(context, self.__dst))
        context.launch_configurations["ros_remaps"] = [*given, remap]


_COMPOSED = "composable nodes are not simulated: mailsim runs each node in a process of its own (a Node)"
ComposableNodeContainer = unsimulated(Action, "launch_ros.actions.ComposableNodeContainer", _COMPOSED)
LoadComposableNodes = unsimulated(Action, "launch_ros.actions.LoadComposableNodes", _COMPOSED)
LifecycleNode = unsimulated(Action, "launch_ros.actions.LifecycleNode", "lifecycle nodes are not simulated; use a Node")
LifecycleTransition = unsimulated(
    Action, "launch_ros.actions.LifecycleTransition", "lifecycle nodes are not simulated; use a Node"
)
ROSTimer = RosTimer = unsimulated(
    Action, "launch_ros.actions.ROSTimer", "mailsim starts every node as the launch begins"
)
SetROSLogDir = unsimulated(Action, "launch_ros.actions.SetROSLogDir", "ros2 launch's log folder is not simulated")

__all__ = [
    "ComposableNodeContainer",
    "LifecycleNode",
    "LifecycleTransition",
    "LoadComposableNodes",
    "Node",
    "PushROSNamespace",
    "PushRosNamespace",
    "ROSTimer",
    "RosTimer",
    "SetParameter",
    "SetParametersFromFile",
    "SetROSLogDir",
    "SetRemap",
    "SetUseSimTime",
]
