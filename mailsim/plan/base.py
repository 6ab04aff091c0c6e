"""What a planner is told, what it answers, and what it knows of the loop to price a move."""

from __future__ import annotations

from collections.abc import Set
from typing import TYPE_CHECKING, Protocol

from mailsim.config import Config, Timings
from mailsim.frozen import frozen
from mailsim.messages import RGB, Decision, Direction, OfficeSpot

if TYPE_CHECKING:
    import numpy as np

__all__ = ["Decision", "Planner", "PlanningContext", "Situation", "Timings"]


@frozen
class Situation:
    """What a planner is told at a measured office (and again after delivering there)."""

    belief: np.ndarray
    """the belief over offices after this office's measurement, in map order"""
    pending: Set[int]
    """targets not delivered yet"""
    direction: Direction
    """the direction the robot is travelling in (and will go on in unless it turns around)"""
    t: float
    """simulated time, s"""
    colour: int
    """palette index of the colour just measured"""


class Planner(Protocol):
    """Decides at each measured office whether to deliver (which target), drive on, or turn around."""

    def decide(self, situation: Situation) -> Decision:
        """The decision at this office."""
        ...


class PlanningContext(Protocol):
    """What a planner is built from: the map's offices as a controller knows them, and the config.

    :class:`~mailsim.control.base.ControllerContext` is one; a planner is made as ``Planner(ctx)``.
    """

    @property
    def office_colours(self) -> tuple[int, ...]: ...

    @property
    def colour_names(self) -> tuple[str, ...]: ...

    @property
    def colour_codes(self) -> tuple[RGB, ...]: ...

    @property
    def offices(self) -> tuple[OfficeSpot, ...]: ...

    @property
    def loop_length(self) -> float: ...

    @property
    def config(self) -> Config: ...

    @property
    def timings(self) -> Timings: ...
