"""The seed report's goal rule: drive around the loop, deliver once sure enough."""

from __future__ import annotations

from mailsim.localize import most_likely
from mailsim.messages import Decision
from mailsim.plan.base import PlanningContext, Situation

__all__ = ["LoopPlanner"]


class LoopPlanner:
    """Deliver when the most likely office is pending and believed with at least ``confidence``.

    The seed delivered when ``probability > .92``; mailsim's contract is ``>=``, which differs only
    when the belief equals the threshold exactly. It never turns around.
    """

    def __init__(self, confidence: float) -> None:
        self.confidence = confidence

    @classmethod
    def from_context(cls, ctx: PlanningContext) -> LoopPlanner:
        return cls(ctx.config.controller.confidence)

    def decide(self, situation: Situation) -> Decision:
        office, p = most_likely(situation.belief)
        if office in situation.pending and p >= self.confidence:
            return Decision.deliver(office)
        return Decision.drive_on()
