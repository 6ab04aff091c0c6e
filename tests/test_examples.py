"""The examples run as their docstrings say."""

from __future__ import annotations

import json
import runpy
from collections.abc import Callable

import pytest
from support import GALBRAITH, ROOT, CliResult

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


def test_eager_planner_lowers_the_threshold() -> None:
    module = runpy.run_path(str(EXAMPLES / "eager_planner.py"))
    controller = module["EagerController"]()
    assert controller.make_planner(None).confidence == 0.8


def test_noise_study_prints_a_row_per_level(capsys: pytest.CaptureFixture[str]) -> None:
    module = runpy.run_path(str(EXAMPLES / "noise_study.py"))
    module["main"](1)
    rows = capsys.readouterr().out.splitlines()
    assert [row.split()[0] for row in rows[1:]] == ["0", "30", "60", "90"]
