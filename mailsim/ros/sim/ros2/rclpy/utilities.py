"""rclpy.utilities: the default context and the functions over it."""

from __future__ import annotations

import sys

from .constants import S_TO_NS
from .context import Context

_default_context = [None]


def get_default_context(*, shutting_down=False):
    """The global default context."""
    if _default_context[0] is None:
        _default_context[0] = Context()
    context = _default_context[0]
    if shutting_down:
        _default_context[0] = None
    return context


def remove_ros_args(args=None):
    """``args`` (default ``sys.argv``) without the ROS arguments (``--ros-args ...``)."""
    from . import _args

    return _args.remove(sys.argv if args is None else list(args))


def ok(*, context=None):
    return (get_default_context() if context is None else context).ok()


def shutdown(*, context=None):
    (get_default_context(shutting_down=True) if context is None else context).shutdown()


def try_shutdown(*, context=None):
    if context is None:
        context = get_default_context()
        context.try_shutdown()
        if not context.ok():
            _default_context[0] = None
    else:
        context.try_shutdown()


def get_rmw_implementation_identifier():
    return "rmw_fastrtps_cpp"


def get_available_rmw_implementations():
    return {"rmw_fastrtps_cpp"}


def timeout_sec_to_nsec(timeout_sec):
    if timeout_sec is None or timeout_sec < 0:
        return -1
    return int(float(timeout_sec) * S_TO_NS)
