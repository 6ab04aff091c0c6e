"""The delivery rule of ``mailsim ros``, case by case: each case is a node in examples/ros/deliveries/, run as a
student's node is, and what a person watching the robot would count is what mailsim scores."""

from __future__ import annotations

import json
import math
from collections.abc import Callable

import pytest
from support import ROOT, CliResult

CASES = ROOT / "examples" / "ros" / "deliveries"
EXAMPLES = ROOT / "examples" / "ros"

pytestmark = pytest.mark.xdist_group("ros")


@pytest.mark.parametrize(
    ("case", "deliveries"),
    [
        ("report_turn", [(1, "left")]),  # 90 deg in and back, standing
        ("off_the_line", [(1, "right")]),  # -135 deg and +98 back: 37 deg off the line, found again
        ("last_stop", [(1, "left")]),  # and then standing still: the turn back ended when the turning stopped
        ("u_turn", []),  # 180 deg and off the other way
        ("spin", []),  # in place, for ever
        ("wiggle", []),  # 30 deg each way, below ros.deliver_turn
        ("driving_turn", []),  # 90 deg in and back at 0.1 m/s
    ],
)
def test_each_case_of_the_delivery_rule(
    case: str, deliveries: list[tuple[int, str]], cli: Callable[..., CliResult]
) -> None:
    node = CASES / f"{case}.py"
    args = ["--map", "galbraith", "--deliver", "1", "--seed", "1", "--max-time", "45", "--json"]
    result = cli("ros", node, *args)
    data = json.loads(result.out)
    assert [(d["office"], d["turn"]) for d in data["deliveries"]] == deliveries
    assert result.code == (0 if deliveries else 1)
    assert data["outcome"] == ("success" if deliveries else "timeout" if case == "spin" else "missed")


def test_the_worked_example_turns_right_and_not_quite_back_and_delivers_everything(
    cli: Callable[..., CliResult],
) -> None:
    node = EXAMPLES / "node_2022_right.py"
    args = ["--map", "galbraith", "--deliver", "7", "9", "0", "--seed", "1", "--json"]
    data = json.loads(cli("ros", node, *args).out)
    assert [(d["target"], d["office"], d["turn"]) for d in data["deliveries"]] == [
        (7, 7, "right"),
        (9, 9, "right"),
        (0, 0, "right"),
    ]
    recognised = [e["text"] for e in data["events"] if e["kind"] == "log" and "recognised" in e["text"]]
    assert recognised == ["delivery manoeuvre recognised: turned -135 deg, then back to -37 deg"] * 3
    # with the turn back required to end within 15 deg, as mailsim had it, none of the three counted
    strict = cli("ros", node, *args, "--max-time", "240", "--set", f"ros.back_within={math.pi / 12}")
    assert json.loads(strict.out)["deliveries"] == []
