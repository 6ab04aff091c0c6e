"""The seed's goal rule: deliver at a pending target once believed with enough confidence."""

from __future__ import annotations

import numpy as np

from mailsim.plan import LoopPlanner


def belief_at(office: int, p: float, n: int = 11) -> np.ndarray:
    b = np.full(n, (1 - p) / (n - 1))
    b[office] = p
    return b


def test_delivers_at_a_pending_target_when_confident() -> None:
    assert LoopPlanner(0.92).decide(belief_at(7, 0.997), {7, 9, 0}) == 7


def test_threshold_is_inclusive() -> None:
    assert LoopPlanner(0.92).decide(belief_at(7, 0.92), {7}) == 7
    assert LoopPlanner(0.92).decide(belief_at(7, 0.9199), {7}) is None


def test_drives_on_at_offices_without_mail_or_already_served() -> None:
    planner = LoopPlanner(0.92)
    assert planner.decide(belief_at(5, 0.99), {7, 9, 0}) is None
    assert planner.decide(belief_at(7, 0.99), {9, 0}) is None


def test_only_the_most_likely_office_counts() -> None:
    b = np.zeros(11)
    b[7], b[8] = 0.45, 0.55
    assert LoopPlanner(0.4).decide(b, {7}) is None
