"""A planner whose answers are a Gymnasium agent's actions.

The seed controller asks its planner at every measured office (and again after delivering there).
:class:`AgentPlanner` answers with the action it has been given; asked before it has one, it keeps the
:class:`~mailsim.plan.Situation` and raises :class:`AwaitingAction`. The seed controller leaves its state
so that the same ``act(reading, t)``, called again once the action is in, asks again (see
:mod:`mailsim.control.seed`); so the environment pauses the episode exactly at the decision, and an agent
that answers as a planner would gives that planner's episode, to the bit.
"""

from __future__ import annotations

from enum import IntEnum

from mailsim.messages import Decision
from mailsim.plan import Situation

__all__ = ["AgentAction", "AgentPlanner", "AwaitingAction", "decision_for"]


class AgentAction(IntEnum):
    """The actions of ``mailsim/MailDelivery-v0``, as its ``Discrete(3)`` space numbers them."""

    DRIVE_ON = 0
    """follow the line to the next office in the direction of travel"""
    TURN_AROUND = 1
    """turn on the spot and follow the line to the office behind"""
    DELIVER = 2
    """deliver here the pending target the belief holds most likely (ties: the lowest id)"""


class AwaitingAction(Exception):
    """The planner was asked before the agent's action was in."""

    def __init__(self, situation: Situation) -> None:
        super().__init__("the planner is waiting for the agent's action")
        self.situation = situation


def decision_for(action: AgentAction, situation: Situation) -> Decision:
    """The seed controller's :class:`~mailsim.messages.Decision` for ``action`` in ``situation``.

    >>> import numpy as np
    >>> from mailsim.messages import Direction
    >>> here = Situation(np.array([0.1, 0.6, 0.3]), {0, 2}, Direction.FORWARD, t=0.0, colour=1)
    >>> decision_for(AgentAction.DELIVER, here).target
    2
    """
    if action is AgentAction.DRIVE_ON:
        return Decision.drive_on()
    if action is AgentAction.TURN_AROUND:
        return Decision.turn_around()
    belief = situation.belief
    return Decision.deliver(max(sorted(situation.pending), key=lambda office: belief[office]))


class AgentPlanner:
    """Answers the seed controller's question with the agent's :attr:`action`, once per action."""

    def __init__(self) -> None:
        self.action: AgentAction | None = None
        """the answer to the next question; consumed by it"""
        self.situation: Situation | None = None
        """what the planner was last told"""

    def decide(self, situation: Situation) -> Decision:
        self.situation = situation
        if self.action is None:
            raise AwaitingAction(situation)
        action, self.action = self.action, None
        return decision_for(action, situation)
