"""What a recording keeps as its episode runs: frames at the camera's rate, events, the controller's messages.

:class:`Recording` is an :class:`~mailsim.episode.Observer`. It is called at every step, and keeps only the
steps that fall on a camera frame, and the last one: the whole episode at its full rate would cost more to write
than to run. A ROS node's frames are those it was sent the camera topics at (the bridge's ``ros.camera_rate``,
or the course's rate for its client library: 8 Hz for rospy, 15 Hz for rclpy); a controller that is sent none
(every built-in one) has frames at ``ros.camera_rate``, or 8 Hz, as the bridge's camera without a client library,
each on the first step at or after its time, as the bridge's frames fall. Every event is kept as it
was when it happened (its JSON then: a ``line_lost`` later found again says so only in the result), and every
message the controller hands over. Nothing is serialised until the episode is over and the recording written
(:func:`mailsim.record.write`), so an episode whose recording is not wanted (a sweep's success) costs only
the keeping.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from typing import Any, NamedTuple

from mailsim.config import Config
from mailsim.messages import Action, CameraReading, Event, Pose
from mailsim.ros.bridge import camera_rate
from mailsim.ros.topics import OFFERED
from mailsim.sim import World

__all__ = ["Frame", "Recording"]


class Frame(NamedTuple):
    """One step kept: where the robot was, what it was told and what the camera read."""

    step: int
    t: float
    """simulated seconds"""
    pose: Pose
    before: Pose
    """the pose one step earlier (the same at the start): the velocity driven is the difference"""
    action: Action | None
    """the controller's answer for the step just driven (None at the start)"""
    reading: CameraReading


class Kept(NamedTuple):
    """An event as it was when it happened."""

    event: Event | None
    """None: the episode's crash, which is no event of the episode's (see :meth:`Recording.crashed`)"""
    t: float
    text: str
    """its JSON then"""
    pose: Pose
    """where the robot was when it was recorded"""


class Recording:
    """An episode's stream, kept for a bag (see the module's description).

    Args:
        world: the episode's map (the recording draws it).
        config: the episode's config (its step, its camera's rate and footprint).
        log_line: the text of an event's line in ``/rosout`` (the run's log, e.g. ``mailsim run``'s), or None
            for events that have none; without it only what the controller logged goes there.
    """

    def __init__(self, world: World, config: Config, *, log_line: Callable[[Event], str | None] | None = None) -> None:
        self.world, self.config, self.log_line = world, config, log_line
        self.dt = config.sim.dt
        self.rate = config.ros.camera_rate or camera_rate(())
        """frames a second, while the controller is sent no camera messages"""
        self.frames: list[Frame] = []
        self.events: list[Kept] = []
        self.messages: list[tuple[float, str, str, dict[str, Any]]] = []
        """what the controller sent and received: (t, topic, type, message)"""
        self._step = -1
        self._frame = 0
        self._next = 0
        """the step of the next frame"""
        self._pose = Pose(0.0, 0.0, 0.0)
        self._last: tuple[Any, ...] = (0, 0.0, self._pose, self._pose, None, CameraReading((0.0, 0.0, 0.0), 0))
        """the last step, as a frame's fields (a plain tuple: made at every step)"""
        self._camera = False
        """the controller is sent camera messages: they time the frames"""

    # --- the observer --------------------------------------------------------------------------

    def stepped(self, t: float, pose: Pose, action: Action | None, reading: CameraReading) -> None:
        step = self._step = self._step + 1
        last = self._last = (step, t, pose, self._pose if step else pose, action, reading)
        self._pose = pose
        if step >= self._next and not self._camera:
            self.frames.append(Frame._make(last))
            self._frame += 1
            # the first step at or after the frame's time, as the ROS bridge times its camera frames
            self._next = math.ceil(self._frame / self.rate / self.dt - 1e-6)

    def event(self, event: Event) -> None:
        self.events.append(Kept(event, event.t, _json(event.to_json()), self._pose))

    def crashed(self, error: BaseException) -> None:
        """The episode ended in ``error`` (the controller crashed, broke its contract): it goes in the recording as
        its last event, ``{"kind": "error", "error": ...}``, at the time of the last step."""
        t = (self._step if self._step > 0 else 0) * self.dt
        text = " ".join(f"{type(error).__name__}: {error}".split())
        self.events.append(Kept(None, t, _json({"t": round(t, 6), "kind": "error", "error": text}), self._pose))

    def message(self, t: float, topic: str, type_name: str, msg: dict[str, Any]) -> None:
        self.messages.append((t, topic, type_name, msg))
        if topic in OFFERED:  # a camera frame, sent at the step just observed
            self._camera = True
            if not self.frames or self.frames[-1].step != self._step:
                self.frames.append(Frame._make(self._last))

    # --- what was kept -------------------------------------------------------------------------

    def kept_frames(self) -> list[Frame]:
        """The frames, and the last step if it fell between two."""
        if self._step < 0 or (self.frames and self.frames[-1].step == self._step):
            return self.frames
        return [*self.frames, Frame._make(self._last)]

    @property
    def speaks_ros(self) -> bool:
        """The controller handed over messages: its own are the camera and ``cmd_vel`` topics."""
        return bool(self.messages)


def _json(data: dict[str, Any]) -> str:
    return json.dumps(data, separators=(",", ":"))
