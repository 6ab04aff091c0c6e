"""The seed's goal rule: deliver at a pending target once believed with enough confidence."""

from __future__ import annotations

from collections.abc import Set

import numpy as np

from mailsim.messages import Decision, Direction
from mailsim.plan import LoopPlanner, Situation


def belief_at(office: int, p: float, n: int = 11) -> np.ndarray:
    b = np.full(n, (1 - p) / (n - 1))
    b[office] = p
    return b


def at(belief: np.ndarray, pending: Set[int], direction: Direction = Direction.FORWARD) -> Situation:
    return Situation(belief, pending, direction, t=0.0, colour=0)


def test_delivers_at_a_pending_target_when_confident() -> None:
    assert LoopPlanner(0.92).decide(at(belief_at(7, 0.997), {7, 9, 0})) == Decision.deliver(7)


def test_threshold_is_inclusive() -> None:
    assert LoopPlanner(0.92).decide(at(belief_at(7, 0.92), {7})) == Decision.deliver(7)
    assert LoopPlanner(0.92).decide(at(belief_at(7, 0.9199), {7})) == Decision.drive_on()


def test_drives_on_at_offices_without_mail_or_already_served() -> None:
    planner = LoopPlanner(0.92)
    assert planner.decide(at(belief_at(5, 0.99), {7, 9, 0})) == Decision.drive_on()
    assert planner.decide(at(belief_at(7, 0.99), {9, 0})) == Decision.drive_on()


def test_only_the_most_likely_office_counts() -> None:
    b = np.zeros(11)
    b[7], b[8] = 0.45, 0.55
    assert LoopPlanner(0.4).decide(at(b, {7})) == Decision.drive_on()


def test_the_loop_rule_never_turns_around() -> None:
    planner = LoopPlanner(0.92)
    for office in range(11):
        for direction in Direction:
            assert planner.decide(at(belief_at(office, 0.5), {3}, direction)).kind != "turn_around"
