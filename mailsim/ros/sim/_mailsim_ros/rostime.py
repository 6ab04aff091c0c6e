"""``Time`` and ``Duration`` as genpy has them: seconds and nanoseconds, with their arithmetic."""

from __future__ import annotations

import functools


def _split(ns):
    secs, nsecs = divmod(int(ns), 1_000_000_000)
    return secs, nsecs


@functools.total_ordering
class _TVal:
    __slots__ = ("_ns",)

    def __init__(self, secs=0, nsecs=0):
        if isinstance(secs, float):
            if nsecs != 0:
                raise ValueError("if secs is a float, nsecs cannot be set")
            self._ns = round(secs * 1e9)
        else:
            self._ns = int(secs) * 1_000_000_000 + int(nsecs)

    @classmethod
    def from_sec(cls, float_secs):
        return cls(0, round(float(float_secs) * 1e9))

    @classmethod
    def from_seconds(cls, float_secs):
        return cls.from_sec(float_secs)

    @property
    def secs(self):
        return _split(self._ns)[0]

    @property
    def nsecs(self):
        return _split(self._ns)[1]

    def to_sec(self):
        return self._ns / 1e9

    def to_nsec(self):
        return self._ns

    def is_zero(self):
        return self._ns == 0

    def __eq__(self, other):
        return isinstance(other, _TVal) and self._kind() == other._kind() and self._ns == other._ns

    def __lt__(self, other):
        if not isinstance(other, _TVal) or self._kind() != other._kind():
            return NotImplemented
        return self._ns < other._ns

    def __hash__(self):
        return hash((self._kind(), self._ns))

    def __bool__(self):
        return self._ns != 0

    def __repr__(self):
        return f"{type(self).__module__.split('.')[0]}.{type(self).__name__}[{self._ns}]"

    def __str__(self):
        return str(self._ns)


class Time(_TVal):
    """A point in ROS time."""

    __slots__ = ()

    def __init__(self, secs=0, nsecs=0):
        super().__init__(secs, nsecs)
        if self._ns < 0:
            raise TypeError("time values must be positive")

    to_time = _TVal.to_sec
    """genpy's other name for :meth:`to_sec` on a Time"""

    def _kind(self):
        return "time"

    def __add__(self, other):
        if isinstance(other, Duration):
            return type(self)(0, self._ns + other._ns)
        return NotImplemented

    __radd__ = __add__

    def __sub__(self, other):
        if isinstance(other, Time):
            return Duration(0, self._ns - other._ns)
        if isinstance(other, Duration):
            return type(self)(0, self._ns - other._ns)
        return NotImplemented


class Duration(_TVal):
    """A span of ROS time; may be negative."""

    __slots__ = ()

    def _kind(self):
        return "duration"

    def __add__(self, other):
        if isinstance(other, Time):
            return other + self
        if isinstance(other, Duration):
            return type(self)(0, self._ns + other._ns)
        return NotImplemented

    __radd__ = __add__

    def __sub__(self, other):
        if isinstance(other, Duration):
            return type(self)(0, self._ns - other._ns)
        return NotImplemented

    def __neg__(self):
        return type(self)(0, -self._ns)

    def __abs__(self):
        return type(self)(0, abs(self._ns))

    def __mul__(self, k):
        if isinstance(k, (int, float)):
            return type(self)(0, round(self._ns * k))
        return NotImplemented

    __rmul__ = __mul__

    def __truediv__(self, k):
        if isinstance(k, Duration):
            return self._ns / k._ns
        if isinstance(k, (int, float)):
            return type(self)(0, round(self._ns / k))
        return NotImplemented

    def __floordiv__(self, k):
        if isinstance(k, Duration):
            return self._ns // k._ns
        return type(self)(0, int(self._ns // k))
