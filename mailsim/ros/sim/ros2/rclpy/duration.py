"""rclpy.duration: a span of time with nanosecond precision (comparable, without arithmetic, as in Jazzy)."""

from __future__ import annotations

from .constants import S_TO_NS


class Duration:
    """A period between two time points, with nanosecond precision."""

    __slots__ = ("_ns",)

    def __init__(self, *, seconds=0, nanoseconds=0):
        total = int(seconds * S_TO_NS) + int(nanoseconds)
        if total >= 2**63 or total < -(2**63):
            raise OverflowError("Total nanoseconds value is too large to store in C duration.")
        self._ns = total

    @property
    def nanoseconds(self):
        return self._ns

    def __repr__(self):
        return f"Duration(nanoseconds={self._ns})"

    def __str__(self):
        if self._ns == _INFINITE:
            return "Infinite"
        return f"{self._ns} nanoseconds"

    def __eq__(self, other):
        return self._ns == other._ns if isinstance(other, Duration) else NotImplemented

    def __ne__(self, other):
        return self._ns != other._ns if isinstance(other, Duration) else NotImplemented

    def __lt__(self, other):
        return self._ns < other._ns if isinstance(other, Duration) else NotImplemented

    def __le__(self, other):
        return self._ns <= other._ns if isinstance(other, Duration) else NotImplemented

    def __gt__(self, other):
        return self._ns > other._ns if isinstance(other, Duration) else NotImplemented

    def __ge__(self, other):
        return self._ns >= other._ns if isinstance(other, Duration) else NotImplemented

    __hash__ = None

    def to_msg(self):
        import builtin_interfaces.msg

        seconds, nanoseconds = divmod(self._ns, S_TO_NS)
        return builtin_interfaces.msg.Duration(sec=seconds, nanosec=nanoseconds)

    @classmethod
    def from_msg(cls, msg):
        import builtin_interfaces.msg

        if not isinstance(msg, builtin_interfaces.msg.Duration):
            raise TypeError("Must pass a builtin_interfaces.msg.Duration object")
        return cls(seconds=msg.sec, nanoseconds=msg.nanosec)

    def get_c_duration(self):
        return self


_INFINITE = 9223372036854775807
Infinite = Duration(nanoseconds=_INFINITE)
"""An infinite amount of time."""
