"""``mailsim sweep`` end to end: same table everywhere, nothing lost, errors recorded, bad input refused."""

from __future__ import annotations

import contextlib
import csv
import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
from support import GALBRAITH, CliResult

from mailsim import camera
from mailsim.sweep import backends, run_sweep
from mailsim.sweep.grid import parse_vary
from mailsim.sweep.table import TableFile
from mailsim.world.mapspec import load_map

Cli = Callable[..., CliResult]

DEMO = ("--map", GALBRAITH, "--deliver", "7", "9", "0")
GRID = ("--vary", "camera.rgb_noise=2,30")
"""Two cells: the default noise, where the demo succeeds, and heavy colour noise, where it fails."""
QUICK = ("--max-time", "5")
"""Episodes of 250 steps, for tests that only need rows."""


def read_table(path: Path) -> list[dict[str, Any]]:
    if path.suffix == ".csv":
        with path.open(newline="", encoding="utf-8") as f:
            return list(csv.DictReader(f))
    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines()]


def without_wall_time(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in row.items() if k != "wall_time_s"} for row in rows]


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The grid's table from one in-process worker, the yardstick of every other run."""
    out = tmp_path_factory.mktemp("reference") / "table.csv"
    run_sweep(
        map_path=GALBRAITH, targets=(7, 9, 0), episodes=4, vary=["camera.rgb_noise=2,30"], seed=11, out=out, workers=1
    )
    return out


# --- same answers everywhere ------------------------------------------------------------------------------


def test_reference_table_has_every_episode_once_in_order(reference: Path) -> None:
    rows = read_table(reference)
    assert [(r["cell"], r["episode"]) for r in rows] == [(str(c), str(e)) for c in range(2) for e in range(4)]
    assert [r["camera.rgb_noise"] for r in rows] == ["2.0"] * 4 + ["30.0"] * 4
    assert [r["outcome"] for r in rows[:4]] == ["success", "success", "wrong_delivery", "success"]
    assert {r["outcome"] for r in rows[4:]} <= {"wrong_delivery", "left_map", "missed", "timeout"}
    assert all(r["error"] == "" for r in rows)
    assert len({r["seed"] for r in rows}) == 8


def test_two_workers_give_the_same_table(cli: Cli, tmp_path: Path, reference: Path) -> None:
    out = tmp_path / "two.csv"
    result = cli("sweep", *DEMO, *GRID, "--episodes", "4", "--seed", "11", "--workers", "2", "--out", out, "-q")
    assert result.code == 0, result.err
    assert without_wall_time(read_table(out)) == without_wall_time(read_table(reference))


def test_dask_local_cluster_gives_the_same_table(cli: Cli, tmp_path: Path, reference: Path) -> None:
    pytest.importorskip("distributed")
    out = tmp_path / "dask.jsonl"  # and JSON Lines holds the same rows as CSV
    with socket.socket() as taken:  # Dask's dashboard port held, as another cluster on the machine holds it
        with contextlib.suppress(OSError):  # (held already)
            taken.bind(("127.0.0.1", 8787))
            taken.listen()
        result = cli(
            "sweep", *DEMO, *GRID, "--episodes", "4", "--seed", "11", "--backend", "dask", "--workers", "2",
            "--out", out, "-q",
        )  # fmt: skip
    assert result.code == 0, result.err
    grid = parse_vary(["camera.rgb_noise=2,30"])
    assert without_wall_time(read_table(out)) == without_wall_time(list(TableFile(reference, grid).rows()))
    assert [r["seed"] for r in read_table(out)] == [int(r["seed"]) for r in read_table(reference)]


@pytest.mark.parametrize(
    "where",
    [["--workers", "1", "--batch", "1"], ["--workers", "1", "--batch", "7"], ["--workers", "1", "--batch", "64"],
     ["--workers", "2", "--batch", "7"], ["--backend", "dask", "--workers", "2", "--batch", "64"]],
    ids=["batch1", "batch7", "batch64", "pool-batch7", "dask-batch64"],
)  # fmt: skip
def test_every_batch_size_gives_the_same_table(cli: Cli, tmp_path: Path, reference: Path, where: list[str]) -> None:
    out = tmp_path / "batched.csv"
    result = cli("sweep", *DEMO, *GRID, "--episodes", "4", "--seed", "11", *where, "--out", out, "-q")
    assert result.code == 0, result.err
    assert without_wall_time(read_table(out)) == without_wall_time(read_table(reference))


