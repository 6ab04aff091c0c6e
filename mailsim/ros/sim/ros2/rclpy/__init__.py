"""rclpy, simulated by mailsim: ROS 2 Jazzy's Python client library, on simulated time.

``init`` / ``shutdown`` / ``try_shutdown`` / ``ok`` over a context, nodes (:mod:`rclpy.node`) with
publishers, subscriptions, timers, rates, parameters and loggers, executors that run their callbacks
(:mod:`rclpy.executors`), and rclpy's SIGINT handler (:mod:`rclpy.signals`). Services, clients and actions
are not simulated: a node that reaches for one stops with one line saying so.
"""

from __future__ import annotations

from .context import Context
from .parameter import Parameter
from .signals import SignalHandlerOptions, install_signal_handlers, uninstall_signal_handlers
from .task import Future
from .utilities import get_default_context, get_rmw_implementation_identifier, ok, try_shutdown
from .utilities import shutdown as _shutdown

__all__ = [
    "Context",
    "Future",
    "Parameter",
    "SignalHandlerOptions",
    "create_node",
    "get_default_context",
    "get_global_executor",
    "get_rmw_implementation_identifier",
    "init",
    "ok",
    "shutdown",
    "spin",
    "spin_once",
    "spin_until_future_complete",
    "try_shutdown",
]


def init(*, args=None, context=None, domain_id=None, signal_handler_options=None):
    """Initialise ROS communications for ``context`` (the default one) and install rclpy's signal handlers:
    by default SIGINT and SIGTERM for the default context, none for another."""
    context = get_default_context() if context is None else context
    if signal_handler_options is None:
        default = context is get_default_context()
        signal_handler_options = SignalHandlerOptions.ALL if default else SignalHandlerOptions.NO
    context.init(args, domain_id=domain_id)
    install_signal_handlers(signal_handler_options)


_executor = [None]


def get_global_executor():
    if _executor[0] is None:
        from .executors import SingleThreadedExecutor

        _executor[0] = SingleThreadedExecutor()
        context = get_default_context()

        def reset_executor():
            _executor[0].shutdown()
            _executor[0] = None

        context.on_shutdown(reset_executor)
    return _executor[0]


def shutdown(*, context=None, uninstall_handlers=None):
    """Shut ``context`` (the default one) down, and the global executor with it."""
    _shutdown(context=context)
    if uninstall_handlers or (uninstall_handlers is None and (context is None or context is get_default_context())):
        uninstall_signal_handlers()


def create_node(node_name, *, context=None, cli_args=None, namespace=None, use_global_arguments=True,
                enable_rosout=True, start_parameter_services=True, parameter_overrides=None,
                allow_undeclared_parameters=False, automatically_declare_parameters_from_overrides=False,
                enable_logger_service=False):  # fmt: skip
    from .node import Node

    return Node(
        node_name, context=context, cli_args=cli_args, namespace=namespace,
        use_global_arguments=use_global_arguments, enable_rosout=enable_rosout,
        start_parameter_services=start_parameter_services, parameter_overrides=parameter_overrides,
        allow_undeclared_parameters=allow_undeclared_parameters,
        automatically_declare_parameters_from_overrides=automatically_declare_parameters_from_overrides,
        enable_logger_service=enable_logger_service,
    )  # fmt: skip


def spin_once(node, *, executor=None, timeout_sec=None):
    """Run one ready callback of ``node``, waiting at most ``timeout_sec`` (None: as long as it takes)."""
    executor = get_global_executor() if executor is None else executor
    try:
        executor.add_node(node)
        executor.spin_once(timeout_sec=timeout_sec)
    finally:
        executor.remove_node(node)


def spin(node, executor=None):
    """Run ``node``'s callbacks until the context shuts down."""
    executor = get_global_executor() if executor is None else executor
    try:
        executor.add_node(node)
        while executor.context.ok():
            executor.spin_once()
    finally:
        executor.remove_node(node)


def spin_until_future_complete(node, future, executor=None, timeout_sec=None):
    executor = get_global_executor() if executor is None else executor
    node_added = False
    try:
        node_added = executor.add_node(node)
        executor.spin_until_future_complete(future, timeout_sec)
    finally:
        if node_added:
            executor.remove_node(node)


def __getattr__(name):
    if name.startswith("__"):
        raise AttributeError(name)
    import importlib.util

    if importlib.util.find_spec(f"{__name__}.{name}") is not None:  # a module of rclpy's: rclpy.node
        return importlib.import_module(f"{__name__}.{name}")
    from _mailsim_ros.unsupported import missing

    missing("rclpy", name, globals())
    return None
