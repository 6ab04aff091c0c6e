"""The sweep's parts on their own: grid parsing, seeds, statistics, the table files, the spec check."""

from __future__ import annotations

import json
import math
import statistics
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mailsim.cli.common import cli_message
from mailsim.config import check_value, lookup, parse_setting
from mailsim.errors import ConfigError, OutputError
from mailsim.sweep.grid import Grid, format_value, parse_vary
from mailsim.sweep.plot import draw_panel
from mailsim.sweep.seeds import episode_seed, episode_sequence
from mailsim.sweep.spec import check_same
from mailsim.sweep.stats import CellStats, cell_stats, quantile, wilson
from mailsim.sweep.table import COLUMNS, TableFile

# --- grid -----------------------------------------------------------------------------------------------


def test_grid_is_the_cartesian_product_last_key_fastest() -> None:
    grid = parse_vary(["camera.rgb_noise=2,4,8", "start.at=random,0.5"])
    assert len(grid) == 6
    assert [grid.values(c) for c in range(6)] == [
        (2.0, "random"),
        (2.0, 0.5),
        (4.0, "random"),
        (4.0, 0.5),
        (8.0, "random"),
        (8.0, 0.5),
    ]
    assert [(s.key, s.value) for s in grid.settings(3)] == [("camera.rgb_noise", 4.0), ("start.at", 0.5)]


def test_no_vary_is_one_cell() -> None:
    grid = parse_vary([])
    assert len(grid) == 1
    assert grid.values(0) == ()
    assert grid.keys == ()


def test_vary_values_are_typed_by_the_config_module() -> None:
    grid = parse_vary(["localizer.forward=[0,0.05,0.95],[0,0.1,0.9]", "robot.max_accel=null,0.5"])
    assert grid.axes[0].values == ((0.0, 0.05, 0.95), (0.0, 0.1, 0.9))
    assert grid.axes[1].values == (None, 0.5)


@pytest.mark.parametrize(
    ("texts", "message"),
    [
        (
            ["camera.rgb_nois=1,2"],
            "--vary camera.rgb_nois=1,2: unknown key 'camera.rgb_nois'. Did you mean 'camera.rgb_noise'?",
        ),
        (["camera.rgb_noise=1,x"], "--vary camera.rgb_noise: expected a number >= 0; got 'x'"),
        (["camera.rgb_noise=1,-2"], "--vary camera.rgb_noise: expected a number >= 0; got -2"),
        (
            ["camera.rgb_noise="],
            "--vary camera.rgb_noise=: expected at least one value after '=', e.g. camera.rgb_noise=2,4",
        ),
        (
            ["camera.rgb_noise=1,,2"],
            "--vary camera.rgb_noise=1,,2: a value between commas is empty, e.g. camera.rgb_noise=2,4",
        ),
        (  # YAML's flow lists drop a trailing comma: a typo for 1,2 would run one cell
            ["camera.rgb_noise=1,"],
            "--vary camera.rgb_noise=1,: a value between commas is empty, e.g. camera.rgb_noise=2,4",
        ),
        (["camera.rgb_noise"], "--vary camera.rgb_noise: expected KEY=V1,V2,..., e.g. camera.rgb_noise=2,4,8"),
        (["camera.rgb_noise=1,2,1.0"], "--vary camera.rgb_noise: value 1.0 is listed twice"),
        (
            ["camera.rgb_noise=1", "camera.rgb_noise=2"],
            "--vary camera.rgb_noise: key given twice; list all its values in one --vary",
        ),
        (
            ["start.at=0.5,elsewhere"],
            "--vary start.at: expected a position >= 0 in office units, 'random' or 'between'; got 'elsewhere'",
        ),
    ],
)
def test_bad_vary_is_one_clear_line(texts: list[str], message: str) -> None:
    with pytest.raises(ConfigError) as info:
        parse_vary(texts)
    assert cli_message(info.value) == message


@given(st.lists(st.integers(1, 4), min_size=0, max_size=4))
def test_every_cell_is_one_combination(sizes: list[int]) -> None:
    texts = [
        f"camera.{key}={','.join(str(v) for v in range(n))}"
        for key, n in zip(("rgb_noise", "line_noise", "gain_noise", "patch_noise"), sizes, strict=False)
    ]
    grid = parse_vary(texts)
    combos = {grid.values(c) for c in range(len(grid))}
    assert len(combos) == len(grid) == math.prod(sizes)


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("camera.rgb_noise", 0.1),
        ("camera.rgb_noise", 2.0),
        ("camera.rgb_noise", 1e-05),
        ("camera.rgb_noise", 3e20),
        ("start.at", "random"),
        ("localizer.forward", (0.0, 0.05, 0.95)),
        ("robot.max_accel", None),
    ],
)
def test_format_value_reads_back_through_set(key: str, value: object) -> None:
    setting = parse_setting(f"{key}={format_value(value)}")
    assert check_value(lookup(key, "--set"), setting.value, "--set") == value


