"""The controller interface: what a controller is given, what it sees and what it answers.

Each episode a controller is :meth:`~Controller.reset` with a :class:`ControllerContext` (the map's
offices and colours, the delivery targets, the config, its own random stream and a :class:`Recorder`
for the events it wants in the log), then asked to :meth:`~Controller.act` on every camera reading.
It answers an :class:`Action`: the velocity command for the next step, a delivery if it makes one
now, and ``done`` when it has finished.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple, Protocol

import numpy as np

from mailsim.camera import CameraReading
from mailsim.config import Config
from mailsim.world.mapspec import RGB

__all__ = ["Action", "Controller", "ControllerContext", "Delivery", "Recorder"]


class Delivery(NamedTuple):
    """A controller's claim that it is delivering ``target``'s mail here and now."""

    target: int
    """office id of the mail being delivered"""
    believed: int
    """office the controller believes it is at"""
    confidence: float
    """its belief in that office, 0-1"""


class Action(NamedTuple):
    """A controller's answer to one reading; ``v`` and ``w`` make it usable as a velocity command."""

    v: float
    """linear speed, m/s"""
    w: float
    """angular speed, rad/s, positive turns left"""
    deliver: Delivery | None = None
    done: bool = False


class Recorder(Protocol):
    """Where a controller reports what happened; the episode adds the ground truth."""

    def detected(self, t: float) -> None:
        """An office has been detected."""

    def measured(self, t: float, colour: str, rgb: Sequence[float], belief: np.ndarray) -> None:
        """A colour has been measured and the belief updated to ``belief``."""

    def state(self, t: float, name: str) -> None:
        """The controller has entered state ``name`` (e.g. following, crossing, measuring, delivering)."""


@dataclass(frozen=True)
class ControllerContext:
    """Everything a controller may know at the start of an episode. Ground truth is not in it."""

    colour_names: tuple[str, ...]
    """palette names; a colour's index here is its class"""
    colour_codes: tuple[RGB, ...]
    """palette RGB codes, in the same order"""
    office_colours: tuple[int, ...]
    """palette index of each office's colour, in travel order (the seed's color_maps)"""
    inward: float
    """+1 if the doors are to the robot's left, -1 if to its right"""
    targets: tuple[int, ...]
    """offices to deliver to"""
    config: Config
    rng: np.random.Generator
    """the controller's own random stream"""
    recorder: Recorder


class Controller(Protocol):
    """Anything with ``reset`` and ``act``; register it by name or pass ``module:Class``."""

    def reset(self, ctx: ControllerContext) -> None:
        """Prepare for a new episode."""

    def act(self, reading: CameraReading, t: float) -> Action:
        """The action for the step starting at simulated time ``t``, given the latest reading."""
        ...
