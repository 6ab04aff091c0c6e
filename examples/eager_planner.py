"""A seed controller whose planner delivers sooner: at 80% belief instead of 92%.

Replacing one part of the seed controller is a subclass and one method:

    mailsim run --map maps/galbraith.yaml --deliver 7 9 0 --controller examples/eager_planner.py:EagerController

With the report's colours the belief passes 80% only once it passes 92% too, so on the Galbraith loop this
mostly changes nothing; raise the colour noise (``--noise seed``) to see where it starts to matter.
"""

from __future__ import annotations

from mailsim import ControllerContext, SeedController
from mailsim.plan import LoopPlanner, Planner


class EagerController(SeedController):
    """The seed's controller with the goal rule's threshold lowered to 0.8."""

    def make_planner(self, ctx: ControllerContext) -> Planner:
        return LoopPlanner(confidence=0.8)
