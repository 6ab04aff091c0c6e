"""The demo's promise: with default noise it succeeds from every start between offices, for many seeds."""

from __future__ import annotations

import pytest

from mailsim.config import apply_settings, parse_setting
from mailsim.control.seed import SeedController
from mailsim.episode import run_episode
from mailsim.sim import World

STARTS = [k + 0.5 for k in range(11)]


@pytest.mark.parametrize("start", STARTS, ids=[f"start{s}" for s in STARTS])
def test_demo_succeeds_from_every_start_between_offices_for_seeds_0_to_9(galbraith: World, start: float) -> None:
    config = apply_settings(galbraith.config(), [parse_setting(f"start.at={start}")])
    failures = []
    for seed in range(10):
        result = run_episode(galbraith, config, [7, 9, 0], seed, SeedController(), record_trajectory=False)
        if not result.success:
            failures.append((seed, result.outcome, [(d.target, d.office) for d in result.deliveries]))
    assert failures == []
