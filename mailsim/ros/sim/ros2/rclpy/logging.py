"""rclpy.logging: loggers printing as rcutils does, ``[INFO] [1600000012.640000000] [node]: text``.

The stamp is the system clock (the robot's wall clock). ``once``, ``skip_first`` and
``throttle_duration_sec`` filter per call site, as rclpy's do; levels are per logger name, inherited along
its dots, ``INFO`` unless set (``set_level``, ``--ros-args --log-level``).
"""

from __future__ import annotations

import sys
from enum import IntEnum

from _mailsim_ros.graph import GRAPH
from _mailsim_ros.sched import SCHED
from _mailsim_ros.world import CLOCK


class LoggingSeverity(IntEnum):
    UNSET = 0
    DEBUG = 10
    INFO = 20
    WARN = 30
    ERROR = 40
    FATAL = 50


_LEVELS = {}
"""logger name -> level set for it"""
_DEFAULT = [LoggingSeverity.INFO]
_NODES = {}
"""logger name -> the number of the node it belongs to (for mailsim to name the node)"""

_FILTERS = {"throttle": ("throttle_duration_sec", "throttle_time_source_type"), "skip_first": ("skip_first",),
            "once": ("once",)}  # fmt: skip
_PARAMS = [p for params in _FILTERS.values() for p in params]


def _effective(name):
    while True:
        level = _LEVELS.get(name)
        if level is not None and level != LoggingSeverity.UNSET:
            return level
        if not name:
            return _DEFAULT[0]
        name = name.rpartition(".")[0]


def _stamp():
    ns = round(CLOCK.wall0 * 1e9) + round(SCHED.now * 1e9)
    return f"{ns // 1_000_000_000}.{ns % 1_000_000_000:09d}"


class RcutilsLogger:
    """A named logger."""

    def __init__(self, name=""):
        self.name = name
        self.contexts = {}

    def get_child(self, name):
        if not name:
            raise ValueError("Child logger name must not be empty.")
        return RcutilsLogger(self.name + "." + name if self.name else name)

    def set_level(self, level):
        _LEVELS[self.name] = LoggingSeverity(level)

    def get_effective_level(self):
        return LoggingSeverity(_effective(self.name))

    def is_enabled_for(self, severity):
        return LoggingSeverity(severity) >= _effective(self.name)

    def log(self, message, severity, **kwargs):
        """Log ``message`` at ``severity``; False if the level or a filter left it out."""
        if not self.is_enabled_for(severity):
            return False
        severity = LoggingSeverity(severity)
        name = kwargs.pop("name", self.name)
        for key in kwargs:
            if key not in _PARAMS:
                raise TypeError(f'parameter "{key}" is not one of the recognized logging options "{_PARAMS}"')
        filters = [f for f, params in _FILTERS.items() if any(kwargs.get(p) for p in params)]
        frame = sys._getframe(1)
        while frame is not None and frame.f_code.co_filename == __file__:
            frame = frame.f_back
        site = (frame.f_code.co_filename, frame.f_lineno, frame.f_lasti) if frame is not None else None
        context = self.contexts.get(site)
        if context is None:
            context = self.contexts[site] = {"severity": severity, "name": name, "filters": filters,
                                             "logged": False, "skipped": False, "last": None}  # fmt: skip
        elif severity != context["severity"]:
            raise ValueError("Logger severity cannot be changed between calls.")
        elif filters != context["filters"]:
            raise ValueError("Requested logging filters cannot be changed between calls.")
        if "throttle" in filters:
            now = round(SCHED.now * 1e9)
            last = context["last"]
            if last is not None and now < last + kwargs["throttle_duration_sec"] * 1e9:
                return False
            context["last"] = now
        if "skip_first" in filters and not context["skipped"]:
            context["skipped"] = True
            return False
        if "once" in filters:
            if context["logged"]:
                return False
            context["logged"] = True
        GRAPH.log(_NODES.get(name, -1), severity.name, f"[{severity.name}] [{_stamp()}] [{name}]: {message}")
        return True

    def debug(self, message, **kwargs):
        return self.log(message, LoggingSeverity.DEBUG, **kwargs)

    def info(self, message, **kwargs):
        return self.log(message, LoggingSeverity.INFO, **kwargs)

    def warning(self, message, **kwargs):
        return self.log(message, LoggingSeverity.WARN, **kwargs)

    warn = warning

    def error(self, message, **kwargs):
        return self.log(message, LoggingSeverity.ERROR, **kwargs)

    def fatal(self, message, **kwargs):
        return self.log(message, LoggingSeverity.FATAL, **kwargs)


def get_logger(name):
    if not name:
        raise ValueError("Logger name must not be empty.")
    return RcutilsLogger(name)


def initialize():
    pass


def shutdown():
    pass


def clear_config():
    _LEVELS.clear()
    _DEFAULT[0] = LoggingSeverity.INFO


def set_logger_level(name, level, detailed_error=False):
    _LEVELS[name] = LoggingSeverity(level)


def get_logger_effective_level(name):
    return LoggingSeverity(_effective(name))


def get_logger_level(name):
    return _LEVELS.get(name, LoggingSeverity.UNSET)


def get_logging_severity_from_string(log_severity):
    return LoggingSeverity[log_severity.upper()]


def get_logging_directory():
    return "~/.ros/log"


def _notice(kind, node, topic, *detail):
    """mailsim's notice of a publisher no subscription takes, logged as rclpy's default event callbacks do."""
    name = next((n for n, number in _NODES.items() if number == node), None)
    if name is None:
        return
    logger = RcutilsLogger(name)
    if kind == "incompatible_type":
        logger.warning(f"Incompatible type on topic '{topic}', no messages will be sent to it.")
    elif kind == "incompatible_qos":
        logger.warning(
            f"New subscription discovered on topic '{topic}', requesting incompatible QoS. "
            f"No messages will be sent to it. Last incompatible policy: {detail[0]}"
        )


GRAPH.listeners.append(_notice)
