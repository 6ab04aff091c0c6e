"""rclpy.clock: the node's clocks, on simulated time.

Every clock reads the simulation: the system clock is the robot's wall clock (``_mailsim_ros.world.CLOCK``),
the steady clock simulated time since the node started, and a ROS clock the system clock, or, once the node
uses sim time (``use_sim_time``), the simulated Gazebo's clock (what ``/clock`` carries). Time never jumps.
"""

from __future__ import annotations

from enum import IntEnum

from _mailsim_ros.sched import EPS, SCHED
from _mailsim_ros.world import CLOCK

from ._handle import OwnHandle
from .clock_type import ClockType
from .duration import Duration
from .time import Time


class ClockChange(IntEnum):
    ROS_TIME_NO_CHANGE = 1
    ROS_TIME_ACTIVATED = 2
    ROS_TIME_DEACTIVATED = 3
    SYSTEM_TIME_NO_CHANGE = 4


class JumpThreshold:
    def __init__(self, *, min_forward, min_backward, on_clock_change=True):
        self.min_forward, self.min_backward, self.on_clock_change = min_forward, min_backward, on_clock_change


class TimeJump:
    def __init__(self, clock_change, delta):
        self.clock_change, self.delta = clock_change, delta


class JumpHandle:
    """A jump callback's registration; the simulated clocks never jump, so it is never called."""

    def __init__(self, *, clock, threshold, pre_callback, post_callback):
        self._clock = clock

    def unregister(self):
        self._clock = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.unregister()


def offset_ns(clock_type, sim_time=False):
    """What a clock of ``clock_type`` reads at the node's start, nanoseconds (its offset from simulated time)."""
    if clock_type == ClockType.STEADY_TIME:
        return 0
    if clock_type == ClockType.ROS_TIME and sim_time:
        return round(CLOCK.gazebo0 * 1e9)
    return round(CLOCK.wall0 * 1e9)


class Clock(OwnHandle):
    """A clock of one type (``SYSTEM_TIME`` unless told otherwise)."""

    def __new__(cls, *, clock_type=ClockType.SYSTEM_TIME):
        if not isinstance(clock_type, ClockType):
            raise TypeError("Clock type must be a ClockType enum")
        if clock_type is ClockType.ROS_TIME and cls is not ROSClock:
            return ROSClock()
        self = super().__new__(cls)
        self._clock_type = clock_type
        return self

    @property
    def clock_type(self):
        return self._clock_type

    def __repr__(self):
        return f"Clock(clock_type={self.clock_type.name})"

    def _offset(self):
        return offset_ns(self._clock_type)

    def now(self):
        SCHED.poll()
        return Time(nanoseconds=self._offset() + round(SCHED.now * 1e9), clock_type=self._clock_type)

    def to_sched(self, time_point):
        """Simulated time (since the node started) at which this clock reads ``time_point``, seconds."""
        return (time_point.nanoseconds - self._offset()) / 1e9

    def create_jump_callback(self, threshold, *, pre_callback=None, post_callback=None):
        return JumpHandle(clock=self, threshold=threshold, pre_callback=pre_callback, post_callback=post_callback)

    def sleep_until(self, until, context=None):
        """Sleep until this clock reads ``until``; False if the context was shut down first."""
        from .exceptions import NotInitializedException
        from .utilities import get_default_context

        context = get_default_context() if context is None else context
        if not context.ok():
            raise NotInitializedException()
        if until.clock_type != self._clock_type:
            raise ValueError("until's clock type does not match this clock's type")
        deadline = self.to_sched(until)
        while context.ok() and SCHED.now < deadline - EPS:
            SCHED.wait(deadline, register=context._waiters.register)
        return context.ok() and self.now() >= until

    def sleep_for(self, rel_time, context=None):
        return self.sleep_until(self.now() + rel_time, context)


class ROSClock(Clock):
    """A ROS clock: the system clock, or the simulated Gazebo's once ROS time is active (``use_sim_time``)."""

    def __new__(cls):
        self = super().__new__(cls, clock_type=ClockType.ROS_TIME)
        self._ros_time_is_active = False
        self._override = None
        return self

    @property
    def ros_time_is_active(self):
        return self._ros_time_is_active

    def _set_ros_time_is_active(self, enabled):
        self._ros_time_is_active = bool(enabled)

    def set_ros_time_override(self, time):
        if not isinstance(time, Time):
            raise TypeError("Time must be specified as rclpy.time.Time")
        self._override = time

    def _offset(self):
        return offset_ns(ClockType.ROS_TIME, self._ros_time_is_active)


__all__ = ["Clock", "ClockChange", "ClockType", "Duration", "JumpHandle", "JumpThreshold", "ROSClock", "TimeJump"]