# --- seeds ----------------------------------------------------------------------------------------------


def test_seeds_are_spawned_per_cell_then_per_episode() -> None:
    child = np.random.SeedSequence(42).spawn(3)[1].spawn(4)[3]
    state = child.generate_state(2, dtype=np.uint32).tolist()
    assert episode_sequence(42, 1, 3).generate_state(2, dtype=np.uint32).tolist() == state
    assert episode_seed(42, 1, 3) == ((state[0] << 32) | state[1]) >> 1


def test_seeds_are_distinct_and_63_bit() -> None:
    seeds = {episode_seed(1, cell, episode) for cell in range(5) for episode in range(200)}
    assert len(seeds) == 1000
    assert all(0 <= s < 2**63 for s in seeds)


# --- stats ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("k", "n", "lo", "hi"),
    [
        # reference values: Wilson (1927) score interval, z = 1.95996 (as statsmodels' proportion_confint)
        (81, 100, 0.722212, 0.874852),
        (5, 10, 0.236593, 0.763407),
        (0, 10, 0.0, 0.277533),
        (10, 10, 0.722467, 1.0),
        (1, 1, 0.206549, 1.0),
        (95, 100, 0.888250, 0.978456),
    ],
)
def test_wilson_interval_known_values(k: int, n: int, lo: float, hi: float) -> None:
    got = wilson(k, n)
    assert got == pytest.approx((lo, hi), abs=1e-6)


@given(st.integers(0, 500).flatmap(lambda n: st.tuples(st.integers(0, n), st.just(n))))
def test_wilson_contains_the_estimate_and_stays_in_unit_interval(kn: tuple[int, int]) -> None:
    k, n = kn
    lo, hi = wilson(k, n)
    assert 0.0 <= lo <= hi <= 1.0
    if n:
        assert lo <= k / n <= hi


def test_wilson_refuses_impossible_counts() -> None:
    with pytest.raises(ValueError, match="successes must be in"):
        wilson(3, 2)


@given(st.lists(st.floats(0, 1e4), min_size=1, max_size=50), st.floats(0, 1))
def test_quantile_matches_numpy(values: list[float], q: float) -> None:
    assert quantile(values, q) == pytest.approx(float(np.quantile(values, q)), rel=1e-9, abs=1e-9)


def test_cell_stats_leave_errors_out_of_the_rates() -> None:
    row = {"success": True, "outcome": "success", "wrong": 0, "sim_time_s": 100.0, "error": ""}
    rows = [row, {**row, "sim_time_s": 300.0}, {**row, "success": False, "outcome": "wrong_delivery", "wrong": 2}]
    rows.append({"success": False, "outcome": "error", "wrong": None, "sim_time_s": None, "error": "boom"})
    s = cell_stats(rows)
    assert (s.episodes, s.errors, s.n, s.successes, s.wrong) == (4, 1, 3, 2, 1)
    assert s.success_rate == pytest.approx(2 / 3)
    assert s.wrong_rate == pytest.approx(1 / 3)
    assert s.sim_time_mean_s == 200.0
    assert s.sim_time_p95_s == pytest.approx(290.0)
    assert s.outcomes == {"error": 1, "success": 2, "wrong_delivery": 1}
    assert json.dumps(s.to_json(), allow_nan=False)


def test_cell_stats_of_nothing_has_no_rates() -> None:
    s = cell_stats([])
    assert s == CellStats(episodes=0, errors=0, successes=0, wrong=0)
    assert (s.success_rate, s.success_ci, s.sim_time_mean_s, s.sim_time_p95_s) == (None, None, None, None)


# --- table ----------------------------------------------------------------------------------------------


def _row(grid: Grid, cell: int, episode: int, **extra: object) -> dict[str, object]:
    row: dict[str, object] = dict(zip(grid.keys, grid.values(cell), strict=True))
    row |= {
        "cell": cell,
        "episode": episode,
        "seed": episode_seed(0, cell, episode),
        "success": True,
        "outcome": "success",
        "correct": 3,
        "wrong": 0,
        "missed": 0,
        "sim_time_s": 230.86,
        "start_at": 0.5,
        "measurements": 11,
        "measurements_correct": 10,
        "wall_time_s": 0.25,
        "error": "",
    }
    return row | extra


