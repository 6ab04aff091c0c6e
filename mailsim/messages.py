"""The values that cross mailsim's seams: readings, commands, actions, decisions and events.

Everything a controller, a planner, a Gymnasium environment or a ROS bridge exchanges with the
simulation is defined here, with nothing heavier than the standard library behind it, so a light
process (a node's child, an RL worker) can import the vocabulary without numpy, pymunk or Pillow.

Closed sets are :class:`~enum.StrEnum` members whose string values are the wire format: they compare
equal to their strings and appear as those strings in JSON, CSV and logs.

>>> Direction.FORWARD.reverse, Direction.BACK.sign
(<Direction.BACK: 'back'>, -1)
>>> Decision.deliver(7), Decision.drive_on().kind == "drive_on"
(Decision(kind=<DecisionKind.DELIVER: 'deliver'>, target=7), True)
"""

# No `from __future__ import annotations` here: typing.NamedTuple compiles every annotation given as a
# string as its class is made, and these classes are made at every start.
from dataclasses import field
from enum import StrEnum
from typing import Any, NamedTuple

from mailsim.frozen import frozen

__all__ = [
    "RGB",
    "Action",
    "CameraReading",
    "Command",
    "Decision",
    "DecisionKind",
    "Delivery",
    "Direction",
    "EndReason",
    "Event",
    "EventKind",
    "Odometry",
    "OfficeSpot",
    "Outcome",
    "Pose",
]

RGB = tuple[int, int, int]
"""A colour code, each channel 0-255."""


class Pose(NamedTuple):
    """Where the wheel axle's midpoint is, and which way the robot faces."""

    x: float
    """metres"""
    y: float
    """metres"""
    theta: float
    """heading, radians, CCW from +x"""


class Command(NamedTuple):
    """A velocity command, as on the seed's ``cmd_vel`` topic."""

    v: float
    """linear speed, m/s, positive forward"""
    w: float
    """angular speed, rad/s, positive turns left"""


class CameraReading(NamedTuple):
    """One frame of the two camera topics."""

    rgb: tuple[float, float, float]
    """Mean colour of the footprint, RGB units 0-255."""
    line_idx: int
    """Column of the line's centre, 1-640 from the robot's left; 0 = no line seen."""


class Delivery(NamedTuple):
    """A controller's claim that it is delivering ``target``'s mail here and now.

    A claim recognised after the fact (a ROS node's delivery manoeuvre) gives ``at``, the moment the
    delivery was made, and may leave ``target`` to the scoring: then the mail is the nearest pending
    target's, and the office is the one whose patch the robot's footprint covers most at ``at``.
    """

    target: int | None
    """office id of the mail being delivered; None: the nearest pending target"""
    believed: int | None
    """office the controller believes it is at (None: it does not say)"""
    confidence: float | None
    """its belief in that office, 0-1 (None: it does not say)"""
    at: float | None = None
    """simulated time the delivery was made, when earlier than the claim; None: now"""
    turn: str | None = None
    """which way the robot turned to deliver (``left``/``right``), when a manoeuvre was recognised"""


class Action(NamedTuple):
    """A controller's answer to one reading; ``v`` and ``w`` make it usable as a velocity command."""

    v: float
    """linear speed, m/s"""
    w: float
    """angular speed, rad/s, positive turns left"""
    deliver: Delivery | None = None
    """a delivery made at this step, scored against the office truly under the robot"""
    done: bool = False
    """the controller has finished: the episode ends before this step's motion"""


class Direction(StrEnum):
    """Which way the robot travels along the loop: in the map's office order, or against it.

    The values are the localizer's moves (``"forward"``, ``"back"``), so a direction is also the move
    that reaching the next office by it makes.
    """

    FORWARD = "forward"
    BACK = "back"

    @property
    def sign(self) -> int:
        """+1 along the map's order, -1 against it."""
        return 1 if self is Direction.FORWARD else -1

    @property
    def reverse(self) -> "Direction":
        """The other direction: what a U-turn makes of this one."""
        return Direction.BACK if self is Direction.FORWARD else Direction.FORWARD


class DecisionKind(StrEnum):
    """What a planner can answer at an office."""

    DELIVER = "deliver"
    DRIVE_ON = "drive_on"
    TURN_AROUND = "turn_around"


