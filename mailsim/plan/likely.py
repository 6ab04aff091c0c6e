"""Head the quickest way to finish, as seen from the most likely office.

Once the belief in one office reaches ``controller.confidence``, the robot is taken to be there: it
delivers if that office is pending, else it compares the least time to finish driving on with the
least time to finish after turning around (:meth:`~mailsim.plan.model.LoopModel.known`) and turns if
that is quicker. Below the threshold it drives on to see another office (turning to travel forward
first if it is travelling back and believes no office above 0.5: the report's back model rebuilds
belief slowly). So that a mistaken belief
cannot send it back and forth, it turns at most :attr:`LikelyPlanner.max_turns` times between two
deliveries.
"""

from __future__ import annotations

from mailsim.localize import most_likely
from mailsim.messages import Decision, Direction
from mailsim.plan.base import PlanningContext, Situation
from mailsim.plan.model import LoopModel

__all__ = ["LikelyPlanner"]


class LikelyPlanner:
    """The most-likely-office planner: the quickest route from where the robot most likely is."""

    max_turns = 2
    """U-turns allowed between two deliveries (or before the first)"""

    def __init__(self, ctx: PlanningContext) -> None:
        self.model = LoopModel.from_context(ctx)
        self.confidence = ctx.config.controller.confidence
        self.turns = 0

    def decide(self, situation: Situation) -> Decision:
        office, p = most_likely(situation.belief)
        pending, d = situation.pending, situation.direction
        if p < 0.5 and d is Direction.BACK:  # lost travelling back: forward again, where belief builds fastest
            return Decision.turn_around()
        if p < self.confidence:
            return Decision.drive_on()
        if office in pending:
            self.turns = 0
            return Decision.deliver(office)
        model = self.model
        on = model.move_time[d][office] + model.known(pending, d)[model.next_office(office, d)]
        turned = model.timings.uturn + model.known(pending, d.reverse)[office]
        if turned < on and self.turns < self.max_turns:
            self.turns += 1
            return Decision.turn_around()
        return Decision.drive_on()
