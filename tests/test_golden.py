"""Results that must not change by a bit: run JSON and a sweep table, compared with stored copies.

The stored files were written by ``mailsim run --json``, ``mailsim ros --json`` and ``mailsim sweep`` (wall
times and the version left out). A change that alters any number of an episode fails here; if the change is meant
to, regenerate the files with the commands below and say why in the commit.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Callable
from pathlib import Path

import pytest
from support import GALBRAITH, ROOT, CliResult

GOLDEN = Path(__file__).parent / "golden"

RUNS = {
    "run-demo-seed1.json": ["--deliver", "7", "9", "0", "--seed", "1"],
    "run-harsh-seed4.json": ["--deliver", "7", "9", "0", "--seed", "4", "--noise", "harsh", "--start", "random"],
    "run-eager-seed7.json": [
        "--deliver", "7", "9", "0", "--seed", "7", "--controller", "examples/eager_planner.py:EagerController"
    ],
}  # fmt: skip

ADDED = {"end_reason", "finish_time_s"}
"""Fields of ``run --json`` newer than the stored files."""


@pytest.mark.parametrize("name", RUNS)
def test_run_json_is_unchanged(name: str, cli: Callable[..., CliResult], monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)  # the stored JSON names the map and the controller file as given
    result = cli("run", "--map", "maps/galbraith.yaml", *RUNS[name], "--json", "-q")
    data = json.loads(result.out)
    del data["wall_time_s"], data["version"]
    golden = json.loads((GOLDEN / name).read_text(encoding="utf-8"))
    # The contract lists the fields a run's JSON holds "at least": fields added since the files were
    # stored are the ones named here, and every stored field is unchanged.
    assert set(data) - set(golden) == ADDED
    assert {key: data[key] for key in golden} == golden
    assert (data["end_reason"], data["finish_time_s"]) == ("done", golden["sim_time_s"])


ROS_RUNS = {
    "ros-node_2020.json": ["examples/ros/node_2020.py"],
    "ros-node_2021.json": ["examples/ros/node_2021.py"],
    "ros-node_2022.json": ["examples/ros/node_2022.py"],
    "ros-pair.json": ["examples/ros/pair_localizer.py", "examples/ros/pair_driver.py"],
}
"""The ROS 1 examples' runs of the demo (``mailsim ros NODE.py... --map galbraith --deliver 7 9 0 --seed 1 --json``)."""


@pytest.mark.xdist_group("ros")
@pytest.mark.parametrize("name", ROS_RUNS)
def test_a_ros_node_s_run_json_is_unchanged(
    name: str, cli: Callable[..., CliResult], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(ROOT)  # the stored JSON names the node files as given
    args = ["--map", "galbraith", "--deliver", "7", "9", "0", "--seed", "1", "--json", "-q"]
    result = cli("ros", *ROS_RUNS[name], *args)
    data = json.loads(result.out)
    del data["wall_time_s"], data["version"]
    assert data == json.loads((GOLDEN / name).read_text(encoding="utf-8"))


def test_a_sweep_table_is_unchanged(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    out = tmp_path / "sweep.csv"
    args = ["--deliver", "7", "9", "0", "--episodes", "4", "--seed", "11", "--vary", "camera.rgb_noise=0,3"]
    assert cli("sweep", "--map", GALBRAITH, *args, "--workers", "2", "--out", out, "-q").code == 0
    with out.open(newline="") as f:
        rows = [{**row, "wall_time_s": "0"} for row in csv.DictReader(f)]
    with (GOLDEN / "sweep-rgb-noise.csv").open(newline="") as f:
        assert rows == list(csv.DictReader(f))