class Decision(NamedTuple):
    """A planner's answer at a measured office: deliver ``target`` here, drive on, or turn around."""

    kind: DecisionKind
    target: int | None = None
    """the pending target delivered here, for :attr:`DecisionKind.DELIVER` only"""

    @classmethod
    def deliver(cls, target: int) -> "Decision":
        return cls(DecisionKind.DELIVER, target)

    @classmethod
    def drive_on(cls) -> "Decision":
        return cls(DecisionKind.DRIVE_ON)

    @classmethod
    def turn_around(cls) -> "Decision":
        return cls(DecisionKind.TURN_AROUND)


class Odometry(NamedTuple):
    """What the robot's wheels say of its motion: its pose in the frame it started in, and its velocity.

    No wheel slip is simulated, so the pose is the robot's true pose relative to its start.
    """

    x: float
    """ahead of the start, m"""
    y: float
    """to the start's left, m"""
    theta: float
    """heading from the start's, rad (-pi, pi], CCW positive"""
    v: float
    """forward speed the wheels were driven at, m/s"""
    w: float
    """turn rate the wheels were driven at, rad/s"""


class OfficeSpot(NamedTuple):
    """Where an office lies along the loop, as a planner costs a move: no ground truth, just the map."""

    s: float
    """arc length of the patch's centre from the loop's start, metres, in the map's travel direction"""
    length: float
    """the patch's length along the line, metres"""
    colour: int
    """palette index of its colour"""


class Outcome(StrEnum):
    """How an episode ended."""

    SUCCESS = "success"
    """every target delivered once, at its office, and nothing delivered wrong"""
    WRONG_DELIVERY = "wrong_delivery"
    """something was delivered at the wrong office"""
    MISSED = "missed"
    """the controller finished with mail left"""
    TIMEOUT = "timeout"
    """``sim.max_time`` ran out with mail left"""
    LEFT_MAP = "left_map"
    """the robot drove off the drawn floor"""


class EndReason(StrEnum):
    """Why an episode stopped, beside how it went (:class:`Outcome`)."""

    DONE = "done"
    """the controller said ``done``"""
    TIME_LIMIT = "time_limit"
    """``sim.max_time`` ran out (a controller that never says done always ends so)"""
    LEFT_MAP = "left_map"
    """the robot drove off the drawn floor"""


class EventKind(StrEnum):
    """What an :class:`Event` records; its fields (``Event.data``) by kind:

    - ``detected``: ``true_office`` (under the camera, or null)
    - ``measured``: ``colour``, ``rgb``, ``office``, ``confidence``, ``belief``, ``true_office``,
      ``true_colour``, ``correct``
    - ``state``: ``state``, the controller's state name
    - ``delivered``: ``target``, ``office``, ``believed``, ``confidence``, ``correct``
    - ``turned``: ``direction``, the direction of travel after a U-turn
    - ``line_lost``: ``since`` (when the camera last saw the line, s), ``distance_m`` (driven since),
      ``found_at`` (when it saw the line again, or null): recorded once the robot has driven farther
      without the line than any office patch hides it
    - ``end``: ``outcome``
    - ``log``: ``node``, ``level``, ``text``: a line a ROS node logged or printed (``level`` ``stdout`` or
      ``stderr`` for printed text), or the bridge's own remark (``node`` ``mailsim``)
    """

    DETECTED = "detected"
    MEASURED = "measured"
    STATE = "state"
    DELIVERED = "delivered"
    TURNED = "turned"
    LINE_LOST = "line_lost"
    END = "end"
    LOG = "log"


@frozen
class Event:
    """Something that happened at simulated time ``t``; ``data`` is JSON-ready.

    ``kind`` may be given as its string; it is always stored as an :class:`EventKind`.
    """

    t: float
    kind: EventKind
    data: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        kind: object = self.kind  # a str from user code is made the member it names (or refused)
        if not isinstance(kind, EventKind):
            object.__setattr__(self, "kind", EventKind(str(kind)))

    def to_json(self) -> dict[str, Any]:
        return {"t": round(self.t, 6), "kind": str(self.kind), **self.data}
