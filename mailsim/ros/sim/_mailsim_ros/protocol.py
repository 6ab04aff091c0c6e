"""What mailsim and a node's process say to each other, on both sides of the pipe.

mailsim starts each node's process (``python -m _mailsim_ros``) and talks to it over two pipes, one value a
frame (:class:`Channel`, used by both ends). mailsim sends a command (:class:`Op`); the process lets
its node's threads run until every one of them waits, then answers with one reply (:class:`Reply`): its
clock, its next wake-up, what its nodes did meanwhile, and how it is (:class:`State`).

What the nodes did travels as records, each a list on the wire whose first item names its kind
(:data:`KINDS`) and whose second is the simulated time it happened; each kind is a named tuple here,
:func:`record` makes the wire form and :func:`records` reads it back. Messages inside records are
JSON-ready dicts tagged with their type (``_t``), made by each client library's message classes.

This module is plain Python 3.8 with the standard library only: the node's process imports it from the
node's ``sys.path`` (as ``_mailsim_ros.protocol``) under whatever interpreter runs the node, and mailsim
imports it from its own package (``mailsim.ros.sim._mailsim_ros.protocol``).
"""

from __future__ import annotations

import enum
import json
import marshal
import os
import select
import time
from typing import Any, NamedTuple

__all__ = [
    "KINDS",
    "Advertise",
    "Channel",
    "Failure",
    "Init",
    "Log",
    "Note",
    "Op",
    "Print",
    "Publish",
    "Raised",
    "Reply",
    "State",
    "Subscribe",
    "Unsubscribe",
    "as_json",
    "record",
    "records",
]


class State(str, enum.Enum):
    """How a node's process is, as its reply says."""

    RUNNING = "running"
    EXITED = "exited"
    """the node's main returned or called ``sys.exit``; the process answers on, doing nothing"""
    CRASHED = "crashed"
    """the node raised: its traceback is the failure's text"""
    UNSUPPORTED = "unsupported"
    """the node used what mailsim does not simulate, or gave input it cannot run: bad input"""
    BUSY = "busy"
    """a thread of the node held the clock for the wall-clock guard"""

    @property
    def stopped(self) -> bool:
        """Whether the node failed by itself: it raised, or it was stopped for holding the clock."""
        return self in (State.CRASHED, State.BUSY)


class Op(str, enum.Enum):
    """mailsim's commands, each answered by one :class:`Reply`."""

    START = "start"
    """the node's start: ``args``, ``guard``, ``poll_step``, ``seed``, ``clock``, ``targets`` (answered once it
    first waits)"""
    ADVANCE = "advance"
    """``now`` is the time; ``msgs`` arrive; ``notices`` (``[kind, node, topic, ...]``) are told to the client
    library; the node may run until ``until``"""
    INPUT = "input"
    """keys were typed at the node's terminal"""
    SIGNAL = "signal"
    """SIGINT, as a terminal delivers it; the node may run until ``until``"""
    REPLACED = "replaced"
    """another process's node took the name of this process's node ``node``: its client library does what its
    ROS does (rospy's master shuts the older node down)"""
    QUIT = "quit"
    """the process ends at once, unanswered"""


class Failure(NamedTuple):
    """Why a process is no longer running."""

    text: str
    where: str | None = None
    """``file:line`` in the node's own code, where the failure happened, if known"""


class Init(NamedTuple):
    """A node of the process took its name."""

    t: float
    node: int
    """the node's number in its process, from 0"""
    name: str
    """fully qualified, ``/namespace/name``"""


class Advertise(NamedTuple):
    """A node will publish ``topic`` as ``type``."""

    t: float
    node: int
    topic: str
    type: str
    latch: bool
    """late subscribers get the last message (ROS 1's latch, ROS 2's transient-local durability)"""
    where: str | None
    reliable: bool = True


class Subscribe(NamedTuple):
    """A node subscribed to ``topic`` as ``type``."""

    t: float
    node: int
    topic: str
    type: str
    where: str | None
    reliable: bool = False
    """it accepts only reliable publishers (ROS 2's reliable subscriptions); ROS 1 takes every publisher"""


class Unsubscribe(NamedTuple):
    """A node's subscription to ``topic`` as ``type`` ended."""

    t: float
    node: int
    topic: str
    type: str


class Publish(NamedTuple):
    """A node published ``msg`` on ``topic``."""

    t: float
    node: int
    topic: str
    type: str
    msg: dict[str, Any]
    where: str | None = None
    """``file:line`` of the publish call, sent only where mailsim may need to name it"""


class Log(NamedTuple):
    """A node logged ``line`` (as its client library prints it) at ``level``."""

    t: float
    node: int
    level: str
    line: str


class Raised(NamedTuple):
    """A callback of a node raised (and the client library logged it, as its own does)."""

    t: float
    node: int
    callback: str
    """its name: ``MailRobot.colour_callback``, ``<lambda>``"""
    error: str
    """the exception's type and the first line of its message"""
    where: str | None
    """``file:line`` in the node's own code where it raised, if known"""
    hint: str | None = None
    """one line on what the error is, when mailsim knows more than the traceback says (numpy's removed behaviours)"""


class Note(NamedTuple):
    """mailsim should say ``text`` of the process's node (a warning in mailsim's own words)."""

    t: float
    text: str


class Print(NamedTuple):
    """The process wrote a line of text on ``stream`` (``stdout`` or ``stderr``)."""

    t: float
    stream: str
    text: str


KINDS = {
    "init": Init,
    "adv": Advertise,
    "sub": Subscribe,
    "unsub": Unsubscribe,
    "pub": Publish,
    "log": Log,
    "print": Print,
    "raised": Raised,
    "note": Note,
}
"""Each record's kind as the wire names it."""

