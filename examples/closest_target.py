"""A planner of one's own: once sure where it is, head for the closest pending target by office count.

A planner is a class made as ``Planner(ctx)`` from the controller's context, with one method,
``decide(situation) -> Decision``. Race it against the shipped planners with one sweep:

    mailsim sweep --map galbraith --deliver random:1 --episodes 50 --out race.csv \\
        --vary controller.planner=loop,expected,examples/closest_target.py:ClosestTarget
"""

from __future__ import annotations

from mailsim.localize import most_likely
from mailsim.messages import Decision
from mailsim.plan import PlanningContext, Situation


class ClosestTarget:
    """Deliver when sure; else, when sure, turn if the closest pending target is behind."""

    def __init__(self, ctx: PlanningContext) -> None:
        self.n = len(ctx.offices)
        self.confidence = ctx.config.controller.confidence

    def decide(self, situation: Situation) -> Decision:
        office, p = most_likely(situation.belief)
        if p < self.confidence:
            return Decision.drive_on()  # not sure yet: see another office
        if office in situation.pending:
            return Decision.deliver(office)
        sign = situation.direction.sign  # +1 when office ids rise ahead
        ahead = min((sign * (t - office)) % self.n for t in situation.pending)
        behind = min((sign * (office - t)) % self.n for t in situation.pending)
        return Decision.turn_around() if behind < ahead else Decision.drive_on()
