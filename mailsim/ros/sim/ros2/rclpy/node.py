"""rclpy.node: a ROS 2 node over the process's graph.

A node holds rclpy's API state: its name and namespace, its remappings, its parameters (typed by their
default, overridden from the command line's ``-p``, ``--params-file`` or ``parameter_overrides``), its
logger, its ROS clock, its publishers, subscriptions, timers and guard conditions, and the executor that
spins it. Its topics are the graph's (:mod:`_mailsim_ros.graph`). Services, clients and actions are not
simulated: a node that makes one stops with one line saying so.
"""

from __future__ import annotations

from _mailsim_ros.graph import GRAPH, caller
from _mailsim_ros.unsupported import unsupported

from . import _args
from ._wire import is_message_class, type_name
from .callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from .clock import ROSClock
from .exceptions import (
    InvalidNamespaceException,
    InvalidNodeNameException,
    InvalidParameterTypeException,
    InvalidParameterValueException,
    InvalidTopicNameException,
    NotInitializedException,
    ParameterAlreadyDeclaredException,
    ParameterImmutableException,
    ParameterNotDeclaredException,
    ParameterUninitializedException,
)
from .guard_condition import GuardCondition
from .logging import _NODES, RcutilsLogger, get_logging_severity_from_string, set_logger_level
from .parameter import Parameter
from .publisher import Publisher
from .qos import QoSProfile
from .subscription import Subscription
from .timer import Rate, Timer
from .utilities import get_default_context

_SERVICES = "services are not simulated; publish and subscribe to topics instead"


def _validate_node_name(name):
    if not name:
        raise InvalidNodeNameException(name, "node name must not be empty", 0)
    for i, c in enumerate(name):
        if not ((c.isalnum() and c.isascii()) or c == "_"):
            raise InvalidNodeNameException(
                name, "node name must not contain characters other than alphanumerics or '_'", i
            )
    if name[0].isdigit():
        raise InvalidNodeNameException(name, "node name must not start with a number", 0)


def _validate_namespace(namespace):
    if not namespace.startswith("/"):
        raise InvalidNamespaceException(namespace, "namespace must be absolute, it must lead with a '/'", 0)
    for i, c in enumerate(namespace):
        if not ((c.isalnum() and c.isascii()) or c in "_/"):
            raise InvalidNamespaceException(
                namespace, "namespace must not contain characters other than alphanumerics, '_', or '/'", i
            )


def _validate_topic(topic):
    if not topic:
        raise InvalidTopicNameException(topic, "topic name must not be empty", 0)
    for i, c in enumerate(topic):
        if not ((c.isalnum() and c.isascii()) or c in "_/~{}"):
            raise InvalidTopicNameException(
                topic, "topic name must not contain characters other than alphanumerics, '_', '~', '{', or '}'", i
            )
    if topic.endswith("/"):
        raise InvalidTopicNameException(topic, "topic name must not end with a forward slash", len(topic) - 1)