_KIND_OF = {cls: kind for kind, cls in KINDS.items()}


def record(item: tuple[Any, ...]) -> list[Any]:
    """The wire form of a record: ``[kind, t, ...]``.

    >>> record(Log(1.5, 0, "INFO", "hello"))
    ['log', 1.5, 0, 'INFO', 'hello']
    >>> records([record(Log(1.5, 0, "INFO", "hello"))])
    [Log(t=1.5, node=0, level='INFO', line='hello')]
    """
    return [_KIND_OF[type(item)], *item]


def records(wire: list[list[Any]]) -> list[Any]:
    """The records of a reply's wire form."""
    return [KINDS[item[0]](*item[1:]) for item in wire]


class Reply(NamedTuple):
    """What a node's process answered."""

    t: float
    """its clock, simulated seconds"""
    next: float | None
    """the earliest simulated time a thread of it waits for, or None"""
    out: list[Any]
    """what its nodes did, in time order: :data:`KINDS` records"""
    state: State = State.RUNNING
    failure: Failure | None = None
    code: int | None = None
    """the node's exit status, once it exited"""

    def wire(self) -> dict[str, Any]:
        """The reply as the process sends it (``out`` already in wire form)."""
        failure = None if self.failure is None else list(self.failure)
        return {"t": self.t, "next": self.next, "out": self.out, "state": self.state.value,
                "failure": failure, "code": self.code}  # fmt: skip

    @classmethod
    def read(cls, data: dict[str, Any]) -> Reply:
        failure = data["failure"]
        return cls(
            data["t"],
            data["next"],
            records(data["out"]),
            _STATES[data["state"]],
            None if failure is None else Failure(*failure),
            data["code"],
        )


_STATES = {state.value: state for state in State}
"""Each state by its wire form: what ``State(value)`` gives, without the enum's call."""

_monotonic = time.monotonic
_select = select.select
"""The real ones: in a node's process, ``time`` and ``select`` are made to follow simulated time."""

_encode = json.JSONEncoder(separators=(",", ":"), check_circular=False).encode
"""``json.dumps(obj, separators=(",", ":"))`` without making an encoder at every call."""
_decode = json.JSONDecoder().raw_decode
"""``json.loads`` of a text known to be one JSON value, without guessing its encoding."""


def as_json(value: Any) -> Any:
    """``value`` as JSON brings it: tuples become lists, dict keys strings, a subclass of ``str``, ``int`` or
    ``float`` its plain value; TypeError for what JSON cannot take (a set, bytes). For a message field's value of
    no message type, which a frame could otherwise carry as it is."""
    return _decode(_encode(value))[0]


MARSHAL_VERSION = 2
"""marshal's format 2, which every Python 3 writes alike for the types a frame holds (dict, list, str, float, int,
bool, None) and reads (tests/test_ros_wire.py runs both ends under each interpreter it finds): floats as their 8
bytes (no decimal digits to print or parse), no references between objects (a value shared twice arrives as two,
as JSON's do)."""
_MARSHAL, _JSON = 0x6D, 0x6A
"""The first byte of a frame's payload, ``m`` or ``j``: how the rest is encoded."""


class Channel:
    """One value a frame, read from ``fd_in`` and written to ``fd_out`` (raw file descriptors).

    A frame is its payload's length (4 bytes, little-endian) and the payload: ``m`` and the value in marshal's
    format 2, or ``j`` and its JSON, for a value marshal does not take exactly (a subclass of ``str``, ``int`` or
    ``float``: a string enum, numpy's ``float64``). A value arrives as JSON would bring it: the wire forms hold
    lists, never tuples, and dicts with string keys (a message field's value of no message type is made so by
    :func:`as_json`), except that a NaN keeps its sign and payload, as ROS's 8 bytes of a float do. marshal is
    the cheaper of the two: a reply with a velocity written and read in 38k instructions to JSON's 94k.
    """

    def __init__(self, fd_in: int, fd_out: int) -> None:
        self.fd_in, self.fd_out = fd_in, fd_out
        self._pending = b""

    def write(self, obj: Any) -> bool:
        """Send ``obj``; False if the other end has gone."""
        try:
            data = b"m" + marshal.dumps(obj, MARSHAL_VERSION)
        except ValueError:  # an object marshal does not take as it is: JSON makes it plain
            data = b"j" + _encode(obj).encode()
        data = len(data).to_bytes(4, "little") + data
        try:
            while data:
                data = data[os.write(self.fd_out, data) :]
        except BrokenPipeError:
            return False
        return True

    def read(self, timeout: float | None = None) -> Any:
        """The next value; :class:`TimeoutError` if none came within ``timeout`` seconds (None: wait as long as
        it takes), :class:`EOFError` if the other end has gone."""
        deadline = None if timeout is None else _monotonic() + timeout
        pending = self._pending
        while len(pending) < 4 or len(pending) < 4 + int.from_bytes(pending[:4], "little"):
            if deadline is not None:
                left = deadline - _monotonic()
                if left <= 0 or not _select([self.fd_in], [], [], left)[0]:
                    self._pending = pending
                    raise TimeoutError
            chunk = os.read(self.fd_in, 1 << 16)
            if not chunk:
                self._pending = pending
                raise EOFError
            pending += chunk
        end = 4 + int.from_bytes(pending[:4], "little")
        payload, self._pending = pending[4:end], pending[end:]
        if payload[0] == _MARSHAL:
            return marshal.loads(payload[1:])
        return _decode(payload[1:].decode())[0]
