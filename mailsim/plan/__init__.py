"""What to do at an office, given the belief, the deliveries still pending and the direction of travel.

A planner answers one question each time the robot has measured an office (and again after it has
delivered there): deliver here (and which target), drive on, or turn around
(:class:`~mailsim.messages.Decision`). It is built once per episode from the controller's context,
which holds what pricing a move needs: the offices' places along the loop (``ctx.offices``,
``ctx.loop_length``) and the controller's timings (``ctx.timings``).

The shipped planners, by the name ``controller.planner`` (``--planner``) takes:

- ``loop`` (:class:`LoopPlanner`): the seed report's rule: drive around the loop and deliver at a
  pending target once the belief in it reaches the confidence threshold.
- ``likely`` (:class:`LikelyPlanner`): once confident, take the quickest way to finish from the most
  likely office, turning around when that is quicker.
- ``expected`` (:class:`ExpectedPlanner`): the report's proposed improvement: minimise the expected
  time to finish over a belief tree of moves and colour outcomes.
"""

from __future__ import annotations

from collections.abc import Callable

from mailsim.messages import Decision
from mailsim.plan.base import Planner, PlanningContext, Situation, Timings
from mailsim.plan.expected import ExpectedPlanner
from mailsim.plan.likely import LikelyPlanner
from mailsim.plan.loop import LoopPlanner

__all__ = [
    "PLANNERS",
    "Decision",
    "ExpectedPlanner",
    "LikelyPlanner",
    "LoopPlanner",
    "Planner",
    "PlanningContext",
    "Situation",
    "Timings",
]

PLANNERS: dict[str, Callable[[PlanningContext], Planner]] = {
    "loop": LoopPlanner.from_context,
    "likely": LikelyPlanner,
    "expected": ExpectedPlanner,
}
"""The shipped planners by name; each is made from the controller's context."""