@pytest.mark.parametrize("suffix", [".csv", ".jsonl"])
def test_rows_round_trip_through_the_stream_file(tmp_path: Path, suffix: str) -> None:
    grid = parse_vary(["localizer.forward=[0,0.05,0.95]", "start.at=random", "robot.max_accel=null"])
    table = TableFile(tmp_path / f"t{suffix}", grid)
    table.create()
    rows = [
        _row(grid, 0, 1),
        _row(
            grid,
            0,
            0,
            success=False,
            outcome="error",
            correct=None,
            wrong=None,
            missed=None,
            sim_time_s=None,
            start_at=None,
            measurements=None,
            measurements_correct=None,
            error='RuntimeError: "quoted", with commas',
        ),
    ]
    with table.writer() as writer:
        for row in rows:
            writer.write(row)
    assert sorted(key[:2] for key in table.scan()) == [(0, 0), (0, 1)]
    assert table.finalize() == 2
    back = list(table.rows())
    assert [r["episode"] for r in back] == [0, 1]
    assert back[1] == {**rows[0], "localizer.forward": back[1]["localizer.forward"]}
    assert back[0]["error"] == 'RuntimeError: "quoted", with commas'
    assert back[0]["sim_time_s"] is None
    assert list(back[0]) == [*grid.keys, *COLUMNS]


@pytest.mark.parametrize("suffix", [".csv", ".jsonl"])
def test_scan_drops_a_line_cut_short_by_a_kill(tmp_path: Path, suffix: str) -> None:
    grid = parse_vary(["camera.rgb_noise=2"])
    table = TableFile(tmp_path / f"t{suffix}", grid)
    table.create()
    with table.writer() as writer:
        writer.write(_row(grid, 0, 0))
        writer.write(_row(grid, 0, 1))
    whole = table.out.read_bytes()
    with table.out.open("ab") as f:
        f.write(table.fmt.encode(_row(grid, 0, 2)).encode()[:17])
    assert sorted(key[:2] for key in table.scan()) == [(0, 0), (0, 1)]
    assert table.out.read_bytes() == whole  # the cut line is gone: appending starts on a fresh line


def test_finalize_sorts_and_keeps_one_row_per_episode(tmp_path: Path) -> None:
    grid = parse_vary(["camera.rgb_noise=2,4"])
    table = TableFile(tmp_path / "t.csv", grid)
    table.create()
    with table.writer() as writer:
        for cell, episode in [(1, 1), (0, 1), (1, 0), (0, 1), (0, 0)]:
            writer.write(_row(grid, cell, episode))
    assert table.finalize() == 4
    assert [(r["cell"], r["episode"]) for r in table.rows()] == [(0, 0), (0, 1), (1, 0), (1, 1)]


def test_scan_refuses_a_table_of_another_sweep(tmp_path: Path) -> None:
    path = tmp_path / "t.csv"
    TableFile(path, parse_vary(["camera.rgb_noise=2"])).create()
    other = TableFile(path, parse_vary(["camera.line_noise=2"]))
    with pytest.raises(OutputError, match=r"t.csv:1: expected the header 'camera.line_noise,cell,"):
        list(other.scan())


def test_scan_refuses_a_garbled_row(tmp_path: Path) -> None:
    grid = parse_vary([])
    table = TableFile(tmp_path / "t.jsonl", grid)
    table.out.write_text('{"cell": 0}\n', encoding="utf-8")
    with pytest.raises(OutputError, match=r"t.jsonl:1: not a row of this sweep's table"):
        list(table.scan())


def test_parquet_table(tmp_path: Path) -> None:
    pytest.importorskip("pyarrow")
    grid = parse_vary(["camera.rgb_noise=2,4", "start.at=random,1"])
    table = TableFile(tmp_path / "t.parquet", grid)
    table.create()
    with table.writer() as writer:
        writer.write(_row(grid, 1, 0))
        writer.write(_row(grid, 0, 0))
    assert table.stream.name == "t.parquet.partial.jsonl"
    assert table.finalize() == 2
    assert not table.stream.exists()
    rows = list(table.rows())
    assert [(r["cell"], r["start.at"]) for r in rows] == [(0, "random"), (1, "1.0")]
    assert sorted(key[:2] for key in table.scan()) == [(0, 0), (1, 0)]
    assert not table.stream.exists()  # scanning a finished table leaves it as it is
    with table.writer() as writer:  # resuming it: the rows go back into a stream, the new one after them
        writer.write(_row(grid, 2, 0))
    assert table.finalize() == 3
    assert [r["cell"] for r in table.rows()] == [0, 1, 2]


# --- spec -----------------------------------------------------------------------------------------------


def test_spec_check_names_the_first_difference_and_ignores_the_map_path() -> None:
    spec = {"map": {"path": "a.yaml", "sha256": "x"}, "vary": {"camera.rgb_noise": [2.0]}, "seed": 1}
    check_same(spec, {**spec, "map": {"path": "../b.yaml", "sha256": "x"}}, Path("t.csv"))
    with pytest.raises(OutputError, match=r"map.sha256 was \"x\", now \"y\""):
        check_same(spec, {**spec, "map": {"path": "a.yaml", "sha256": "y"}}, Path("t.csv"))
    with pytest.raises(OutputError, match=r"vary.camera.rgb_noise was \[2.0\], now \[2.0,4.0\]"):
        check_same(spec, {**spec, "vary": {"camera.rgb_noise": [2.0, 4.0]}}, Path("t.csv"))


