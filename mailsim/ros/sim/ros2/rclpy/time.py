"""rclpy.time: a point in time on one kind of clock."""

from __future__ import annotations

from .clock_type import ClockType
from .constants import S_TO_NS
from .duration import Duration


class Time:
    """A point in time: nanoseconds since the clock's epoch, and the kind of clock."""

    __slots__ = ("_clock_type", "_ns")

    def __init__(self, *, seconds=0, nanoseconds=0, clock_type=ClockType.SYSTEM_TIME):
        if not isinstance(clock_type, ClockType):
            raise TypeError("Clock type must be a ClockType enum")
        if seconds < 0:
            raise ValueError("Seconds value must not be negative")
        if nanoseconds < 0:
            raise ValueError("Nanoseconds value must not be negative")
        total = int(seconds * S_TO_NS) + int(nanoseconds)
        if total >= 2**63:
            raise OverflowError("Total nanoseconds value is too large to store in C time point.")
        self._ns, self._clock_type = total, clock_type

    @property
    def nanoseconds(self):
        return self._ns

    def seconds_nanoseconds(self):
        return (self._ns // S_TO_NS, self._ns % S_TO_NS)

    @property
    def clock_type(self):
        return self._clock_type

    def __repr__(self):
        return f"Time(nanoseconds={self._ns}, clock_type={self._clock_type.name})"

    def __add__(self, other):
        if isinstance(other, Duration):
            try:
                return Time(nanoseconds=self._ns + other.nanoseconds, clock_type=self._clock_type)
            except OverflowError as e:
                raise OverflowError("Addition leads to overflow in C storage.") from e
        return NotImplemented

    def __radd__(self, other):
        return self.__add__(other)

    def __sub__(self, other):
        if isinstance(other, Time):
            if self._clock_type != other._clock_type:
                raise TypeError("Can't subtract times with different clock types")
            return Duration(nanoseconds=self._ns - other._ns)
        if isinstance(other, Duration):
            try:
                return Time(nanoseconds=self._ns - other.nanoseconds, clock_type=self._clock_type)
            except ValueError as e:
                raise ValueError("Subtraction leads to negative time.") from e
        return NotImplemented

    def _same(self, other):
        if self._clock_type != other._clock_type:
            raise TypeError("Can't compare times with different clock types")

    def __eq__(self, other):
        if isinstance(other, Time):
            self._same(other)
            return self._ns == other._ns
        return NotImplemented

    def __ne__(self, other):
        if isinstance(other, Time):
            return not self.__eq__(other)
        return NotImplemented

    def __lt__(self, other):
        if isinstance(other, Time):
            self._same(other)
            return self._ns < other._ns
        return NotImplemented

    def __le__(self, other):
        if isinstance(other, Time):
            self._same(other)
            return self._ns <= other._ns
        return NotImplemented

    def __gt__(self, other):
        if isinstance(other, Time):
            self._same(other)
            return self._ns > other._ns
        return NotImplemented

    def __ge__(self, other):
        if isinstance(other, Time):
            self._same(other)
            return self._ns >= other._ns
        return NotImplemented

    __hash__ = None

    def to_msg(self):
        import builtin_interfaces.msg

        seconds, nanoseconds = self.seconds_nanoseconds()
        return builtin_interfaces.msg.Time(sec=seconds, nanosec=nanoseconds)

    @classmethod
    def from_msg(cls, msg, clock_type=ClockType.ROS_TIME):
        import builtin_interfaces.msg

        if not isinstance(msg, builtin_interfaces.msg.Time):
            raise TypeError("Must pass a builtin_interfaces.msg.Time object")
        return cls(seconds=msg.sec, nanoseconds=msg.nanosec, clock_type=clock_type)
