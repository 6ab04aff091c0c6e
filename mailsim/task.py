"""What an episode is for: delivering mail to targets, scored against ground truth.

A :class:`DeliveryTask` knows the targets, scores every delivery a controller claims against the office
truly under the robot, says when an episode is cut off by its time limit, and names the outcome. It
knows nothing of how the robot is driven: the :class:`~mailsim.episode.Episode` asks it.
"""

from __future__ import annotations

import math
import numbers
import operator
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

from mailsim.errors import UsageError
from mailsim.frozen import frozen
from mailsim.messages import Delivery, Outcome

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "OUTCOMES",
    "DeliveryRecord",
    "DeliveryTask",
    "RandomTargets",
    "Targets",
    "check_targets",
    "parse_targets",
    "targets_of",
]

OUTCOMES = tuple(str(o) for o in Outcome)
"""How an episode can end, as the strings of :class:`~mailsim.messages.Outcome`."""


@frozen
class DeliveryRecord:
    """A delivery as scored: what the controller claimed, and where the robot truly was."""

    target: int
    office: int | None
    """office truly under the robot's axle at that moment, or None"""
    believed: int | None
    confidence: float | None
    t: float
    correct: bool
    """at the target's office, and the first delivery of that target"""
    turn: str | None = None
    """which way a recognised delivery manoeuvre turned (``left``/``right``), or None"""

    def fields(self) -> dict[str, Any]:
        """Everything but the time, as a ``delivered`` event carries it."""
        fields: dict[str, Any] = {
            "target": self.target,
            "office": self.office,
            "believed": self.believed,
            "confidence": self.confidence,
            "correct": self.correct,
        }
        if self.turn is not None:
            fields["turn"] = self.turn
        return fields

    def to_json(self) -> dict[str, Any]:
        return {**self.fields(), "t": round(self.t, 6)}


@frozen
class RandomTargets:
    """``count`` distinct targets drawn from each episode's seed (its ``targets`` stream), in drawn order.

    >>> import numpy as np
    >>> RandomTargets(3).draw(np.random.default_rng(0), 11)
    (6, 5, 7)
    """

    count: int

    def check(self, n_offices: int) -> RandomTargets:
        """Itself, or a :class:`UsageError` (``param="targets"``) when the map has fewer offices."""
        if self.count > n_offices:
            raise UsageError(f"expected at most {n_offices} targets, one per office", param="targets", value=self)
        return self

    def draw(self, rng: np.random.Generator, n_offices: int) -> tuple[int, ...]:
        self.check(n_offices)
        return tuple(int(i) for i in rng.choice(n_offices, size=self.count, replace=False))

    def __str__(self) -> str:
        return f"random:{self.count}"


Targets = Sequence[int] | RandomTargets
"""Office ids, or a number of targets to draw per episode."""


def parse_targets(values: Sequence[str]) -> tuple[int, ...] | RandomTargets:
    """Office ids as text (``["7", "9", "0"]``), or one ``random:K``.

    Raises:
        UsageError: (``param="targets"``) a value that is neither.
    """
    if len(values) == 1 and values[0].startswith("random:"):
        count = values[0].removeprefix("random:")
        if not count.isdigit() or int(count) < 1:
            raise UsageError("expected random:K with K a whole number >= 1", param="targets", value=values[0])
        return RandomTargets(int(count))
    ids = []
    for value in values:
        try:
            ids.append(int(value))
        except ValueError:
            raise UsageError("expected office ids (e.g. 7 9 0) or random:K", param="targets", value=value) from None
    return tuple(ids)


