"""Gymnasium environments over mailsim's episodes (the ``gym`` extra: ``pip install "mailsim[gym]"``).

Importing this module registers them with Gymnasium:

- ``mailsim/LineFollow-v0`` (:class:`LineFollowEnv`): camera topics in, (v, w) out; the low level.
- ``mailsim/MailDelivery-v0`` (:class:`MailDeliveryEnv`): one office per step, the seed controller
  driving, the agent deciding drive on / turn around / deliver here; the planner's level.
- ``mailsim/MailDeliverySurrogate-v0`` (:class:`SurrogateDeliveryEnv`): the same task, each step replayed
  from office-to-office transitions sampled in the full simulation; thousands of times faster, for training.

Gymnasium 1.x has no plugin hook that imports a package for it, so ``gymnasium.make`` finds them after
``import mailsim.gym``, or with no import at all as ``gymnasium.make("mailsim.gym:mailsim/LineFollow-v0")``.
Both wrap :class:`mailsim.episode.Episode`: no physics, camera or scoring of their own.
"""

from __future__ import annotations

try:
    import gymnasium
except ImportError as error:  # a friendlier message than gymnasium's absence deep in a traceback
    raise ImportError('mailsim.gym needs Gymnasium: pip install "mailsim[gym]"') from error

from mailsim.gym.agent import AgentAction, AgentPlanner, AwaitingAction
from mailsim.gym.delivery import MailDeliveryEnv
from mailsim.gym.linefollow import LineFollowEnv
from mailsim.gym.surrogate import SurrogateDeliveryEnv, Transitions, bundled_transitions, sample_transitions

__all__ = [
    "ENV_IDS",
    "AgentAction",
    "AgentPlanner",
    "AwaitingAction",
    "LineFollowEnv",
    "MailDeliveryEnv",
    "SurrogateDeliveryEnv",
    "Transitions",
    "bundled_transitions",
    "sample_transitions",
]

ENV_IDS = ("mailsim/LineFollow-v0", "mailsim/MailDelivery-v0", "mailsim/MailDeliverySurrogate-v0")
"""the ids this module registers"""

_ENTRY_POINTS = {
    "mailsim/LineFollow-v0": "mailsim.gym.linefollow:LineFollowEnv",
    "mailsim/MailDelivery-v0": "mailsim.gym.delivery:MailDeliveryEnv",
    "mailsim/MailDeliverySurrogate-v0": "mailsim.gym.surrogate:SurrogateDeliveryEnv",
}

for _id, _entry_point in _ENTRY_POINTS.items():
    if _id not in gymnasium.registry:  # a second import (importlib reloads, test runners) must not warn
        gymnasium.register(id=_id, entry_point=_entry_point)
