"""The pytest plugin, in a temporary project of a team's: the fixture's runs and grades, its options, and failures
that read as mailsim grade's; and its registration, which loads none of the simulator."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from support import ROOT

pytest_plugins = ["pytester"]

TESTS = """\
def test_the_demo_delivers(mailsim):
    run = mailsim.run(map="galbraith", deliver=[7])
    run.assert_delivered().assert_finished_within(400).assert_belief(0.9)
    print("seed", run.result.seed)


def test_too_little_time(mailsim):
    mailsim.run(map="galbraith", deliver=[7, 9, 0], max_time=60).assert_delivered()


def test_in_a_hurry(mailsim):
    mailsim.run(map="galbraith", deliver=[7]).assert_finished_within(10)


def test_the_rubric(mailsim):
    mailsim.grade("seed", rubric="rubric.yaml").assert_passes()


def test_a_rubric_too_strict(mailsim):
    mailsim.grade("seed", rubric="strict.yaml").assert_passes()
"""

RUBRIC = """\
seed: 2
episodes: 3
tests:
  - name: one office
    map: galbraith
    targets: [7]
    start: between
    criteria:
      success: 0.6
"""


@pytest.fixture
def project(pytester: pytest.Pytester) -> pytest.Pytester:
    pytester.makepyfile(test_robot=TESTS)
    (pytester.path / "rubric.yaml").write_text(RUBRIC)
    (pytester.path / "strict.yaml").write_text(RUBRIC.replace("success: 0.6", "median_time: 5"))
    return pytester


def test_a_team_s_tests_pass_and_fail_as_mailsim_would_say(project: pytest.Pytester) -> None:
    result = project.runpytest_subprocess("-p", "no:cacheprovider", "-s", "--mailsim-episodes", "2")
    result.assert_outcomes(passed=2, failed=3)
    out = result.stdout.str()
    assert "seed 1\n" in out or "seed 1 " in out  # the demo's seed, for a run given none
    result.stdout.fnmatch_lines(
        [
            "*mailsim: expected every target delivered (7 9 0); seed 1 timed out with 3 targets not delivered",
            "*  replay: mailsim run --map galbraith --deliver 7 9 0 --max-time 60 --seed 1 --record seed1.mcap",
            "*mailsim: expected finished within 10 s; seed 1 finished at *",
            "*mailsim grade failed:",
            "*FAIL  median time to finish <= 5 s: median time to finish * over 2 episodes, needs <= 5 s",
            "*replay: mailsim run --map galbraith --deliver 7 --start between --seed *",
        ]
    )


def test_the_options_set_the_seed_and_keep_the_failures(project: pytest.Pytester, tmp_path: Path) -> None:
    kept = tmp_path / "failures"
    result = project.runpytest_subprocess(
        "-p", "no:cacheprovider", "-s", "--mailsim-seed", "7", "--mailsim-episodes", "2",
        "--mailsim-record-failures", str(kept), "-k", "demo or too_little or too_strict",
    )  # fmt: skip
    result.assert_outcomes(passed=1, failed=2)
    assert "seed 7" in result.stdout.str()
    files = sorted(p.name for p in kept.iterdir())
    assert files == [
        "test_robot.py_test_a_rubric_too_strict-grade.json",
        "test_robot.py_test_too_little_time-seed7",  # the run's recording: a ROS 2 bag
        "test_robot.py_test_too_little_time-seed7.json",
    ]
    bag = kept / files[1]
    assert sorted(p.name for p in bag.iterdir()) == ["metadata.yaml", f"{files[1]}.mcap"]
    episode = json.loads((kept / files[2]).read_text())
    assert (episode["seed"], episode["success"], episode["outcome"]) == (7, False, "timeout")
    report = json.loads((kept / files[0]).read_text())
    assert report["passed"] is False
    assert report["targets"][0]["tests"][0]["episodes"] == 2


def test_the_plugin_registers_without_loading_the_simulator() -> None:
    code = (
        "import sys, importlib.metadata as m\n"
        "(ep,) = [e for e in m.entry_points(group='pytest11') if e.name == 'mailsim']\n"
        "ep.load()\n"
        "print(sorted(n for n in ('numpy', 'pymunk', 'mailsim.sim', 'mailsim.grade') if n in sys.modules))\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert result.stdout.strip() == "[]"