def test_the_numpy_gather_gives_the_same_table_alone_and_batched(
    cli: Cli, tmp_path: Path, reference: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Where the compiled gather is not built, episodes gather with numpy: alone, and batched as one
    # stacked gather and one product (camera.read_together). Both give the reference's table.
    monkeypatch.setattr(camera, "_footprint_sums", None)
    for batch in ("1", "7"):
        out = tmp_path / f"numpy{batch}.csv"
        result = cli("sweep", *DEMO, *GRID, "--episodes", "4", "--seed", "11", "--workers", "1", "--batch", batch,
                     "--out", out, "-q")  # fmt: skip
        assert result.code == 0, result.err
        assert without_wall_time(read_table(out)) == without_wall_time(read_table(reference))


def test_a_cell_does_not_depend_on_the_other_cells(cli: Cli, tmp_path: Path, reference: Path) -> None:
    out = tmp_path / "one.csv"
    # the same first cell, alone, with a different second value: its episodes are unchanged
    assert cli("sweep", *DEMO, "--vary", "camera.rgb_noise=2,5", "--episodes", "1", "--seed", "11",
               "--workers", "1", "--out", out, "-q").code == 0  # fmt: skip
    assert without_wall_time(read_table(out))[0] == without_wall_time(read_table(reference))[0]


def test_a_row_replays_with_mailsim_run(cli: Cli, reference: Path) -> None:
    row = read_table(reference)[5]
    result = cli(
        "run", *DEMO, "--start", "random", "--set", f"camera.rgb_noise={row['camera.rgb_noise']}",
        "--seed", row["seed"], "--json", "-q",
    )  # fmt: skip
    run = json.loads(result.out)
    assert run["outcome"] == row["outcome"]
    assert run["sim_time_s"] == float(row["sim_time_s"])
    assert (run["delivered_correct"], run["delivered_wrong"], run["missed"]) == (
        int(row["correct"]), int(row["wrong"]), int(row["missed"]),
    )  # fmt: skip
    assert (run["measurements"], run["measurements_correct"]) == (
        int(row["measurements"]), int(row["measurements_correct"]),
    )  # fmt: skip


def test_json_summary(cli: Cli, tmp_path: Path, reference: Path) -> None:
    out = tmp_path / "t.csv"
    out.write_bytes(reference.read_bytes())
    Path(f"{out}.spec.json").write_bytes(Path(f"{reference}.spec.json").read_bytes())
    result = cli("sweep", *DEMO, *GRID, "--episodes", "4", "--seed", "11", "--out", out, "--resume", "--json", "-q")
    assert result.code == 0, result.err
    doc = json.loads(result.out)
    assert (doc["episodes"], doc["ran"], doc["resumed"], doc["errors"], doc["complete"]) == (8, 0, 8, 0, True)
    assert doc["spec"]["vary"] == {"camera.rgb_noise": [2.0, 30.0]}
    assert doc["spec"]["seed"] == 11
    first, second = doc["cells"]
    assert first["values"] == {"camera.rgb_noise": 2.0}
    assert (first["episodes"], first["successes"], first["success_rate"], first["wrong_rate"]) == (4, 3, 0.75, 0.25)
    assert first["success_ci95"] == pytest.approx([0.300642, 0.954413], abs=1e-6)
    assert first["outcomes"] == {"success": 3, "wrong_delivery": 1}
    assert first["sim_time_mean_s"] > 0
    assert second["success_rate"] < 1
    assert first["reproduce"].endswith("--start random --set camera.rgb_noise=2.0 --seed SEED")


def test_table_summary_on_stdout(cli: Cli, tmp_path: Path) -> None:
    result = cli(
        "sweep", *DEMO, *QUICK, "--episodes", "2", "--seed", "1", "--workers", "1", "--out", tmp_path / "t.csv"
    )
    assert result.code == 0, result.err
    lines = result.out.splitlines()
    assert lines[0].split() == ["cell", "episodes", "errors", "success", "95%", "CI", "wrong", "t", "mean", "(s)",
                                "t", "p95", "(s)"]  # fmt: skip
    assert lines[1].split()[:4] == ["0", "2", "0", "0.0%"]
    assert "2 episodes in 1 cell, complete: 2 run now" in result.out
    bar, *_ = result.err.splitlines()  # the progress bar: count, rate, ETA and errors
    assert re.fullmatch(r"sweep \S+ 2/2 [0-9.]+ ep/s \S+ ETA \S+ 0 errors", bar), bar
    quiet = cli(
        "sweep", *DEMO, *QUICK, "--episodes", "2", "--seed", "1", "--workers", "1", "--out", tmp_path / "q.csv", "-q"
    )
    assert "ep/s" not in quiet.err


# --- nothing lost -----------------------------------------------------------------------------------------


@pytest.fixture
def session_kill() -> Iterator[list[subprocess.Popen[bytes]]]:
    """Processes started in their own session; whatever is left of them is killed at the end."""
    started: list[subprocess.Popen[bytes]] = []
    yield started
    for proc in started:
        if proc.poll() is None:
            proc.kill()
        proc.communicate(timeout=30)  # also waits for the pool's processes, which hold the pipe
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)


def _default_stop_signals() -> None:
    """Start the sweep with Ctrl-C and SIGTERM at their defaults, as a shell starts a command: an ignored
    signal is inherited, and a Python started with SIGINT ignored keeps ignoring it."""
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, signal.SIG_DFL)


