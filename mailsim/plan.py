"""What to do at an office, given the belief, the deliveries still pending and the direction of travel.

A planner answers one question each time the robot has measured an office: deliver here (and which
target), drive on, or turn around (:class:`~mailsim.messages.Decision`). It is built once per episode
from the :class:`~mailsim.control.base.ControllerContext`, which holds what pricing a move needs: the
offices' places along the loop (``ctx.offices``, ``ctx.loop_length``) and the controller's timings
(``ctx.timings``). :class:`LoopPlanner` is the seed's rule: drive around the loop and deliver at a
pending target once the belief in it reaches the confidence threshold.
"""

from __future__ import annotations

from collections.abc import Set
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from mailsim.localize import most_likely
from mailsim.messages import Decision, Direction

__all__ = ["Decision", "LoopPlanner", "Planner", "Situation"]


@dataclass(frozen=True)
class Situation:
    """What a planner is told at a measured office."""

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


class LoopPlanner:
    """Deliver when the most likely office is pending and believed with at least ``confidence``.

    The seed delivered when ``probability > .92``; mailsim's contract is ``>=``, which differs only
    when the belief equals the threshold exactly. It never turns around.
    """

    def __init__(self, confidence: float) -> None:
        self.confidence = confidence

    def decide(self, situation: Situation) -> Decision:
        office, p = most_likely(situation.belief)
        if office in situation.pending and p >= self.confidence:
            return Decision.deliver(office)
        return Decision.drive_on()
