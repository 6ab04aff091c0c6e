"""What to do at an office, given the belief and the deliveries still pending.

A planner answers one question each time the robot has measured an office: deliver here, and to which
target, or drive on. :class:`LoopPlanner` is the seed's rule: drive around the loop and deliver at a
pending target once the belief in it reaches the confidence threshold.
"""

from __future__ import annotations

from collections.abc import Set
from typing import Protocol

import numpy as np

from mailsim.localize import most_likely

__all__ = ["LoopPlanner", "Planner"]


class Planner(Protocol):
    """Decides at each measured office whether to deliver, and which target."""

    def decide(self, belief: np.ndarray, pending: Set[int]) -> int | None:
        """The target to deliver now, or None to drive on."""
        ...


class LoopPlanner:
    """Deliver when the most likely office is pending and believed with at least ``confidence``.

    The seed delivered when ``probability > .92``; mailsim's contract is ``>=``, which differs only
    when the belief equals the threshold exactly.
    """

    def __init__(self, confidence: float) -> None:
        self.confidence = confidence

    def decide(self, belief: np.ndarray, pending: Set[int]) -> int | None:
        office, p = most_likely(belief)
        return office if office in pending and p >= self.confidence else None