def targets_of(value: object) -> tuple[int, ...] | RandomTargets:
    """What a library caller gave as targets: a number of them to draw (an ``int`` of any kind: numpy's too), a
    ``random:K`` or ``"7 9 0"`` text, a :class:`RandomTargets`, or office ids.

    Raises:
        UsageError: (``param="targets"``) a count below 1, or a value that is none of these.

    >>> targets_of(2), targets_of("7 9"), targets_of([7, 9])
    (RandomTargets(count=2), (7, 9), (7, 9))
    """
    if isinstance(value, RandomTargets):
        value = value.count
    if isinstance(value, numbers.Integral):
        if value < 1:
            raise UsageError("expected a number of targets >= 1", param="targets", value=value)
        return RandomTargets(int(value))
    if isinstance(value, str):
        return parse_targets(value.split())
    if isinstance(value, Iterable):
        return tuple(value)
    raise UsageError("expected office ids, a number of targets to draw or random:K", param="targets", value=value)


def check_targets(targets: Sequence[int], n_offices: int, source: str) -> tuple[int, ...]:
    """``targets`` as a tuple of distinct office ids of a map with ``n_offices`` offices.

    Raises:
        UsageError: (``param="targets"``) no target, one that is not a whole number, an id the map
            (named ``source``) lacks, or one listed twice.
    """
    if not targets:
        raise UsageError("expected at least one office id", param="targets")
    seen: set[int] = set()
    checked = []
    for given in targets:
        try:  # numpy integers are office ids too; "7", 7.0 or True are not
            target = operator.index(given) if not isinstance(given, bool) else None
        except TypeError:
            target = None
        if target is None:
            raise UsageError(
                f"expected office ids, whole numbers 0-{n_offices - 1}", param="targets", value=repr(given)
            )
        if not 0 <= target < n_offices:
            raise UsageError(
                f"office {target} is not in {source} (its offices are 0-{n_offices - 1})", param="targets", value=target
            )
        if target in seen:
            raise UsageError(f"office {target} is listed twice", param="targets")
        seen.add(target)
        checked.append(target)
    return tuple(checked)


class DeliveryTask:
    """Deliver one item of mail to each of ``targets``, each at its own office, within ``max_time``.

    Args:
        targets: office ids, already checked (see :func:`check_targets`).
        max_time: simulated seconds before the episode is cut off (truncated).
        dt: the simulation step, seconds; the limit is a whole number of steps.

    The reward of a step is +1 for each right delivery and -1 for each wrong one made in it.
    """

    def __init__(self, targets: Sequence[int], max_time: float, dt: float) -> None:
        self.targets = tuple(targets)
        self.max_steps = math.ceil(max_time / dt - 1e-9)
        """the episode is truncated once the simulation has made this many steps"""
        self.deliveries: list[DeliveryRecord] = []
        self.delivered: set[int] = set()

    def pending(self) -> tuple[int, ...]:
        """The targets not yet delivered right."""
        return tuple(t for t in self.targets if t not in self.delivered)

    def score(self, claim: Delivery, office: int | None, t: float, target: int | None = None) -> DeliveryRecord:
        """Score ``claim``, made at time ``t`` with the robot on ``office`` (ground truth); ``target``
        is the mail delivered when the claim leaves it to the scoring."""
        target = claim.target if claim.target is not None else target
        if target is None:
            raise ValueError("a claim without a target needs the target it is attributed to")
        correct = office == target and target in self.targets and target not in self.delivered
        if correct:
            self.delivered.add(target)
        record = DeliveryRecord(target, office, claim.believed, claim.confidence, t, correct, claim.turn)
        self.deliveries.append(record)
        return record

    @staticmethod
    def reward(record: DeliveryRecord) -> float:
        """+1 for a right delivery, -1 for a wrong one."""
        return 1.0 if record.correct else -1.0

    def outcome(self, *, finished: bool, off_map: bool) -> Outcome:
        """How the episode ended: ``finished`` says the controller reported done, ``off_map`` that the
        robot left the floor; otherwise it was cut off by the time limit."""
        if any(not d.correct for d in self.deliveries):
            return Outcome.WRONG_DELIVERY
        if self.delivered == set(self.targets):
            return Outcome.SUCCESS
        if off_map:
            return Outcome.LEFT_MAP
        return Outcome.MISSED if finished else Outcome.TIMEOUT