def start_sweep(args: list[str | Path], started: list[subprocess.Popen[bytes]]) -> subprocess.Popen[bytes]:
    proc = subprocess.Popen(
        [sys.executable, "-m", "mailsim", "sweep", *map(str, args)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,
        preexec_fn=_default_stop_signals,
    )
    started.append(proc)
    return proc


def wait_for_rows(path: Path, rows: int, proc: subprocess.Popen[bytes], timeout: float = 60) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if path.exists() and path.read_bytes().count(b"\n") >= rows + 1:  # + the header
            return
        assert proc.poll() is None, "the sweep ended before it could be interrupted"
        time.sleep(0.02)
    raise AssertionError(f"fewer than {rows} rows in {path} after {timeout} s")


def test_kill_9_then_resume_runs_only_the_missing_episodes(
    cli: Cli, tmp_path: Path, reference: Path, session_kill: list[subprocess.Popen[bytes]]
) -> None:
    out = tmp_path / "killed.csv"
    args: list[str | Path] = [*DEMO, *GRID, "--episodes", "4", "--seed", "11", "--out", out]
    proc = start_sweep([*args, "--workers", "2", "--batch", "1"], session_kill)  # rows one by one
    wait_for_rows(out, 3, proc)
    proc.kill()
    proc.communicate(timeout=30)  # returns once the orphaned pool processes have exited too
    before = read_table(out)
    assert 3 <= len(before) < 8
    assert not json.loads(Path(f"{out}.spec.json").read_text())["complete"]
    with out.open("a", encoding="utf-8") as f:  # as if the kill had cut a row in half
        f.write("30.0,1,3,12345,fal")

    result = cli("sweep", *args, "--resume", "--workers", "1", "--json", "-q")
    assert result.code == 0, result.err
    doc = json.loads(result.out)
    assert doc["resumed"] == len(before)
    assert doc["ran"] == 8 - len(before)
    rows = read_table(out)
    assert [(r["cell"], r["episode"]) for r in rows] == [(str(c), str(e)) for c in range(2) for e in range(4)]
    assert without_wall_time(rows) == without_wall_time(read_table(reference))
    assert json.loads(Path(f"{out}.spec.json").read_text())["complete"]


KILLER = """\
import os
from mailsim import SeedController

RUN = [0]


class Killer(SeedController):
    \"\"\"The seed controller, which ends its worker's process in its second episode while KILL is set.\"\"\"

    def reset(self, ctx):
        super().reset(ctx)
        RUN[0] += 1

    def act(self, reading, t):
        if RUN[0] == 2 and t > 1 and os.environ.get("KILL"):
            os._exit(9)
        return super().act(reading, t)
"""


@pytest.mark.parametrize("backend", [["--workers", "2"], ["--backend", "dask", "--workers", "2"]], ids=["pool", "dask"])
def test_a_worker_process_that_dies_stops_the_sweep_with_exit_3_and_a_resume_hint(
    cli: Cli, tmp_path: Path, reference: Path, monkeypatch: pytest.MonkeyPatch, backend: list[str]
) -> None:
    module = tmp_path / "killer.py"
    module.write_text(KILLER, encoding="utf-8")
    out = tmp_path / "died.csv"
    args: list[str | Path] = [*DEMO, *GRID, "--episodes", "4", "--seed", "11", "--out", out, *backend]
    args += ["--controller", f"{module}:Killer"]
    monkeypatch.setenv("KILL", "1")  # the workers' processes inherit it
    result = cli("sweep", *args)
    assert result.code == 3
    assert "Traceback" not in result.err
    last = result.err.strip().splitlines()[-1]
    found = re.fullmatch(
        r"mailsim: error: (?:a (?:worker process|Dask worker) died while running|the Dask cluster dropped) "
        r"episodes \(cell \d, episode \d\).*; "
        rf"(\d) of 8 episodes are in {re.escape(str(out))}: run the same command with --resume to finish it "
        r"\(exit status 3\)",
        last,
    )
    assert found, last
    assert len(read_table(out)) == int(found[1])  # the table holds what it says, and the spec says unfinished
    assert not json.loads(Path(f"{out}.spec.json").read_text())["complete"]
    monkeypatch.delenv("KILL")
    assert cli("sweep", *args, "--resume", "-q").code == 0
    assert without_wall_time(read_table(out)) == without_wall_time(read_table(reference))


def test_a_worker_that_dies_while_rows_are_written_stops_the_sweep_the_same_way(
    cli: Cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from mailsim.sweep import table

    module = tmp_path / "killer.py"
    module.write_text(KILLER, encoding="utf-8")
    out = tmp_path / "died.csv"
    write = table.RowWriter.write

    def slow_write(self: table.RowWriter, row: dict[str, Any]) -> None:  # a slow disk: the pool breaks meanwhile
        time.sleep(0.5)
        write(self, row)

    monkeypatch.setattr(table.RowWriter, "write", slow_write)
    monkeypatch.setenv("KILL", "1")
    args = [*DEMO, *GRID, "--episodes", "4", "--seed", "11", "--out", out, "--workers", "2", "--batch", "1"]
    result = cli("sweep", *args, "--controller", f"{module}:Killer", "-q")
    assert result.code == 3, result.err
    assert "Traceback" not in result.err
    assert (
        result.err.strip()
        .splitlines()[-1]
        .endswith(f"episodes are in {out}: run the same command with --resume to finish it (exit status 3)")
    )


@pytest.mark.parametrize("workers", ["1", "2"])
def test_ctrl_c_exits_130_with_a_resume_hint(
    cli: Cli, tmp_path: Path, reference: Path, session_kill: list[subprocess.Popen[bytes]], workers: str
) -> None:
    out = tmp_path / "interrupted.csv"
    # One episode at a time: a batch holding all eight would finish them together, before the signal.
    args: list[str | Path] = [*DEMO, *GRID, "--episodes", "4", "--seed", "11", "--out", out, "--workers", workers]
    proc = start_sweep([*args, "--batch", "1"], session_kill)
    wait_for_rows(out, 2, proc)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130
    assert "Traceback" not in err.decode()  # neither from the parent nor from a pool process
    last = err.decode().strip().splitlines()[-1]
    assert last.startswith("mailsim: interrupted: ")
    assert last.endswith(f"episodes are in {out}; run the same command with --resume to finish it")
    assert cli("sweep", *args, "--resume", "-q").code == 0
    assert without_wall_time(read_table(out)) == without_wall_time(read_table(reference))


@pytest.mark.parametrize("backend", [["--workers", "2"], ["--backend", "dask", "--workers", "2"]], ids=["pool", "dask"])
def test_sigterm_to_the_process_group_stops_like_ctrl_c(
    cli: Cli, tmp_path: Path, reference: Path, session_kill: list[subprocess.Popen[bytes]], backend: list[str]
) -> None:
    """``timeout`` and batch schedulers signal the whole process group, workers included."""
    out = tmp_path / "terminated.csv"
    args: list[str | Path] = [*DEMO, *GRID, "--episodes", "4", "--seed", "11", "--out", out, *backend]
    proc = start_sweep(args, session_kill)
    wait_for_rows(out, 2, proc, timeout=120)
    os.killpg(proc.pid, signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    text = err.decode()
    assert proc.returncode == 128 + signal.SIGTERM, text
    assert "Traceback" not in text
    assert "resource_tracker" not in text
    assert "leaked" not in text
    last = text.strip().splitlines()[-1]
    assert last.startswith("mailsim: interrupted: ")
    assert last.endswith(f"episodes are in {out}; run the same command with --resume to finish it")
    assert cli("sweep", *args[:-2], "--workers", "1", "--resume", "-q").code == 0
    assert without_wall_time(read_table(out)) == without_wall_time(read_table(reference))


Options = dict[str, list[str]]


def flatten(options: Options) -> list[str]:
    return [a for flag, values in options.items() for a in (flag, *values)]


SPEC_BASE: Options = {"--deliver": ["7", "9", "0"], "--episodes": ["2"], "--seed": ["1"], "--max-time": ["5"]}
SPEC_CHANGES: list[tuple[Options, str]] = [
    ({"--episodes": ["1"]}, "episodes was 2, now 1"),
    ({"--seed": ["2"]}, "seed was 1, now 2"),
    ({"--deliver": ["7", "9"]}, "deliver was [7,9,0], now [7,9]"),
    ({"--vary": ["camera.rgb_noise=2,4"]}, 'vary was {}, now {"camera.rgb_noise":[2.0,4.0]}'),
    # of a list too long to show whole, the first entry that differs
    ({"--set": ["camera.line_noise=3"]}, 'settings[1] was ["sim.max_time",5.0], now ["camera.line_noise",3.0]'),
    ({"--noise": ["harsh"]}, 'settings[0] was ["start.at","random"], now ["camera.rgb_noise",3.0]'),
    ({"--max-time": ["6"]}, 'settings was [["start.at","random"],["sim.max_time",5.0]], now [["start.at"'),
    ({"--controller": ["mailsim.control.seed:SeedController"]}, 'controller.spec was "seed", now "mailsim.contr'),
]


@pytest.mark.parametrize(("change", "what"), SPEC_CHANGES, ids=[next(iter(c)) for c, _ in SPEC_CHANGES])
def test_resume_refuses_a_different_spec(cli: Cli, tmp_path: Path, change: Options, what: str) -> None:
    out = tmp_path / "t.csv"
    common = ["--map", str(GALBRAITH), "--out", str(out), "--workers", "1", "-q"]
    assert cli("sweep", *common, *flatten(SPEC_BASE)).code == 0
    content = out.read_bytes()
    result = cli("sweep", *common, *flatten({**SPEC_BASE, **change}), "--resume")
    assert result.code == 2
    assert result.err.startswith(f"mailsim: error: --resume: {out} was started by a different sweep: {what}")
    assert result.err.endswith(f"or remove {out} and t.csv.spec.json to start over\n")
    assert len(result.err.splitlines()) == 1
    assert out.read_bytes() == content


def test_resume_with_more_episodes_extends_a_finished_sweep(cli: Cli, tmp_path: Path, reference: Path) -> None:
    out = tmp_path / "grown.csv"
    first = [*DEMO, *GRID, "--seed", "11", "--workers", "1", "--out", out, "-q"]
    assert cli("sweep", *first, "--episodes", "2").code == 0
    grown = cli("sweep", *first, "--episodes", "4", "--resume", "--json")
    assert grown.code == 0, grown.err
    doc = json.loads(grown.out)
    assert (doc["ran"], doc["resumed"], doc["complete"], doc["spec"]["episodes"]) == (4, 4, True, 4)
    assert without_wall_time(read_table(out)) == without_wall_time(read_table(reference))
    assert json.loads(Path(f"{out}.spec.json").read_text())["spec"]["episodes"] == 4


def test_resume_refuses_a_changed_map(cli: Cli, tmp_path: Path) -> None:
    map_path = tmp_path / "map.yaml"
    map_path.write_text(GALBRAITH.read_text(encoding="utf-8"), encoding="utf-8")
    args = ["--map", map_path, "--deliver", "7", "--episodes", "1", "--seed", "1", *QUICK, "--out", tmp_path / "t.csv"]
    assert cli("sweep", *args, "-q").code == 0
    map_path.write_text(map_path.read_text(encoding="utf-8") + "# edited\n", encoding="utf-8")
    result = cli("sweep", *args, "--resume", "-q")
    assert result.code == 2
    assert "was started by a different sweep: map.sha256 was " in result.err


def test_a_varied_planner_of_a_controller_that_does_not_read_it_is_warned_of(cli: Cli, tmp_path: Path) -> None:
    module = tmp_path / "stands.py"
    module.write_text(
        "from mailsim.messages import Action\nclass Stands:\n    def reset(self, ctx): pass\n"
        "    def act(self, reading, t): return Action(0.0, 0.0)\n",
        encoding="utf-8",
    )
    args = ["--map", GALBRAITH, "--deliver", "7", "--episodes", "1", "--seed", "1", *QUICK, "--workers", "1"]
    result = cli("sweep", *args, "--controller", f"{module}:Stands", "--vary", "controller.planner=loop,expected",
                 "--out", tmp_path / "t.csv", "-q")  # fmt: skip
    assert result.code == 0, result.err
    assert f"mailsim: warning: controller '{module}:Stands' does not read controller.planner" in result.err
    seed = cli("sweep", *args, "--vary", "controller.planner=loop,expected", "--out", tmp_path / "s.csv", "-q")
    assert "does not read controller.planner" not in seed.err


def test_resume_refuses_a_row_whose_seed_is_not_the_sweep_s(cli: Cli, tmp_path: Path) -> None:
    out = tmp_path / "t.csv"
    args = ["--map", GALBRAITH, "--deliver", "7", "--seed", "1", *QUICK, "--workers", "1", "--out", out, "-q"]
    assert cli("sweep", *args, "--episodes", "2").code == 0
    rows = read_table(out)
    text = out.read_text(encoding="utf-8")
    out.write_text(text.replace(str(rows[1]["seed"]), "123"), encoding="utf-8")
    result = cli("sweep", *args, "--episodes", "3", "--resume")
    assert result.code == 2
    assert f"row (cell 0, episode 1) has seed 123, not this sweep's {rows[1]['seed']}" in result.err


def test_resume_refuses_a_changed_planner_file(cli: Cli, tmp_path: Path) -> None:
    planner = tmp_path / "closest.py"
    planner.write_text((Path(__file__).parent.parent / "examples" / "closest_target.py").read_text(encoding="utf-8"))
    args = ["--map", GALBRAITH, "--deliver", "7", "--seed", "1", *QUICK, "--workers", "1", "--out", tmp_path / "t.csv"]
    args += ["--vary", f"controller.planner=loop,{planner}:ClosestTarget"]
    assert cli("sweep", *args, "--episodes", "1", "-q").code == 0
    planner.write_text(planner.read_text(encoding="utf-8") + "# edited\n", encoding="utf-8")
    result = cli("sweep", *args, "--episodes", "2", "--resume", "-q")
    assert result.code == 2
    assert f"was started by a different sweep: planners.{planner}:ClosestTarget was " in result.err


def test_resume_of_a_drawn_seed_uses_the_recorded_one(cli: Cli, tmp_path: Path) -> None:
    out = tmp_path / "t.jsonl"
    args = [*DEMO, *QUICK, "--episodes", "2", "--out", out, "--workers", "1"]
    first = cli("sweep", *args, "--json", "-q")
    assert first.code == 0
    seed = json.loads(first.out)["spec"]["seed"]
    assert f"mailsim: seed {seed} (pass --seed {seed} to run this sweep again)" in first.err
    again = cli("sweep", *args, "--resume", "--json", "-q")
    assert json.loads(again.out)["spec"]["seed"] == seed


# --- errors in episodes -----------------------------------------------------------------------------------

FLAKY = """\
from mailsim.control.seed import SeedController


class Flaky(SeedController):
    \"\"\"The seed controller, except that about half its episodes crash after a second.\"\"\"

    def reset(self, ctx):
        super().reset(ctx)
        self.crash = ctx.rng.random() < 0.5

    def act(self, reading, t):
        if self.crash and t >= 1.0:
            raise RuntimeError("flaky controller gave up\\nat t = 1 s")
        return super().act(reading, t)
"""


@pytest.mark.parametrize("workers", ["1", "2"])
def test_a_crashing_controller_makes_error_rows_and_the_sweep_goes_on(cli: Cli, tmp_path: Path, workers: str) -> None:
    module = tmp_path / "flaky.py"
    module.write_text(FLAKY, encoding="utf-8")
    out = tmp_path / "t.csv"
    result = cli(
        "sweep", *DEMO, *QUICK, "--episodes", "8", "--seed", "5", "--controller", f"{module}:Flaky",
        "--workers", workers, "--out", out, "--json", "-q",
    )  # fmt: skip
    assert result.code == 0, result.err
    rows = read_table(out)
    assert len(rows) == 8
    errors = [r for r in rows if r["error"]]
    assert 0 < len(errors) < 8
    assert {r["error"] for r in errors} == {"RuntimeError: flaky controller gave up at t = 1 s"}
    assert {r["outcome"] for r in errors} == {"error"}
    assert all(r["sim_time_s"] == "" and r["success"] == "false" for r in errors)
    assert all(r["outcome"] == "timeout" for r in rows if not r["error"])
    doc = json.loads(result.out)
    assert doc["errors"] == len(errors)
    assert doc["cells"][0]["errors"] == len(errors)
    assert doc["cells"][0]["n"] == 8 - len(errors)
    crashed = (
        "1 episode crashed; its message is"
        if len(errors) == 1
        else f"{len(errors)} episodes crashed; their messages are"
    )
    assert f"mailsim: warning: {crashed} in the error column of" in result.err


CONTRACT_BREAKER = """\
from mailsim.control.seed import SeedController


class Breaks(SeedController):
    \"\"\"The seed controller, except that about half its episodes return a tuple after a second.\"\"\"

    def reset(self, ctx):
        super().reset(ctx)
        self.breaks = ctx.rng.random() < 0.5
        print("episode begins")

    def act(self, reading, t):
        if self.breaks and t >= 1.0:
            return (0.1, 0.0)
        return super().act(reading, t)
"""


@pytest.mark.parametrize(("workers", "batch"), [("1", "1"), ("1", "3"), ("2", "1")])
def test_an_action_that_breaks_the_contract_is_an_error_row(cli: Cli, tmp_path: Path, workers: str, batch: str) -> None:
    module = tmp_path / "breaks.py"
    module.write_text(CONTRACT_BREAKER, encoding="utf-8")
    out = tmp_path / "t.csv"
    result = cli(
        "sweep", *DEMO, *QUICK, "--episodes", "6", "--seed", "5", "--controller", f"{module}:Breaks",
        "--workers", workers, "--batch", batch, "--out", out, "--json", "-q",
    )  # fmt: skip
    assert result.code == 0, result.err
    assert json.loads(result.out)["complete"] is True  # what the controller printed went to stderr
    if workers == "1":  # (a pool's workers write to the process's own stderr, not this test's)
        assert "episode begins" in result.err
    rows = read_table(out)
    errors = [r for r in rows if r["error"]]
    assert len(rows) == 6
    assert 0 < len(errors) < 6
    assert {r["error"].split(": act(")[0] for r in errors} == {f"ContractError: controller '{module}:Breaks'"}


@pytest.mark.parametrize("backend", [["--workers", "2"], ["--backend", "dask", "--workers", "1"]], ids=["pool", "dask"])
def test_what_a_worker_s_controller_prints_stays_off_the_json(tmp_path: Path, backend: list[str]) -> None:
    if "dask" in backend:
        pytest.importorskip("distributed")
    module = tmp_path / "breaks.py"
    module.write_text(CONTRACT_BREAKER, encoding="utf-8")
    args = [*DEMO, *QUICK, "--episodes", "2", "--seed", "5", "--controller", f"{module}:Breaks", *backend]
    args += ["--out", tmp_path / "t.csv", "--json", "-q"]
    # a process of its own: a worker writes to the descriptors it inherited, which only a real process has
    proc = subprocess.run([sys.executable, "-m", "mailsim", "sweep", *map(str, args)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["complete"] is True
    assert "episode begins" in proc.stderr


# --- bad input --------------------------------------------------------------------------------------------

BAD_INPUT: list[tuple[Options, str]] = [
    (
        {"--vary": ["camera.rgb_nois=2,4"]},
        "mailsim: error: --vary camera.rgb_nois=2,4: unknown key 'camera.rgb_nois'. Did you mean 'camera.rgb_noise'?",
    ),
    (
        {"--vary": ["camera.rgb_noise=2,lots"]},
        "mailsim: error: --vary camera.rgb_noise: expected a number >= 0; got 'lots'",
    ),
    (
        {"--vary": ["camera.rgb_noise="]},
        "mailsim: error: --vary camera.rgb_noise=: expected at least one value after '=', e.g. camera.rgb_noise=2,4",
    ),
    (
        {"--vary": ["camera.rgb_noise=2", "--vary", "camera.rgb_noise=4"]},
        "mailsim: error: --vary camera.rgb_noise: key given twice; list all its values in one --vary",
    ),
    (
        {"--vary": ["start.at=1,11"]},
        "mailsim: error: --vary: start.at: expected a position in [0, 11) office units of {map}, 'random' or "
        "'between'; got 11",
    ),
    (
        {"--vary": ["camera.rgb_noise=2,4"], "--set": ["camera.rgb_noise=3"]},
        "mailsim: error: --set camera.rgb_noise: also varied by --vary camera.rgb_noise; give it in one place",
    ),
    (
        {"--vary": ["controller.planner=loop,expected"], "--planner": ["likely"]},
        "mailsim: error: --planner: controller.planner is also varied by --vary controller.planner; "
        "give it in one place",
    ),
    ({"--set": ["camera.rgb_noise=-1"]}, "mailsim: error: --set: camera.rgb_noise: expected a number >= 0; got -1"),
    (
        {"--episodes": ["0"]},
        "mailsim sweep: error: Invalid value for '--episodes': 0 is not in the range x>=1. See 'mailsim sweep --help'.",
    ),
    (
        {"--out": ["{tmp}/t.txt"]},
        "mailsim: error: --out {tmp}/t.txt: unsupported extension '.txt'; expected .csv, .jsonl, .parquet",
    ),
    ({"--out": ["{tmp}/no/t.csv"]}, "mailsim: error: --out {tmp}/no/t.csv: folder '{tmp}/no' does not exist"),
    (
        {"--out": ["{tmp}/existing.csv"]},
        "mailsim: error: --out {tmp}/existing.csv: exists; pass --resume to continue it or remove it",
    ),
    (
        {"--resume": [], "--out": ["{tmp}/existing.csv"]},
        "mailsim: error: --resume: {tmp}/existing.csv has no existing.csv.spec.json beside it, so it cannot be "
        "matched to this sweep; remove {tmp}/existing.csv to start over",
    ),
    ({"--plot": ["{tmp}/p.jpg"]}, "mailsim: error: --plot {tmp}/p.jpg: unsupported extension '.jpg'; expected .png"),
    (
        {"--address": ["tcp://127.0.0.1:1"]},
        "mailsim: error: --address tcp://127.0.0.1:1: only used with --backend dask",
    ),
    (
        {"--controller": ["nope"]},
        "mailsim: error: --controller nope: unknown controller 'nope'. Known: seed; or give module:Class.",
    ),
    ({"--deliver": ["11"]}, "mailsim: error: --deliver 11: office 11 is not in {map} (its offices are 0-10)"),
    (
        {"--vary": ["controller.planner=loop,expectd"]},
        "mailsim: error: --vary: controller.planner: unknown planner 'expectd'. Did you mean 'expected'?",
    ),
]


@pytest.mark.parametrize(("change", "message"), BAD_INPUT, ids=[flatten(c)[1][:30] for c, _ in BAD_INPUT])
def test_bad_input_is_one_line_and_exit_2_before_any_episode(
    cli: Cli, tmp_path: Path, change: Options, message: str
) -> None:
    (tmp_path / "existing.csv").write_text("not mine\n", encoding="utf-8")
    options: Options = {"--deliver": ["7", "9", "0"], "--episodes": ["1"], "--out": ["{tmp}/t.csv"], **change}
    args = [a.replace("{tmp}", str(tmp_path)) for a in flatten(options)]
    before = sorted(p.name for p in tmp_path.iterdir())
    result = cli("sweep", "--map", GALBRAITH, *args)
    assert result.code == 2
    assert result.err == message.replace("{tmp}", str(tmp_path)).replace("{map}", load_map(GALBRAITH).shown) + "\n"
    assert result.out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # no file, not even a partial one


def test_missing_optional_extras_are_refused_before_any_episode(
    cli: Cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    args = [*DEMO, "--episodes", "1", "--out", tmp_path / "t.csv"]
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    result = cli("sweep", *args, "--plot", tmp_path / "p.png")
    assert (result.code, result.err) == (
        2, "mailsim: error: --plot: needs matplotlib, which is not installed; pip install 'mailsim[plot]'\n",
    )  # fmt: skip
    monkeypatch.setitem(sys.modules, "distributed", None)
    result = cli("sweep", *args, "--backend", "dask")
    assert result.code == 2
    assert result.err == (
        "mailsim: error: --backend dask: needs dask.distributed, which is not installed; pip install 'mailsim[dask]'\n"
    )
    monkeypatch.setitem(sys.modules, "pyarrow", None)
    result = cli("sweep", *DEMO, "--episodes", "1", "--out", tmp_path / "t.parquet")
    assert (result.code, result.err) == (
        2,
        f"mailsim: error: --out {tmp_path}/t.parquet: Parquet output needs pyarrow "
        "(pip install 'mailsim[parquet]'); or use .csv or .jsonl\n",
    )  # fmt: skip
    assert list(tmp_path.iterdir()) == []


def test_unreachable_dask_scheduler_leaves_no_table(cli: Cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("distributed")
    monkeypatch.setattr(backends, "CONNECT_TIMEOUT_S", 0.5)
    out = tmp_path / "t.csv"
    result = cli("sweep", *DEMO, "--episodes", "1", "--out", out, "--backend", "dask", "--address", "tcp://127.0.0.1:9")
    assert result.code == 2
    assert result.err.startswith("mailsim: error: --address tcp://127.0.0.1:9: cannot reach a Dask scheduler there:")
    assert len(result.err.splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_a_malformed_dask_address_is_one_line_and_leaves_no_table(cli: Cli, tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    out = tmp_path / "t.csv"
    result = cli("sweep", *DEMO, "--episodes", "1", "--out", out, "--backend", "dask", "--address", "notaurl")
    assert result.code == 2
    assert result.err.startswith(
        "mailsim: error: --address notaurl: expected a Dask scheduler address such as tcp://host:8786"
    )
    assert len(result.err.splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


# --- plot -------------------------------------------------------------------------------------------------


def test_plot_has_one_panel_per_varied_key(tmp_path: Path) -> None:
    from PIL import Image

    png = tmp_path / "sweep.png"
    result = run_sweep(
        map_path=GALBRAITH,
        targets=(7,),
        episodes=2,
        vary=["camera.rgb_noise=2,8", "start.at=random,3.5"],
        max_time=5,
        seed=1,
        workers=1,
        out=tmp_path / "t.csv",
        plot=png,
    )
    assert result.plot_panels == ("camera.rgb_noise", "start.at")
    with Image.open(png) as image:
        assert image.format == "PNG"
        assert image.size[0] == 840  # two panels of 4.2 in at 100 dpi
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_the_plots_title_says_the_noise_and_what_every_cell_runs_with(tmp_path: Path, write_map: Any) -> None:
    from mailsim.sweep.plan import prepare

    race = {"targets": (7,), "episodes": 2, "out": tmp_path / "t.csv", "vary": ["controller.planner=loop,expected"]}
    head = "deliver 7, 2 episodes per cell"
    assert prepare(map_path="galbraith", **race).title() == f"galbraith: {head}, noise default"
    given = prepare(map_path="galbraith", **race, noise="seed", sets=["camera.rgb_noise=3"], max_time=400)
    assert given.title() == f"galbraith: {head}, noise seed\n--set camera.rgb_noise=3 --max-time 400.0"
    noisy = write_map(GALBRAITH.read_text(encoding="utf-8") + "  camera: {rgb_noise: 2}\n", "noisy.yaml")
    assert prepare(map_path=noisy, **race).title() == f"noisy.yaml: {head}, noise the map's"


def test_plot_through_the_cli(cli: Cli, tmp_path: Path) -> None:
    png = tmp_path / "sweep.png"
    result = cli("sweep", *DEMO, *QUICK, "--episodes", "1", "--workers", "1", "--out", tmp_path / "t.csv",
                 "--plot", png, "-q")  # fmt: skip
    assert result.code == 0, result.err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_summary_counts_in_words(cli: Cli, tmp_path: Path) -> None:
    crash = tmp_path / "crash.py"
    crash.write_text("class Crash:\n    def reset(self, ctx): pass\n    def act(self, reading, t): raise ValueError\n")
    args = ("--episodes", "1", "--seed", "1", "--workers", "1", "--out", tmp_path / "t.csv", "-q")
    result = cli("sweep", *DEMO, *QUICK, *args, "--controller", f"{crash}:Crash")
    assert result.code == 0, result.err
    assert result.out.splitlines()[-1].startswith("1 episode in 1 cell, complete: 1 run now, 0 already in ")
    assert ", 1 error, " in result.out
    assert "mailsim: warning: 1 episode crashed; its message is in the error column" in result.err


def test_help_says_the_batch_default_and_where_batches_apply(cli: Cli, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COLUMNS", "200")
    said = " ".join(cli("sweep", "--help").out.split())
    assert "where the camera gathers with numpy (default 16; the compiled gather steps them one by one" in said
    assert "[default: 1]" not in said


def test_help_lists_the_options(cli: Cli) -> None:
    result = cli("sweep", "--help")
    assert result.code == 0
    for option in ("--vary", "--episodes", "--workers", "--resume", "--backend", "--address", "--plot", "--out"):
        assert option in result.out
