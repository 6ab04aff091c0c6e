"""The controller interface: what a controller is given, what it sees and what it answers.

Each episode a controller is :meth:`~Controller.reset` with a :class:`ControllerContext` (the map's
offices, their colours and places along the loop, the delivery targets, the config, its own random
stream and a :class:`Recorder` for the events it wants in the log; while the episode is recorded, a
:data:`MessageSink` for the ROS messages it sends and receives), then asked to
:meth:`~Controller.act` on every camera reading. It answers an :class:`~mailsim.messages.Action`: the
velocity command for the next step, a delivery if it makes one now, and ``done`` when it has finished.
A controller that holds resources (a child process, a file) releases them in an optional ``close()``,
which the episode calls however it ends.

This module imports no numpy, pymunk or Pillow at run time: a light process can implement the protocol.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, Protocol

from mailsim.config import Config, Timings
from mailsim.frozen import frozen
from mailsim.messages import RGB, Action, CameraReading, Delivery, Direction, Odometry, OfficeSpot

if TYPE_CHECKING:
    import numpy as np

__all__ = ["Action", "Controller", "ControllerContext", "Delivery", "MessageSink", "Recorder", "Timings"]

MessageSink = Callable[[float, str, str, dict[str, Any]], None]
"""Where a controller that speaks ROS hands each message it sends or receives, as ``sink(t, topic, type, msg)``:
``t`` in simulated seconds, ``type`` as its client library names it (``std_msgs/Float64``,
``std_msgs/msg/Float64``), ``msg`` JSON-ready and tagged with that type (``{"_t": type, "data": 1.0}``)."""


class Recorder(Protocol):
    """Where a controller reports what happened; the episode adds the ground truth."""

    def detected(self, t: float) -> None:
        """An office has been detected."""

    def measured(self, t: float, colour: str, rgb: Sequence[float], belief: np.ndarray) -> None:
        """A colour has been measured and the belief updated to ``belief``."""

    def state(self, t: float, name: str) -> None:
        """The controller has entered state ``name`` (e.g. following, crossing, measuring, delivering)."""

    def turned(self, t: float, direction: Direction) -> None:
        """The robot has turned around on the line and now travels ``direction``."""

    def log(self, t: float, node: str, level: str, text: str, process: str | None = None) -> None:
        """``node`` logged or printed ``text`` (a ROS node's output; ``node`` ``mailsim`` for the bridge's), in the
        process named ``process`` where a launch file names its processes (``driver-2``)."""


@frozen
class ControllerContext:
    """Everything a controller may know at the start of an episode. Ground truth is not in it."""

    colour_names: tuple[str, ...]
    """palette names; a colour's index here is its class"""
    colour_codes: tuple[RGB, ...]
    """palette RGB codes, in the same order"""
    office_colours: tuple[int, ...]
    """palette index of each office's colour, in travel order (the seed's color_maps)"""
    inward: float
    """the doors' side while travelling :attr:`~Direction.FORWARD`: +1 to the robot's left, -1 to its right"""
    targets: tuple[int, ...]
    """offices to deliver to"""
    config: Config
    rng: np.random.Generator
    """the controller's own random stream"""
    recorder: Recorder
    offices: tuple[OfficeSpot, ...] = ()
    """each office's place along the loop, in map order (empty only in hand-made contexts)"""
    loop_length: float = 0.0
    """the loop's length along the line, metres"""
    odometry: Callable[[], Odometry] | None = None
    """the robot's wheel odometry now (what a ROS robot publishes on ``/odom``); None in hand-made contexts"""
    messages: MessageSink | None = None
    """where to hand the ROS messages the controller sends and receives while the episode is recorded; None when
    it is not (then there is nothing to hand them to, and nothing to pay for)"""

    def inward_for(self, direction: Direction) -> float:
        """The doors' side while travelling ``direction``: +1 left, -1 right (it flips on a U-turn)."""
        return self.inward * direction.sign

    @property
    def timings(self) -> Timings:
        """The seed controller's timings under this context's config."""
        return Timings.from_config(self.config.controller)


class Controller(Protocol):
    """Anything with ``reset`` and ``act``; register it by name or pass ``module:Class``.

    Optional, found by name: ``close()``, called when an episode ends however it ends (release what
    ``reset`` acquired); a class attribute ``reusable = True``, saying that ``reset`` starts a
    new episode from scratch, so that a sweep worker may keep one instance for all its episodes;
    ``scored(record)``, told each of its deliveries as the episode scored it (a
    :class:`~mailsim.task.DeliveryRecord`, ground truth included), after the step that claimed it; and a class
    attribute ``done_is_finish = False``, saying that its ``done`` comes after it finished (the ROS bridge's, a
    settle time after a node's last delivery), so that its time to finish is its last delivery's.
    """

    def reset(self, ctx: ControllerContext) -> None:
        """Prepare for a new episode."""

    def act(self, reading: CameraReading, t: float) -> Action:
        """The action for the step starting at simulated time ``t``, given the latest reading."""
        ...
