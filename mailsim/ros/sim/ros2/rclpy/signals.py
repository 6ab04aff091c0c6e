"""rclpy.signals: rclpy's SIGINT handler, installed as the process's handler (``rclpy.init`` installs it by default).

On SIGINT it does what rclpy's does: it shuts every context down under rclpy (without their ``on_shutdown``
callbacks), wakes every executor, and then calls the handler it replaced, Python's own, which raises
``KeyboardInterrupt`` in the main thread. ``SignalHandlerOptions.NO`` leaves Python's alone: the context
survives Ctrl-C, so that a ``finally`` can still publish.
"""

from __future__ import annotations

import signal
from enum import IntEnum

from _mailsim_ros.sched import Waiters


class SignalHandlerOptions(IntEnum):
    NO = 0
    SIGINT = 1
    SIGTERM = 2
    ALL = 3


SIGINT_WAITERS = Waiters()
"""The executors waiting now: what the signal handler wakes (rclpy's sigint guard conditions)."""

_installed = {"options": SignalHandlerOptions.NO, "sigint": None, "sigterm": None}


def _handler(original):
    def rclpy_signal_handler(signum, frame):
        from .context import shutdown_contexts

        shutdown_contexts()
        SIGINT_WAITERS.notify("signal")
        if callable(original):
            original(signum, frame)

    return rclpy_signal_handler


def install_signal_handlers(options=SignalHandlerOptions.ALL):
    """Install rclpy's handlers for the signals ``options`` names (once: later calls change nothing)."""
    options = SignalHandlerOptions(options)
    if _installed["options"] != SignalHandlerOptions.NO:
        return
    _installed["options"] = options
    if options in (SignalHandlerOptions.SIGINT, SignalHandlerOptions.ALL):
        _installed["sigint"] = signal.signal(signal.SIGINT, _handler(signal.getsignal(signal.SIGINT)))
    if options in (SignalHandlerOptions.SIGTERM, SignalHandlerOptions.ALL):
        _installed["sigterm"] = signal.signal(signal.SIGTERM, _handler(signal.getsignal(signal.SIGTERM)))


def get_current_signal_handlers_options():
    return _installed["options"]


def uninstall_signal_handlers():
    """Put back the handlers rclpy replaced."""
    if _installed["sigint"] is not None:
        signal.signal(signal.SIGINT, _installed["sigint"])
    if _installed["sigterm"] is not None:
        signal.signal(signal.SIGTERM, _installed["sigterm"])
    _installed.update(options=SignalHandlerOptions.NO, sigint=None, sigterm=None)


class SignalHandlerGuardCondition:
    """An executor's wake-up on SIGINT (here, its registration with :data:`SIGINT_WAITERS` as it waits)."""

    def __init__(self, context=None):
        self.context = context

    def destroy(self):
        pass
