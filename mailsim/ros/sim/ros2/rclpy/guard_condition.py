"""rclpy.guard_condition: a flag that wakes an executor."""

from __future__ import annotations

from _mailsim_ros.sched import Waiters

from ._handle import OwnHandle


class GuardCondition(OwnHandle):
    def __init__(self, callback, callback_group, context=None):
        self.callback, self.callback_group = callback, callback_group
        self._executor_event = False
        self._executor_triggered = False
        self._triggered = False
        self._waiters = Waiters()

    def trigger(self):
        self._triggered = True
        self._waiters.notify("guard")

    def destroy(self):
        pass