# --- the modules' own examples ------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["grid", "seeds", "spec", "stats", "plot"])
def test_docstring_examples(name: str) -> None:
    import doctest
    import importlib

    module = importlib.import_module(f"mailsim.sweep.{name}")
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0
    assert result.failed == 0


def test_plot_keeps_identical_series_and_points_at_one_visible(tmp_path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from mailsim.sweep.plot import Point, draw_time_panel

    same = [Point(2.0, 10, 10, time_mean_s=100.0), Point(4.0, 10, 10, time_mean_s=120.0)]  # equal, at 1.0
    fig, (ax, bx) = plt.subplots(2, 1)
    try:
        draw_panel(ax, "camera.rgb_noise", [("a", same), ("b", same)])
        draw_time_panel(bx, "camera.rgb_noise", [("a", same), ("b", same)], legend="controller.planner")
        fig.canvas.draw()
        a, b = (c.lines[0].get_xdata() for c in ax.containers)  # each errorbar's data line
        assert all(x < y for x, y in zip(a, b, strict=True))  # side by side, not on top of each other
        assert ax.containers[0].lines[0].get_marker() != ax.containers[1].lines[0].get_marker()
        assert ax.get_legend() is None
        legend = bx.get_legend()
        assert legend.get_title().get_text() == "controller.planner"
        assert legend.get_window_extent().y1 < bx.get_window_extent().y0  # below the plot: it covers no point
        assert ax.get_ylim()[1] > 1.02
        assert list(bx.containers[0].lines[0].get_ydata()) == [100.0, 120.0]  # the time to finish
    finally:
        plt.close(fig)


def _race() -> tuple[Any, list[CellStats]]:
    grid = parse_vary(["controller.planner=loop,likely,expected,mine.py:Mine"])
    cells = [
        CellStats(10, 0, 10, 0, sim_time_mean_s=160.0, sim_time_sd_s=30.0),
        CellStats(10, 3, 6, 1, sim_time_mean_s=120.0, sim_time_sd_s=20.0),  # 3 crashed
        CellStats(10, 0, 0, 4),  # none finished
        CellStats(10, 10, 0, 0),  # all crashed
    ]
    return grid, cells


def test_a_planner_race_is_plotted_as_bars_of_success_and_of_time_with_its_crashes_marked() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from mailsim.sweep.plot import CRASHED, draw_time_panel, series

    grid, cells = _race()
    by, lines = series(grid, cells, 0)
    assert (by, [label for label, _ in lines]) == ("", [""])
    fig, (ax, bx) = plt.subplots(2, 1)
    try:
        draw_panel(ax, "controller.planner", lines)
        draw_time_panel(bx, "controller.planner", lines)
        for panel in (ax, bx):
            assert not [line for line in panel.lines if line.get_linestyle() == "-"]  # no line joins planners
            assert [t.get_text() for t in panel.get_xticklabels()] == ["loop", "likely", "expected", "mine.py:Mine"]
            notes = [t.get_text() for t in panel.texts]
            assert "3\ncrashed" in notes
            assert "all 10\ncrashed" in notes
            (cross,) = [line for line in panel.lines if line.get_marker() == "x"]
            assert (list(cross.get_xdata()), cross.get_color()) == ([3.0], CRASHED)
        assert [round(bar.get_height(), 3) for bar in ax.patches] == [1.0, round(6 / 7, 3), 0.0, 0.0]
        assert [bar.get_height() for bar in bx.patches] == [160.0, 120.0, 0.0, 0.0]
        assert "none\nfinished" in [t.get_text() for t in bx.texts]
    finally:
        plt.close(fig)


def test_points_pool_the_cells_times_exactly() -> None:
    from mailsim.sweep.plot import marginal

    rows = [{"outcome": "success", "success": True, "wrong": 0, "sim_time_s": t, "error": ""} for t in (100.0, 140.0)]
    more = [{"outcome": "success", "success": True, "wrong": 0, "sim_time_s": t, "error": ""} for t in (90.0, 150.0)]
    grid = parse_vary(["camera.rgb_noise=1", "controller.confidence=0.8,0.9"])
    (point,) = marginal(grid, [cell_stats(rows), cell_stats(more)], 0)
    times = [100.0, 140.0, 90.0, 150.0]
    assert point.time_mean_s == pytest.approx(statistics.fmean(times))
    assert point.time_ci_s == pytest.approx(1.959963984540054 * statistics.stdev(times) / 2)
