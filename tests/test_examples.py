"""The examples run as their docstrings say."""

from __future__ import annotations

import json
import runpy
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from support import GALBRAITH, ROOT, CliResult

from mailsim.config import Config
from mailsim.control.seed import SeedController
from mailsim.messages import Decision, Direction
from mailsim.plan import Situation

EXAMPLES = ROOT / "examples"


@pytest.mark.parametrize("spec", ["eager_planner.py:EagerController", "bang_bang.py:make"])
def test_example_controllers_deliver_the_demo(cli: Callable[..., CliResult], spec: str) -> None:
    result = cli(
        "run",
        "--map",
        GALBRAITH,
        "--deliver",
        "7",
        "9",
        "0",
        "--seed",
        "2",
        "--json",
        "-q",
        "--controller",
        EXAMPLES / spec,
    )
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["success"]
    assert data["controller"] == str(EXAMPLES / spec)


def test_eager_planner_delivers_where_the_seeds_rule_waits() -> None:
    import numpy as np

    module = runpy.run_path(str(EXAMPLES / "eager_planner.py"))
    belief = np.full(11, 0.15 / 10)
    belief[7] = 0.85  # between the example's 0.8 and the seed's 0.92
    situation = Situation(belief, {7}, Direction.FORWARD, t=0.0, colour=0)
    assert module["EagerController"]().make_planner(None).decide(situation) == Decision.deliver(7)
    assert SeedController().make_planner(_context()).decide(situation) == Decision.drive_on()


def _context() -> Any:
    class Ctx:
        config = Config()

    return Ctx()


def test_noise_study_prints_a_row_per_level(capsys: pytest.CaptureFixture[str]) -> None:
    module = runpy.run_path(str(EXAMPLES / "noise_study.py"))
    module["main"](2)
    rows = [row.split() for row in capsys.readouterr().out.splitlines()[1:]]
    assert [row[0] for row in rows] == ["0", "30", "60", "90"]
    assert rows[0][1:] == ["100%", "100%"]  # no noise: both episodes delivered, every colour right
    assert all(row[1].endswith("%") and row[2].endswith("%") for row in rows)


def test_a_planner_of_ones_own_races_the_shipped_ones_in_one_sweep(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    out = tmp_path / "race.csv"
    mine = f"{EXAMPLES / 'closest_target.py'}:ClosestTarget"
    args = ["--deliver", "random:1", "--episodes", "2", "--seed", "4", "--max-time", "400"]
    result = cli(
        "sweep", "--map", ROOT / "maps" / "galbraith.yaml", *args,
        "--vary", f"controller.planner=loop,{mine}", "--workers", "1", "--out", out, "--json", "-q",
    )  # fmt: skip
    assert result.code == 0, result.err
    cells = json.loads(result.out)["cells"]
    assert [c["values"]["controller.planner"] for c in cells] == ["loop", mine]
    assert all(c["episodes"] == 2 for c in cells)
    assert cells[1]["success_rate"] == 1.0