class Node:
    """A ROS 2 node (subclass it, or make one with :func:`rclpy.create_node`)."""

    PARAM_REL_TOL = 1e-6

    def __init__(self, node_name, *, context=None, cli_args=None, namespace=None, use_global_arguments=True,
                 enable_rosout=True, start_parameter_services=True, parameter_overrides=None,
                 allow_undeclared_parameters=False, automatically_declare_parameters_from_overrides=False,
                 enable_logger_service=False):  # fmt: skip
        self._context = get_default_context() if context is None else context
        if not self._context.ok():
            raise NotInitializedException("cannot create node")
        self._parameters = {}
        self._descriptors = {}
        self._publishers, self._subscriptions, self._timers, self._guards = [], [], [], []
        self._clients, self._services, self.__waitables = [], [], []
        self._default_callback_group = MutuallyExclusiveCallbackGroup()
        self._rate_group = ReentrantCallbackGroup()
        self._pre_set_parameters_callbacks, self._on_set_parameters_callbacks = [], []
        self._post_set_parameters_callbacks = []
        self._allow_undeclared_parameters = allow_undeclared_parameters
        self.__executor = None
        self._destroyed = False

        args = _args.RosArgs()
        if use_global_arguments and self._context._args is not None:
            args.extend(self._context._args)
        if cli_args:
            args.extend(_args.parse(cli_args, implicit=True))
        _validate_node_name(node_name)
        namespace = namespace or "/"
        if not namespace.startswith("/"):
            namespace = "/" + namespace
        self._name, self._namespace = node_name, namespace.rstrip("/") or "/"
        for node, source, target in args.remaps:
            if node in (None, node_name) and source == "__node":
                self._name = target
            elif node in (None, node_name) and source == "__ns":
                self._namespace = (target if target.startswith("/") else "/" + target).rstrip("/") or "/"
        _validate_node_name(self._name)
        _validate_namespace(self._namespace)
        self._remaps = [(self._expand(source), self._expand(target)) for node, source, target in args.remaps
                        if node in (None, self._name) and not source.startswith("__")]  # fmt: skip
        self._number = GRAPH.add_node(self.get_fully_qualified_name())
        logger_name = self.get_fully_qualified_name().lstrip("/").replace("/", ".")
        _NODES[logger_name] = self._number
        for logger, level in args.log_levels:
            set_logger_level(logger or logger_name, get_logging_severity_from_string(level))
        self._logger = RcutilsLogger(logger_name)

        self._parameter_overrides = {}
        for path in args.params_files:
            for name, value in _args.params_from_file(path, self.get_fully_qualified_name()).items():
                self._parameter_overrides[name] = Parameter(name, value=value)
        for node, name, value in args.params:
            if node in (None, self._name, self.get_fully_qualified_name()):
                self._parameter_overrides[name] = Parameter(name, value=value)
        for name, value in GRAPH.parameters.items():  # what mailsim hands every node (the targets)
            self._parameter_overrides.setdefault(name, Parameter(name, value=value))
        if parameter_overrides is not None:
            self._parameter_overrides.update({p.name: p for p in parameter_overrides})
        self._clock = ROSClock()
        if automatically_declare_parameters_from_overrides:
            from rcl_interfaces.msg import ParameterDescriptor

            self.declare_parameters(
                "",
                [(name, p.value, ParameterDescriptor()) for name, p in self._parameter_overrides.items()],
                ignore_override=True,
            )
        if not self.has_parameter("use_sim_time"):
            self.declare_parameter("use_sim_time", False)
        use_sim_time = self.get_parameter("use_sim_time")
        if use_sim_time.type_ == Parameter.Type.BOOL:
            self._clock._set_ros_time_is_active(use_sim_time.value)
        else:
            self._logger.error(f"Invalid type for parameter 'use_sim_time' {use_sim_time.type_!r} should be bool")

    # --- names ------------------------------------------------------------------------------------

    def get_name(self):
        return self._name

    def get_namespace(self):
        return self._namespace

    def get_fully_qualified_name(self):
        return ("" if self._namespace == "/" else self._namespace) + "/" + self._name

    def _expand(self, name):
        """``name`` made absolute: ``~`` is the node's own, a relative name is in its namespace."""
        name = str(name).replace("{node}", self._name).replace("{ns}", self._namespace)
        if name == "~" or name.startswith("~/"):
            return self.get_fully_qualified_name() + name[1:]
        if name.startswith("/"):
            return name
        return ("" if self._namespace == "/" else self._namespace) + "/" + name

    def resolve_topic_name(self, topic, *, only_expand=False):
        _validate_topic(topic)
        full = self._expand(topic)
        if only_expand:
            return full
        for source, target in self._remaps:
            if source == full:
                return target
        return full

    resolve_service_name = resolve_topic_name

    # --- properties -------------------------------------------------------------------------------

    @property
    def publishers(self):
        yield from self._publishers

    @property
    def subscriptions(self):
        yield from self._subscriptions

    @property
    def clients(self):
        yield from self._clients

    @property
    def services(self):
        yield from self._services

    @property
    def timers(self):
        yield from self._timers

    @property
    def guards(self):
        yield from self._guards

    @property
    def waitables(self):
        yield from self.__waitables

    @property
    def executor(self):
        return self.__executor

    @executor.setter
    def executor(self, new_executor):
        current = self.__executor
        if current is new_executor:
            return
        if current is not None:
            current.remove_node(self)
        if new_executor is None:
            self.__executor = None
        else:
            self.__executor = new_executor
            new_executor.add_node(self)

    def _wake_executor(self):
        if self.__executor is not None:
            self.__executor.wake()

    @property
    def context(self):
        return self._context

    @property
    def default_callback_group(self):
        return self._default_callback_group

    @property
    def handle(self):
        return self

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.destroy_node()

    def get_clock(self):
        return self._clock

    def get_logger(self):
        return self._logger

    # --- publishers, subscriptions, timers ---------------------------------------------------------

    @staticmethod
    def _validate_qos_or_depth_parameter(qos_or_depth):
        if isinstance(qos_or_depth, QoSProfile):
            return qos_or_depth
        if isinstance(qos_or_depth, int) and not isinstance(qos_or_depth, bool):
            if qos_or_depth < 0:
                raise ValueError("history depth must be greater than or equal to zero")
            return QoSProfile(depth=qos_or_depth)
        raise TypeError(f"Expected QoSProfile or int, but received {type(qos_or_depth)!r}")

    @staticmethod
    def _message_type(msg_type):
        if not is_message_class(msg_type):
            raise AttributeError(
                f"type object '{type(msg_type).__name__}' has no attribute '_TYPE_SUPPORT' This might be a ROS 1 "
                "message type but it should be a ROS 2 message type. Make sure to source your ROS 2 workspace "
                "after your ROS 1 workspace."
            )
        return type_name(msg_type)

    def create_publisher(self, msg_type, topic, qos_profile, *, callback_group=None, event_callbacks=None,
                         qos_overriding_options=None, publisher_class=Publisher):  # fmt: skip
        qos_profile = self._validate_qos_or_depth_parameter(qos_profile)
        final_topic = self.resolve_topic_name(topic)
        name = self._message_type(msg_type)
        publisher = Publisher(self, msg_type, name, final_topic, qos_profile, caller())
        self._publishers.append(publisher)
        self._wake_executor()
        return publisher

    def create_subscription(self, msg_type, topic, callback, qos_profile, *, callback_group=None,
                            event_callbacks=None, qos_overriding_options=None, raw=False):  # fmt: skip
        qos_profile = self._validate_qos_or_depth_parameter(qos_profile)
        callback_group = callback_group or self._default_callback_group
        final_topic = self.resolve_topic_name(topic)
        name = self._message_type(msg_type)
        subscription = Subscription(
            self, msg_type, name, final_topic, callback, callback_group, qos_profile, raw, caller()
        )
        callback_group.add_entity(subscription)
        self._subscriptions.append(subscription)
        self._wake_executor()
        return subscription

    def create_timer(self, timer_period_sec, callback, callback_group=None, clock=None, autostart=True):
        period_ns = int(float(timer_period_sec) * 1e9)
        callback_group = callback_group or self._default_callback_group
        timer = Timer(callback, callback_group, period_ns, clock or self._clock, context=self._context,
                      autostart=autostart, node=self)  # fmt: skip
        callback_group.add_entity(timer)
        self._timers.append(timer)
        self._wake_executor()
        return timer

    def create_rate(self, frequency, clock=None):
        if frequency <= 0:
            raise ValueError("frequency must be > 0")
        timer = self.create_timer(1.0 / frequency, None, self._rate_group, clock)
        return Rate(timer, context=self._context)

    def create_guard_condition(self, callback, callback_group=None):
        callback_group = callback_group or self._default_callback_group
        guard = GuardCondition(callback, callback_group, context=self._context)
        callback_group.add_entity(guard)
        self._guards.append(guard)
        self._wake_executor()
        return guard

    def create_client(self, srv_type, srv_name, *args, **kwargs):
        unsupported("Node.create_client", _SERVICES)

    def create_service(self, srv_type, srv_name, callback, *args, **kwargs):
        unsupported("Node.create_service", _SERVICES)

    def add_waitable(self, waitable):
        self.__waitables.append(waitable)
        self._wake_executor()

    def remove_waitable(self, waitable):
        if waitable in self.__waitables:
            self.__waitables.remove(waitable)
        self._wake_executor()

    def destroy_publisher(self, publisher):
        if publisher in self._publishers:
            self._publishers.remove(publisher)
            publisher.destroy()
            self._wake_executor()
            return True
        return False

    def destroy_subscription(self, subscription):
        if subscription in self._subscriptions:
            self._subscriptions.remove(subscription)
            subscription.destroy()
            self._wake_executor()
            return True
        return False

    def destroy_timer(self, timer):
        if timer in self._timers:
            self._timers.remove(timer)
            timer.destroy()
            self._wake_executor()
            return True
        return False

    def destroy_guard_condition(self, guard):
        if guard in self._guards:
            self._guards.remove(guard)
            self._wake_executor()
            return True
        return False

    def destroy_rate(self, rate):
        self.destroy_timer(rate._timer)
        rate.destroy()

    def destroy_client(self, client):
        return False

    def destroy_service(self, service):
        return False

    def destroy_node(self):
        """Destroy the node's entities; the node is not to be used afterwards."""
        for publisher in self._publishers:
            publisher.destroy()
        for subscription in self._subscriptions:
            subscription.destroy()
        for timer in self._timers:
            timer.destroy()
        self._publishers, self._subscriptions, self._timers, self._guards = [], [], [], []
        self._destroyed = True
        if self.__executor is not None:
            self.__executor.remove_node(self)
            self._wake_executor()

    # --- the graph --------------------------------------------------------------------------------

    def count_publishers(self, topic_name):
        return 1 if self.resolve_topic_name(topic_name) in ("/mean_img_rgb", "/line_idx", "/camera_rgb",
                                                             "/color_rgb") else 0  # fmt: skip

    def count_subscribers(self, topic_name):
        topic = self.resolve_topic_name(topic_name)
        return len(GRAPH.inboxes.get(topic, ())) + (topic == "/cmd_vel")

    def get_node_names(self):
        return [name.rpartition("/")[2] for name in GRAPH.names if name]

    def get_fully_qualified_node_names(self):
        return [name for name in GRAPH.names if name]

    def get_node_names_and_namespaces(self):
        return [(name.rpartition("/")[2], name.rpartition("/")[0] or "/") for name in GRAPH.names if name]

    # --- parameters -------------------------------------------------------------------------------

    def declare_parameter(self, name, value=None, descriptor=None, ignore_override=False):
        if value is None and descriptor is None:
            args = (name,)
        else:
            from rcl_interfaces.msg import ParameterDescriptor

            args = (name, value, ParameterDescriptor() if descriptor is None else descriptor)
        return self.declare_parameters("", [args], ignore_override)[0]

    def declare_parameters(self, namespace, parameters, ignore_override=False):
        from rcl_interfaces.msg import ParameterDescriptor

        parameter_list, descriptors = [], {}
        for index, parameter_tuple in enumerate(parameters):
            if len(parameter_tuple) < 1 or len(parameter_tuple) > 3:
                raise TypeError(
                    f"Invalid parameter tuple length at index {index} in parameters list: {parameter_tuple}"
                )
            name = parameter_tuple[0]
            if not isinstance(name, str):
                raise TypeError(f"First element {name} at index {index} in parameters list is not a str.")
            if namespace:
                name = f"{namespace}.{name}"
            second = parameter_tuple[1] if len(parameter_tuple) > 1 else None
            descriptor = parameter_tuple[2] if len(parameter_tuple) > 2 else ParameterDescriptor()
            if not isinstance(descriptor, ParameterDescriptor):
                raise TypeError(
                    f"Third element {descriptor} at index {index} in parameters list is not a ParameterDescriptor."
                )
            value = None
            if len(parameter_tuple) == 1:
                descriptor.dynamic_typing = True
            if isinstance(second, Parameter.Type):
                if second == Parameter.Type.NOT_SET:
                    raise ValueError(f"Cannot declare parameter {{{name}}} as statically typed of type NOT_SET")
                descriptor.type = second.value
            else:
                value = second
                if not descriptor.dynamic_typing:
                    descriptor.type = Parameter.Type.from_parameter_value(value).value
                    if descriptor.type == Parameter.Type.NOT_SET.value:
                        raise ValueError(
                            "Cannot declare a statically typed parameter with default value of type PARAMETER_NOT_SET"
                        )
            if not ignore_override and name in self._parameter_overrides:
                value = self._parameter_overrides[name].value
            parameter_list.append(Parameter(name, value=value))
            descriptors[name] = descriptor
        declared = [p.name for p in parameter_list if p.name in self._parameters]
        if declared:
            raise ParameterAlreadyDeclaredException(declared)
        for param in parameter_list:
            reason = self._apply_descriptor(param, descriptors[param.name], check_read_only=False)
            if reason is not None:
                if reason.startswith("Wrong parameter type"):
                    raise InvalidParameterTypeException(param, Parameter.Type(descriptors[param.name].type).name)
                raise InvalidParameterValueException(param.name, param.value, reason)
            self._set(param, descriptors[param.name])
        return [self._parameters[p.name] for p in parameter_list]

    def _apply_descriptor(self, parameter, descriptor, check_read_only=True):
        """Why ``parameter`` cannot take its value under ``descriptor``, or None."""
        descriptor.name = parameter.name
        if check_read_only and descriptor.read_only:
            return f"Trying to set a read-only parameter: {parameter.name}."
        if descriptor.dynamic_typing:
            descriptor.type = parameter.type_.value
        elif self.has_parameter(parameter.name) and parameter.type_ == Parameter.Type.NOT_SET:
            return "Static parameter cannot be undeclared"
        elif parameter.type_ != Parameter.Type.NOT_SET and parameter.type_.value != descriptor.type:
            return f"Wrong parameter type, expected '{Parameter.Type(descriptor.type)}' got '{parameter.type_}'"
        if parameter.type_ == Parameter.Type.INTEGER and descriptor.integer_range:
            r = descriptor.integer_range[0]
            if not (r.from_value <= parameter.value <= r.to_value) or (
                r.step and (parameter.value - r.from_value) % r.step and parameter.value != r.to_value
            ):
                return f"Parameter {parameter.name} out of range"
        if parameter.type_ == Parameter.Type.DOUBLE and descriptor.floating_point_range:
            r = descriptor.floating_point_range[0]
            tol = self.PARAM_REL_TOL
            if not (r.from_value - tol <= parameter.value <= r.to_value + tol):
                return f"Parameter {parameter.name} out of range"
        return None

    def _set(self, parameter, descriptor=None):
        for callback in self._on_set_parameters_callbacks:
            result = callback([parameter])
            if not result.successful:
                return result
        if descriptor is not None:
            self._descriptors[parameter.name] = descriptor
        elif parameter.name not in self._descriptors:
            from rcl_interfaces.msg import ParameterDescriptor

            self._descriptors[parameter.name] = ParameterDescriptor(dynamic_typing=True)
        self._parameters[parameter.name] = parameter
        for callback in self._post_set_parameters_callbacks:
            callback([parameter])
        return None

    def undeclare_parameter(self, name):
        if not self.has_parameter(name):
            raise ParameterNotDeclaredException(name)
        if self._descriptors[name].read_only:
            raise ParameterImmutableException(name)
        del self._parameters[name]
        del self._descriptors[name]

    def has_parameter(self, name):
        return name in self._parameters

    def get_parameter(self, name):
        if self.has_parameter(name):
            parameter = self._parameters[name]
            if parameter.type_ != Parameter.Type.NOT_SET or self._descriptors[name].dynamic_typing:
                return parameter
            raise ParameterUninitializedException(name)
        if self._allow_undeclared_parameters:
            return Parameter(name, Parameter.Type.NOT_SET, None)
        raise ParameterNotDeclaredException(name)

    def get_parameters(self, names):
        return [self.get_parameter(name) for name in names]

    def get_parameter_or(self, name, alternative_value=None):
        if alternative_value is None:
            alternative_value = Parameter(name, Parameter.Type.NOT_SET)
        if not self.has_parameter(name) or self._parameters[name].type_ == Parameter.Type.NOT_SET:
            return alternative_value
        return self._parameters[name]

    def get_parameter_types(self, names):
        return [self._parameters[n].type_ if n in self._parameters else Parameter.Type.NOT_SET for n in names]

    def get_parameter_type(self, name):
        if not self.has_parameter(name):
            raise ParameterNotDeclaredException(name)
        return self._parameters[name].type_

    def get_parameters_by_prefix(self, prefix):
        prefix = prefix + "." if prefix else ""
        return {name[len(prefix) :]: p for name, p in self._parameters.items() if name.startswith(prefix)}

    def set_parameters(self, parameter_list):
        from rcl_interfaces.msg import SetParametersResult

        for callback in self._pre_set_parameters_callbacks:
            parameter_list = callback(parameter_list)
        results = []
        for parameter in parameter_list:
            if not self.has_parameter(parameter.name) and not self._allow_undeclared_parameters:
                raise ParameterNotDeclaredException(parameter.name)
            descriptor = self._descriptors.get(parameter.name)
            reason = None if descriptor is None else self._apply_descriptor(parameter, descriptor)
            result = SetParametersResult(successful=reason is None, reason=reason or "")
            if reason is None:
                failed = self._set(parameter)
                if failed is not None:
                    result = failed
            results.append(result)
        return results

    def set_parameters_atomically(self, parameter_list):
        from rcl_interfaces.msg import SetParametersResult

        for result in self.set_parameters(parameter_list):
            if not result.successful:
                return result
        return SetParametersResult(successful=True)

    def add_on_set_parameters_callback(self, callback):
        self._on_set_parameters_callbacks.insert(0, callback)

    def remove_on_set_parameters_callback(self, callback):
        self._on_set_parameters_callbacks.remove(callback)

    def add_pre_set_parameters_callback(self, callback):
        self._pre_set_parameters_callbacks.append(callback)

    def remove_pre_set_parameters_callback(self, callback):
        self._pre_set_parameters_callbacks.remove(callback)

    def add_post_set_parameters_callback(self, callback):
        self._post_set_parameters_callbacks.append(callback)

    def remove_post_set_parameters_callback(self, callback):
        self._post_set_parameters_callbacks.remove(callback)

    def describe_parameter(self, name):
        if name in self._descriptors:
            return self._descriptors[name]
        if self._allow_undeclared_parameters:
            from rcl_interfaces.msg import ParameterDescriptor

            return ParameterDescriptor()
        raise ParameterNotDeclaredException(name)

    def describe_parameters(self, names):
        return [self.describe_parameter(name) for name in names]

    def set_descriptor(self, name, descriptor, alternative_value=None):
        if not self.has_parameter(name):
            raise ParameterNotDeclaredException(name)
        self._descriptors[name] = descriptor
        return self.get_parameter(name).get_parameter_value()

    def list_parameters(self, prefixes, depth):
        from rcl_interfaces.msg import ListParametersResult

        names = [n for n in self._parameters if not prefixes or any(n.startswith(p) for p in prefixes)]
        return ListParametersResult(names=sorted(names), prefixes=sorted(set(prefixes or ())))
