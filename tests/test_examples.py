"""The examples run as their docstrings say."""

from __future__ import annotations

import json
import os
import runpy
import subprocess
import sys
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


def _help(script: str) -> str:
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / script), "--help"],
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "COLUMNS": "100"},
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_the_gym_examples_say_what_they_do_and_their_defaults_on_help() -> None:
    random_agent = _help("gym_random.py")
    assert random_agent.startswith("usage: gym_random.py [-h] [--episodes N] [--seed SEED]")
    assert "MailDelivery-v0: return" not in random_agent  # --help runs no episode
    assert "--episodes N  episodes of each environment (default: 3)" in random_agent
    tabular = _help("gym_tabular.py")
    described = " ".join(tabular.split("options:")[0].split())
    assert described.endswith(  # the whole sentence, where it stopped at the docstring's first line break
        "Tabular Q-learning of the planner, numpy only: trained on mailsim/MailDeliverySurrogate-v0, evaluated "
        "in the full simulation (mailsim/MailDelivery-v0)."
    )
    said = " ".join(tabular.split())
    for option in ("--episodes N training episodes (default: 20000)", "(default: 50)", "--quick train 2,000"):
        assert option in said
    assert "python examples/gym_tabular.py --eval 200 --plot docs/images/gym_tabular.png" in tabular


def test_gym_tabular_runs_for_minutes_at_most_without_arguments(capsys: pytest.CaptureFixture[str]) -> None:
    tabular = runpy.run_path(str(EXAMPLES / "gym_tabular.py"))
    defaults = tabular["parser"]().parse_args([])
    assert (defaults.episodes, defaults.eval, defaults.train_in) == (20000, 50, "surrogate")
    assert tabular["QUICK"] == {"episodes": 2000, "eval": 10}
    tabular["main"](["--episodes", "30", "--eval", "0", "--train-in", "full"])  # training alone, in full
    out = capsys.readouterr().out
    assert out.startswith("trained 30 episodes in the full simulation in ")
    assert "evaluated" not in out
