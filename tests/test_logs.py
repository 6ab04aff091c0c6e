"""The run's log lines and summary: why an episode ended, a lost line, deliveries repeated step after step."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest
from support import GALBRAITH, CliResult

Cli = Callable[..., CliResult]

CONTROLLERS = '''\
from mailsim.messages import Action, Delivery


class Holds:
    """Holds deliver for office 1 during the first second, and never says done."""

    def reset(self, ctx):
        pass

    def act(self, reading, t):
        return Action(0.0, 0.0, Delivery(1, 1, 1.0) if t < 1.0 else None)


class Once:
    """Delivers for office 1 at 0.5 s, and never says done."""

    def reset(self, ctx):
        pass

    def act(self, reading, t):
        return Action(0.0, 0.0, Delivery(1, 1, 1.0) if abs(t - 0.5) < 1e-9 else None)


class Circles:
    """Drives in circles off the line."""

    def reset(self, ctx):
        pass

    def act(self, reading, t):
        return Action(0.1, -0.3)
'''


@pytest.fixture
def mine(tmp_path: Path) -> Path:
    path = tmp_path / "mine.py"
    path.write_text(CONTROLLERS)
    return path


def run(cli: Cli, controller: str, *args: str) -> CliResult:
    return cli("run", "--map", GALBRAITH, "--deliver", "1", "--seed", "1", "--controller", controller, *args)


def test_a_controller_that_never_says_done_is_told_so_and_finishes_at_its_last_delivery(cli: Cli, mine: Path) -> None:
    result = run(cli, f"{mine}:Once", "--start", "1", "--max-time", "5")
    assert result.code == 0
    assert result.out.splitlines()[-1].startswith(
        "success: delivered at the right office; the controller never said done, so the episode ran to "
        "sim.max_time; finished at its last delivery, 0.5 s; 5.0 s simulated"
    )
    assert result.out.splitlines()[-1].endswith(" 250 steps")  # it measured no colour: no "0/0 colours measured"


def test_deliver_sent_on_consecutive_steps_is_one_delivery_each_and_the_summary_says_so(cli: Cli, mine: Path) -> None:
    result = run(cli, f"{mine}:Holds", "--start", "1", "--max-time", "2")
    assert result.code == 1
    assert result.out.count("WRONG office") == 49
    assert (
        "note: office 1's mail was delivered on 50 consecutive steps; each step's deliver is one delivery, "
        "so send it on one step only"
    ) in result.out.splitlines()


def test_a_lost_line_is_logged_and_named_in_the_verdict(cli: Cli, mine: Path) -> None:
    result = run(cli, f"{mine}:Circles", "--max-time", "30")
    assert result.code == 1
    assert "[    7.94 s] line lost: no line seen for 0.60 m driven since 1.94 s" in result.err.splitlines()
    assert result.out.splitlines()[-1].startswith(
        "FAILED: the robot drove off the map; the line was lost at 7.9 s (last seen at 1.9 s);"
    )
