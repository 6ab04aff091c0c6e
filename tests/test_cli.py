"""The command line as users meet it: outputs, exit codes and one-line errors for bad input."""

from __future__ import annotations

import itertools
import json
import math
import os
import re
import subprocess
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
from PIL import Image
from support import GALBRAITH, ROOT, SMALL_MAP, CliResult

from mailsim import __version__
from mailsim.episode import check_targets
from mailsim.errors import OutputError, UsageError
from mailsim.sim import World
from mailsim.world.bundled import bundled_maps
from mailsim.world.generate import generate_map
from mailsim.world.mapspec import load_map

Cli = Callable[..., CliResult]
DEMO = ("run", "--map", GALBRAITH, "--deliver", "7", "9", "0")


def test_demo_succeeds_with_a_summary_and_the_seeds_log(cli: Cli) -> None:
    result = cli(*DEMO, "--seed", "1")
    assert result.code == 0
    assert "success: all 3 delivered at the right offices" in result.out
    for target in ("7", "9", "0"):
        assert any(line.split()[:2] == [target, target] and "right office" in line for line in result.out.splitlines())
    log = result.err.splitlines()
    assert sum("colour detected, stopping line following" in line for line in log) == 11
    assert sum("delivering mail for office" in line for line in log) == 3
    assert "measured orange" in log[2]
    assert "most likely office 8, p = 0.297" in log[2]


def test_the_summary_counts_in_words(cli: Cli, controllers: Path) -> None:
    one = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1").out.splitlines()[-1]
    assert one.startswith("success: delivered at the right office; 129.8 s simulated in ")  # not "all 1"
    assert re.search(r" \([\d,]+x real time\), 6492 steps, 7/7 colours measured right$", one)
    at_once = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--controller", f"{controllers}:Unsaid")
    last = at_once.out.splitlines()[-1]  # done at its first reading: no time simulated, no factor to say
    assert re.fullmatch(r"FAILED: mail delivered at the wrong office; 0 s simulated in \d\.\d\d s, 0 steps", last)
    brief = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--controller", f"{controllers}:Prints")
    assert re.search(r"; 0\.06 s simulated in \d\.\d\d s( \([\d.,]+x real time\))?, 3 steps$", brief.out)
    assert "(0x real time)" not in brief.out


def test_a_node_the_wall_guard_stopped_is_said_to_be_stopped_not_crashed(cli: Cli, tmp_path: Path) -> None:
    node = tmp_path / "busy.py"
    node.write_text("import rospy\nrospy.init_node('busy')\nwhile True:\n    pass\n", encoding="utf-8")
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--set", "ros.wall_guard=1")
    assert result.code == 3
    stop, last = result.err.splitlines()[-2:]
    assert stop.startswith("mailsim: stopped node busy: thread 'MainThread' ran 1 s without waiting")
    assert last == "mailsim: error: the node was stopped by ros.wall_guard (exit status 3)"


def test_without_a_seed_one_is_drawn_printed_and_recorded(cli: Cli) -> None:
    result = cli(*DEMO, "--json", "--max-time", "1")
    seed = json.loads(result.out)["seed"]
    assert f"mailsim: seed {seed} (pass --seed {seed} to run this episode again)" in result.err


def test_json_is_one_object_with_the_contract_fields(cli: Cli) -> None:
    result = cli(*DEMO, "--seed", "1", "--json")
    assert result.code == 0
    data = json.loads(result.out)  # exactly one object: json.loads rejects trailing data
    for key in ("seed", "success", "deliveries", "sim_time_s", "wall_time_s", "steps", "events"):
        assert key in data
    assert data["seed"] == 1
    assert data["success"] is True
    assert [d["target"] for d in data["deliveries"]] == [7, 9, 0]
    for d in data["deliveries"]:
        assert set(d) >= {"target", "office", "believed", "confidence", "t"}
        assert d["office"] == d["target"] == d["believed"]
    assert data["steps"] == round(data["sim_time_s"] / 0.02)
    assert {"detected", "measured", "delivered", "state", "end"} <= {e["kind"] for e in data["events"]}


def test_same_seed_gives_identical_json_apart_from_wall_time(cli: Cli) -> None:
    runs = []
    for _ in range(2):
        data = json.loads(cli(*DEMO, "--seed", "5", "--start", "random", "--json", "-q").out)
        del data["wall_time_s"]
        runs.append(data)
    assert runs[0] == runs[1]


def test_start_set_and_max_time_reach_the_episode(cli: Cli) -> None:
    data = json.loads(
        cli(*DEMO, "--seed", "1", "--start", "3.5", "--set", "camera.rgb_noise=0", "--max-time", "30", "--json").out
    )
    assert data["start"] == 3.5
    assert data["config"]["camera"]["rgb_noise"] == 0.0
    assert data["config"]["sim"]["max_time"] == 30.0
    assert data["sim_time_s"] == 30.0


def test_a_failed_outcome_exits_1(cli: Cli) -> None:
    result = cli(*DEMO, "--seed", "1", "--max-time", "50")
    assert result.code == 1
    assert "FAILED: time ran out (sim.max_time = 50 s) with mail left" in result.out


def test_noise_presets_change_the_noise(cli: Cli) -> None:
    none = json.loads(cli(*DEMO, "--seed", "1", "--noise", "none", "--json", "-q").out)
    seed = json.loads(cli(*DEMO, "--seed", "1", "--noise", "seed", "--json", "-q").out)
    assert none["config"]["camera"]["rgb_noise"] == 0.0
    assert seed["config"]["camera"]["patch_noise"] == 30.0
    measured = [e for e in none["events"] if e["kind"] == "measured"]
    assert measured[0]["rgb"] == [255.0, 174.0, 0.0]  # no noise: office 1's exact orange


def test_noise_file(cli: Cli, write_map: Callable[..., Path]) -> None:
    path = write_map("camera: {rgb_noise: 0, line_noise: 0}\nmotion: {speed_noise: 0}\n", "quiet.yaml")
    data = json.loads(cli(*DEMO, "--seed", "1", "--noise", path, "--json", "-q", "--max-time", "1").out)
    assert data["config"]["camera"]["line_noise"] == 0.0
    assert data["config"]["motion"]["speed_noise"] == 0.0


def test_localize_refuses_a_key_it_does_not_use(cli: Cli) -> None:
    result = cli("localize", "--map", GALBRAITH, "orange", "--set", "camera.rgb_noise=7")
    assert (result.code, result.out) == (2, "")
    assert result.err == (
        "mailsim: error: --set: camera.rgb_noise: localize uses only the localizer.* keys (see 'mailsim config')\n"
    )
    assert cli("localize", "--map", GALBRAITH, "orange", "--set", "localizer.p_correct=0.9").code == 0


def test_localize_reproduces_appendix_b(cli: Cli) -> None:
    obs = ("orange", "green", "yellow", "orange", "purple", "green", "purple")
    result = cli("localize", "--map", GALBRAITH, "--json", *obs)
    assert result.code == 0
    steps = json.loads(result.out)["steps"]
    seed_log = [
        0.297297297297,
        0.472766437583,
        0.496902966849,
        0.947776001153,
        0.994972921793,
        0.995389894178,
        0.997261654386,
    ]
    assert [s["confidence"] for s in steps] == pytest.approx(seed_log, abs=5e-13)
    assert [s["office"] + 1 for s in steps] == [9, 10, 11, 5, 6, 7, 8]  # the positions the seed printed
    assert all(len(s["belief"]) == 11 and sum(s["belief"]) == pytest.approx(1.0) for s in steps)
    assert [s["obs"] for s in steps] == list(obs)
    table = cli("localize", "--map", GALBRAITH, *obs).out.splitlines()
    assert table[1].split()[:5] == ["1", "orange", "forward", "8", "0.297297"]
    assert table[7].split()[:5] == ["7", "purple", "forward", "7", "0.997262"]


def test_localize_moves(cli: Cli) -> None:
    steps = json.loads(cli("localize", "--map", GALBRAITH, "--json", "--", "orange", "=orange", "-green").out)["steps"]
    assert [s["move"] for s in steps] == ["forward", "stay", "back"]
    assert [s["obs"] for s in steps] == ["orange", "orange", "green"]


def test_maps_check(cli: Cli, write_map: Callable[..., Path]) -> None:
    good = cli("maps", "check", GALBRAITH)
    assert good.code == 0
    assert good.out.startswith(f"ok  {GALBRAITH}: galbraith, 11 offices,")
    bad = write_map(SMALL_MAP.replace("colour: blue, at: [2, 0]", "colour: bleu, at: [2, 0]"), "bad.yaml")
    both = cli("maps", "check", GALBRAITH, bad)
    assert both.code == 2
    assert both.out.count("ok  ") == 1
    assert both.err == f"mailsim: error: {bad}:12: offices[1].colour: unknown colour 'bleu'. Did you mean 'blue'?\n"


def test_render_map_writes_a_png_with_the_floor(cli: Cli, tmp_path: Path) -> None:
    out = tmp_path / "map.png"
    result = cli("render", "--map", GALBRAITH, "--out", out)
    assert result.code == 0
    with Image.open(out) as png:
        image = png.convert("RGB")
    assert image.size == (1300, 1300)  # the floor raster: 6.5 m at 5 mm per pixel
    colours = {c for _, c in image.getcolors(maxcolors=1 << 20)}
    for code in ((72, 255, 72), (255, 174, 0), (145, 145, 255), (255, 255, 0)):
        assert code in colours


def test_config_lists_every_key(cli: Cli) -> None:
    result = cli("config", "--map", GALBRAITH, "--set", "camera.rgb_noise=7")
    assert result.code == 0
    lines = {line.split()[0]: line for line in result.out.splitlines()}
    assert lines["camera.rgb_noise"].split()[1] == "7"
    assert lines["controller.confidence"].split()[1] == "0.92"
    assert lines["start.at"].split()[1] == "0.5"


def test_version_and_help_on_every_command(cli: Cli) -> None:
    assert cli("--version").out == f"mailsim {__version__}\n"
    for command in ([], ["run"], ["localize"], ["maps"], ["maps", "check"], ["render"], ["config"], ["sweep"]):
        result = cli(*command, "--help")
        assert result.code == 0, command
        assert "Usage: mailsim" in result.out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--fps", "5"], "--fps 5: only used with --render OUT.gif or OUT.mp4 (a replay)"),
        (["--speedup", "40", "--render", "{d}/x.png"], "--speedup 40: only used with --render OUT.gif or OUT.mp4"),
    ],
    ids=["no-render", "a-picture"],
)
def test_replay_options_without_a_replay_are_refused(cli: Cli, tmp_path: Path, args: list[str], message: str) -> None:
    result = cli(*DEMO, "--seed", "1", *(a.replace("{d}", str(tmp_path)) for a in args))
    assert (result.code, result.out) == (2, "")
    assert result.err.startswith(f"mailsim: error: {message}")
    assert list(tmp_path.iterdir()) == []


def test_no_help_text_is_lost_to_rich_markup() -> None:
    # Typer renders help with rich, which takes "[x, y]" for a markup tag and drops it from the text
    import typer

    from mailsim.cli import build_app

    def commands(command: Any) -> Iterator[Any]:
        yield command
        for sub in getattr(command, "commands", {}).values():
            yield from commands(sub)

    texts = [
        (command.name, text)
        for command in commands(typer.main.get_command(build_app()))
        for text in [command.help or "", *(getattr(p, "help", None) or "" for p in command.params)]
    ]
    assert len(texts) > 50  # every command's docstring and every option's help were looked at
    assert [(name, text) for name, text in texts if re.search(r"(?<!\\)\[[^\]]*\]", text)] == []


HELP_COMMANDS = [(), ("run",), ("ros",), ("localize",), ("render",), ("config",), ("sweep",), ("maps",)]
HELP_COMMANDS += [("maps", name) for name in ("check", "list", "new")]


def _broken_early(lines: list[str], width: int) -> list[str]:
    """Lines of wrapped paragraphs (``lines``, each a paragraph's lines in ``width`` columns) that end where
    the next line's first word would still have fitted: a line break the text carried, not the wrapping."""
    return [
        line
        for line, following in itertools.pairwise(lines)
        if line.strip() and following.strip() and len(line.rstrip()) + 1 + len(following.split()[0]) <= width
    ]


@pytest.mark.parametrize("columns", [80, 120])
@pytest.mark.parametrize("command", HELP_COMMANDS, ids=" ".join)
def test_help_text_wraps_at_the_terminal_width_only(
    cli: Cli, monkeypatch: pytest.MonkeyPatch, command: tuple[str, ...], columns: int
) -> None:
    # rich keeps a docstring's line breaks: help broke mid-sentence ("130 on Ctrl-C and 143" / "on SIGTERM")
    monkeypatch.setenv("COLUMNS", str(columns))
    monkeypatch.delenv("TERMINAL_WIDTH", raising=False)
    result = cli(*command, "--help")
    assert result.code == 0
    lines = result.out.splitlines()
    assert max(map(len, lines)) <= columns
    panel = next(i for i, line in enumerate(lines) if line.startswith("╭"))
    described = lines[lines.index(next(line for line in lines if "Usage:" in line)) + 1 : panel]
    assert _broken_early(described, columns - 1) == []  # one column of padding on the right
    if "╭─ Commands" in result.out:  # each command's first paragraph, in the second column of its panel
        rows = lines[next(i for i, line in enumerate(lines) if line.startswith("╭─ Commands")) + 1 :]
        rows = rows[: next(i for i, line in enumerate(rows) if line.startswith("╰"))]
        start = len(rows[0]) - len(rows[0][2:].split(None, 1)[1])  # where the first row's text begins
        cells = [row[start:-2] for row in rows]
        names = [row[2:start].strip() for row in rows]
        for first, name in enumerate(names):
            if name:
                end = next((k for k in range(first + 1, len(rows)) if names[k]), len(rows))
                assert _broken_early(cells[first:end], columns - start - 2) == [], name


def test_ros_help_shows_the_nodes_own_arguments_in_its_usage(cli: Cli) -> None:
    lines = cli("ros", "--help").out.splitlines()
    first = next(i for i, line in enumerate(lines) if "Usage:" in line)
    usage = " ".join(lines[first : first + 2])  # the usage may wrap at the terminal's width
    targets = "NODE.py|PACKAGE_DIR[:EXE]|LAUNCH.launch.py..."
    words = usage.split()
    words[4] = words[4].removeprefix("{").removesuffix("}")  # Typer from 0.23 braces an argument taking many
    assert words == ["Usage:", "mailsim", "ros", "[OPTIONS]", targets, "[--", "ARGS]"]


# --- bad input: one line on stderr, exit 2, nothing on stdout -----------------------------------------


def _map(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


BAD_MAPS = {
    "malformed": (
        SMALL_MAP.replace("name: small", "name: [small"),
        "{p}:1: malformed YAML: expected ',' or ']', but got ':' (noticed at line 2)",
    ),
    "unknown_key": (
        SMALL_MAP.replace("resolution: 0.01", "resolutoin: 0.01"),
        "{p}:2: resolutoin: unknown key 'resolutoin'. Did you mean 'resolution'?",
    ),
    "wrong_type": (
        SMALL_MAP.replace("  width: 0.03", "  width: wide"),
        "{p}:7: line.width: expected a number > 0; got 'wide'",
    ),
    "unknown_colour": (
        SMALL_MAP.replace("colour: blue, at: [2, 0]", "colour: bleu, at: [2, 0]"),
        "{p}:12: offices[1].colour: unknown colour 'bleu'. Did you mean 'blue'?",
    ),
    "negative_width": (
        SMALL_MAP.replace("  width: 0.03", "  width: -0.03"),
        "{p}:7: line.width: expected a number > 0; got -0.03",
    ),
    "open_path": (
        SMALL_MAP.replace("[0, 2], [0, 0]]", "[0, 2]]"),
        "{p}:9: line.path[3]: the path is open: it ends at [0, 2] but starts at [0, 0]; "
        "expected a closed loop (repeat the first point at the end)",
    ),
    "bad_default": (
        SMALL_MAP + "defaults:\n  camera: {rgb_nois: 3}\n",
        "{p}:16: defaults.camera.rgb_nois: unknown key 'camera.rgb_nois'. Did you mean 'camera.rgb_noise'?",
    ),
    "empty": ("", "{p}: the file is empty; expected a map with keys palette, line and offices"),
}


@pytest.mark.parametrize("case", list(BAD_MAPS))
def test_bad_maps_get_one_clear_line_and_exit_2(cli: Cli, tmp_path: Path, case: str) -> None:
    text, message = BAD_MAPS[case]
    path = _map(tmp_path, f"{case}.yaml", text)
    result = cli("run", "--map", path, "--deliver", "0", "--seed", "0")
    assert (result.code, result.out) == (2, "")
    assert result.err == f"mailsim: error: {message.format(p=path)}\n"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--deliver", "7", "12"), "mailsim: error: --deliver 12: office 12 is not in {m} (its offices are 0-10)"),
        (
            ("--deliver", "7", "--set", "camera.rgb_nois=3"),
            "mailsim: error: --set: camera.rgb_nois: unknown key 'camera.rgb_nois'. Did you mean 'camera.rgb_noise'?",
        ),
        (
            ("--deliver", "7", "--set", "camera.rgb_noise=loud"),
            "mailsim: error: --set: camera.rgb_noise: expected a number >= 0; got 'loud'",
        ),
        (
            ("--deliver", "7", "--set", "camera"),
            "mailsim: error: --set camera: expected KEY=VALUE, e.g. camera.rgb_noise=5",
        ),
        (
            ("--deliver", "7", "--start", "11"),
            "mailsim: error: --start: start.at: expected a position in [0, 11) office units of {m}, "
            "'random' or 'between'; got 11",
        ),
        (
            ("--deliver", "7", "--start", "middle"),
            "mailsim: error: --start: start.at: expected a position >= 0 in office units, 'random' or 'between'; "
            "got 'middle'",
        ),
        (
            ("--deliver", "7", "--noise", "hrash"),
            "mailsim: error: --noise hrash: unknown preset 'hrash'; expected one of none, default, seed, "
            "course2020, harsh or a YAML file. Did you mean 'harsh'?",
        ),
        (
            ("--deliver", "7", "--controller", "sed"),
            "mailsim: error: --controller sed: unknown controller 'sed'. Did you mean 'seed'?",
        ),
        (("--deliver", "seven"), "mailsim: error: --deliver seven: expected office ids (e.g. 7 9 0) or random:K"),
        (("--deliver", "random:0"), "mailsim: error: --deliver random:0: expected random:K with K a whole number >= 1"),
        (
            ("--deliver", "random:12"),
            "mailsim: error: --deliver random:12: expected at most 11 targets, one per office",
        ),
        (
            ("--deliver", "7", "--planner", "expectd"),
            "mailsim: error: --planner expectd: unknown planner 'expectd'. Did you mean 'expected'?",
        ),
        (
            ("--deliver", "7", "--set", "controller.planner=expectd"),
            "mailsim: error: --set: controller.planner: unknown planner 'expectd'. Did you mean 'expected'?",
        ),
        ((), "mailsim run: error: Missing option '--deliver'. See 'mailsim run --help'."),
    ],
)
def test_bad_arguments_get_one_clear_line_and_exit_2(cli: Cli, args: tuple[str, ...], message: str) -> None:
    result = cli("run", "--map", GALBRAITH, "--seed", "0", *args)
    assert (result.code, result.out) == (2, "")
    assert result.err.count("\n") == 1
    assert result.err == message.format(m=load_map(GALBRAITH).shown) + "\n"


def test_missing_and_unreadable_map_files(cli: Cli, tmp_path: Path) -> None:
    missing = cli("run", "--map", tmp_path / "nope.yaml", "--deliver", "0")
    assert missing.code == 2
    assert missing.err.startswith(f"mailsim: error: {tmp_path / 'nope.yaml'}: no such file, nor a bundled map")
    folder = cli("run", "--map", tmp_path, "--deliver", "0")
    assert (folder.code, folder.err) == (2, f"mailsim: error: {tmp_path}: is a directory, expected a YAML file\n")
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"\xff\xfe\x00")
    result = cli("run", "--map", binary, "--deliver", "0")
    assert (result.code, result.err) == (2, f"mailsim: error: {binary}: not UTF-8 text (byte 0)\n")
    if hasattr(os, "geteuid") and os.geteuid() != 0:
        locked = _map(tmp_path, "locked.yaml", SMALL_MAP)
        locked.chmod(0)
        result = cli("run", "--map", locked, "--deliver", "0")
        assert (result.code, result.err) == (2, f"mailsim: error: {locked}: cannot read: Permission denied\n")


def test_render_refuses_a_bad_output_before_doing_any_work(cli: Cli, tmp_path: Path) -> None:
    gif = cli("render", "--map", GALBRAITH, "--out", tmp_path / "map.gif")
    assert (gif.code, gif.err) == (
        2,
        f"mailsim: error: --out {tmp_path / 'map.gif'}: unsupported extension '.gif'; expected .png\n",
    )
    nowhere = tmp_path / "no" / "map.png"
    result = cli("render", "--map", GALBRAITH, "--out", nowhere)
    assert (result.code, result.err) == (
        2,
        f"mailsim: error: --out {nowhere}: folder {str(nowhere.parent)!r} does not exist\n",
    )
    assert list(tmp_path.iterdir()) == []


def test_the_installed_console_script_runs() -> None:
    script = Path(sys.executable).with_name("mailsim")
    command = [str(script)] if script.exists() else [sys.executable, "-m", "mailsim"]
    done = subprocess.run(
        [*command, "run", "--map", str(GALBRAITH), "--deliver", "12"], capture_output=True, text=True, check=False
    )
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert done.stderr.strip().endswith("(its offices are 0-10)")


# --- pictures of a run ---------------------------------------------------------------------------------


def test_render_gif_of_the_run_with_the_requested_frame_rate(cli: Cli, tmp_path: Path) -> None:
    out = tmp_path / "demo.gif"
    result = cli(*DEMO, "--seed", "1", "--json", "-q", "--render", out, "--fps", "4", "--speedup", "40")
    assert result.code == 0
    sim_time = json.loads(result.out)["sim_time_s"]
    with Image.open(out) as gif:
        frames = gif.n_frames
        assert gif.info["duration"] == 250  # 4 fps
    assert frames == math.ceil(sim_time * 4 / 40) + 1
    assert f"mailsim: wrote {out} ({frames} frames at 4 fps, 40x)" in result.err


def test_render_png_of_the_run(cli: Cli, tmp_path: Path) -> None:
    out = tmp_path / "demo.png"
    result = cli(*DEMO, "--seed", "1", "-q", "--render", out)
    assert result.code == 0
    with Image.open(out) as image:
        assert image.size == (1000, 600)


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("demo.jpg", "--render {p}: unsupported extension '.jpg'; expected .png, .gif, .mp4"),
        ("no/demo.gif", "--render {p}: folder '{d}' does not exist"),
    ],
)
def test_render_refuses_a_bad_path_before_the_run(cli: Cli, tmp_path: Path, name: str, message: str) -> None:
    out = tmp_path / name
    result = cli(*DEMO, "--seed", "1", "--render", out)
    assert (result.code, result.out) == (2, "")
    assert result.err == f"mailsim: error: {message.format(p=out, d=out.parent)}\n"


def test_a_folder_no_file_can_be_made_in_is_refused_before_the_run(
    cli: Cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import errno
    import tempfile

    locked = tmp_path / "locked"  # as on a read-only file system, where the permission bits say writable
    locked.mkdir()
    make = tempfile.mkstemp

    def mkstemp(*args: Any, dir: Any = None, **kwargs: Any) -> tuple[int, str]:
        if dir is not None and Path(dir) == locked:
            raise OSError(errno.EROFS, "Read-only file system")
        return make(*args, dir=dir, **kwargs)

    monkeypatch.setattr(tempfile, "mkstemp", mkstemp)
    out = locked / "demo.png"
    result = cli(*DEMO, "--seed", "1", "--json", "--render", out)
    assert (result.code, result.out) == (2, "")  # no episode, no JSON
    assert (
        result.err
        == f"mailsim: error: --render {out}: folder {str(locked)!r} is not writable (Read-only file system)\n"
    )
    table = tmp_path / "table.csv"
    sweep = cli("sweep", *DEMO[1:], "--episodes", "1", "--max-time", "1", "--out", table, "--plot", out, "-q")
    assert sweep.code == 2
    assert sweep.err.endswith("is not writable (Read-only file system)\n")
    assert not table.exists()
    assert list(locked.iterdir()) == []


def test_a_failure_while_drawing_leaves_the_log_and_json(
    cli: Cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def broken(*args: object, **kwargs: object) -> int:
        raise OutputError(f"--render {tmp_path / 'demo.gif'}: cannot write: No space left on device")

    monkeypatch.setattr("mailsim.render.replay.render_gif", broken)
    result = cli(*DEMO, "--seed", "1", "--json", "--render", tmp_path / "demo.gif")
    assert result.code == 2
    assert json.loads(result.out)["success"] is True
    assert "delivering mail for office 0" in result.err
    assert result.err.endswith("cannot write: No space left on device\n")
    assert not (tmp_path / "demo.gif").exists()


def test_deliver_with_an_equals_sign(cli: Cli) -> None:
    data = json.loads(cli("run", "--map", GALBRAITH, "--deliver=7", "9", "--seed", "1", "--json", "-q").out)
    assert data["targets"] == [7, 9]


def _crashy(tmp_path: Path, message: str, after: float = 1) -> Path:
    """A module whose ``Crashy`` is the seed controller raising ``ValueError(message)`` (an expression) after
    ``after`` seconds."""
    module = tmp_path / "crashy.py"
    module.write_text(
        "from mailsim import SeedController\n"
        "class Crashy(SeedController):\n"
        "    def act(self, reading, t):\n"
        f"        if t > {after}:\n"
        f"            raise ValueError({message})\n"
        "        return super().act(reading, t)\n"
    )
    return module


def test_a_crash_keeps_its_traceback_and_exits_3(cli: Cli, tmp_path: Path) -> None:
    module = _crashy(tmp_path, "'oops'")
    result = cli(*DEMO, "--seed", "1", "-q", "--controller", f"{module}:Crashy")
    assert result.code == 3
    assert "Traceback (most recent call last)" in result.err
    assert f'File "{module}", line 5, in act' in result.err
    assert result.err.endswith("mailsim: error: crashed with the ValueError above (exit status 3)\n")


def test_a_crash_without_a_seed_names_the_drawn_seed_that_repeats_it(cli: Cli, tmp_path: Path) -> None:
    module = _crashy(tmp_path, "f'at {reading}'")  # the camera's noise: the seed's
    args = [*DEMO, "-q", "--controller", f"{module}:Crashy"]
    first = cli(*args)
    assert first.code == 3
    [seed] = re.findall(r"mailsim: seed (\d+) \(pass --seed \1 to run this episode again\)", first.err)
    crash = first.err.splitlines()[-2]
    assert crash.startswith("ValueError: at CameraReading(")
    again = cli(*args, "--seed", seed)
    assert again.code == 3
    assert again.err.splitlines()[-2] == crash  # the same episode, to the same crash
    assert "mailsim: seed" not in again.err
    assert cli(*args, "--seed", str(int(seed) + 1)).err.splitlines()[-2] != crash


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (
            ["--start", "5", "--set", "start.at=3"],
            "--start: start.at is also set by --set start.at; give it in one place",
        ),
        (
            ["--max-time", "5", "--set", "sim.max_time=1"],
            "--max-time: sim.max_time is also set by --set sim.max_time; give it in one place",
        ),
        (
            ["--planner", "loop", "--set", "controller.planner=expected"],
            "--planner: controller.planner is also set by --set controller.planner; give it in one place",
        ),
    ],
)
def test_a_key_given_by_its_flag_and_by_set_is_refused(cli: Cli, flags: list[str], message: str) -> None:
    result = cli("run", "--map", GALBRAITH, "--deliver", "7", *flags)
    assert result.code == 2
    assert result.err == f"mailsim: error: {message}\n"


@pytest.mark.parametrize(
    ("controller", "warned"),
    [("examples/eager_planner.py:EagerController", True), ("examples/bang_bang.py:make", False), ("seed", False)],
)
def test_a_planner_for_a_controller_that_does_not_read_it_is_warned_of(cli: Cli, controller: str, warned: bool) -> None:
    result = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--max-time", "1", "--planner", "expected",
                 "--controller", str(ROOT / controller) if controller != "seed" else controller, "-q")  # fmt: skip
    assert ("does not read controller.planner" in result.err) is warned
    assert result.code == 1


def test_a_crash_leaves_the_log_up_to_it(cli: Cli, tmp_path: Path) -> None:
    module = _crashy(tmp_path, "'late'", after=20)  # after its first colour
    result = cli(*DEMO, "--seed", "1", "--controller", f"{module}:Crashy")
    assert result.code == 3
    before, _, after = result.err.partition("Traceback (most recent call last)")
    assert before.startswith(f"mailsim: {GALBRAITH} deliver 7 9 0 from 0.5, seed 1\n")
    assert "measured orange" in before
    assert "ValueError: late" in after


CONTROLLERS = """\
import sys
from mailsim.messages import Action, Delivery
class Exits:
    def reset(self, ctx): pass
    def act(self, reading, t):
        if t > 1:
            sys.exit(0)
        return Action(0.1, 0.0)
class Prints:
    def reset(self, ctx): print("reset")
    def act(self, reading, t):
        print("act", t)
        return Action(0.1, 0.0, done=t > 0.05)
class Believes:
    def reset(self, ctx): pass
    def act(self, reading, t):
        return Action(0.0, 0.0, deliver=Delivery(7, "seven", 0.5), done=True)
class Unsure:
    def reset(self, ctx): pass
    def act(self, reading, t):
        return Action(0.0, 0.0, deliver=Delivery(7, 7, float("nan")), done=True)
class Unsaid:
    def reset(self, ctx): pass
    def act(self, reading, t):
        return Action(0.0, 0.0, deliver=Delivery(7, 7, None), done=True)
class ExitsAtOnce:
    def __init__(self):
        sys.exit(0)
class Races:
    def reset(self, ctx): pass
    def act(self, reading, t):
        return Action(1e9, 0.0, done=t > 20)
"""


@pytest.fixture
def controllers(tmp_path: Path) -> Path:
    module = tmp_path / "ctl.py"
    module.write_text(CONTROLLERS, encoding="utf-8")
    return module


def test_a_controller_that_calls_exit_is_a_crash_not_a_success(cli: Cli, controllers: Path) -> None:
    result = cli(
        "run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--json", "--controller", f"{controllers}:Exits"
    )
    assert result.code == 3
    assert result.out == ""
    assert "SystemExit: 0" in result.err
    assert result.err.splitlines()[-2:] == [
        f"mailsim: the controller '{controllers}:Exits' called exit()",
        "mailsim: error: the controller crashed (exit status 3)",
    ]


def test_a_controller_that_calls_exit_as_it_is_made_is_a_crash(cli: Cli, controllers: Path) -> None:
    spec = f"{controllers}:ExitsAtOnce"
    result = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--json", "--controller", spec)
    assert result.code == 3
    assert result.out == ""
    assert f"mailsim: making the controller {spec!r} called exit()" in result.err


def test_a_delivery_that_gives_no_confidence_is_logged_without_one(cli: Cli, controllers: Path) -> None:
    result = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--controller", f"{controllers}:Unsaid")
    assert result.code == 1  # a wrong office, said as such
    assert "delivering mail for office 7 (believed 7, p = ?)" in result.err


def test_what_a_controller_prints_goes_to_stderr_with_json(cli: Cli, controllers: Path) -> None:
    result = cli(
        "run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--json", "--controller", f"{controllers}:Prints"
    )
    assert json.loads(result.out)["controller"] == f"{controllers}:Prints"  # stdout is the one object
    assert result.err.startswith("reset\n")  # the controller's reset, as the episode begins
    assert "\nact 0.0\nact 0.02\n" in result.err


@pytest.mark.parametrize(
    ("name", "said"),
    [
        ("Believes", "delivered believing office 'seven'; expected the office id it believes it is at, 0-10, or None"),
        ("Unsure", "delivered with confidence nan; expected a probability, 0-1, or None"),
    ],
)
def test_a_delivery_s_belief_and_confidence_are_checked(cli: Cli, controllers: Path, name: str, said: str) -> None:
    result = cli(
        "run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--json", "--controller", f"{controllers}:{name}"
    )
    assert result.code == 3
    assert result.out == ""
    assert result.err.splitlines()[-1] == (
        f"mailsim: error: controller '{controllers}:{name}': act(reading, t=0.00) {said} (exit status 3)"
    )


def test_the_line_lost_counts_the_distance_driven_not_the_speed_asked(cli: Cli, controllers: Path) -> None:
    result = cli(
        "run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--json", "--controller", f"{controllers}:Races"
    )
    [lost] = [e for e in json.loads(result.out)["events"] if e["kind"] == "line_lost"]
    assert 0 < lost["distance_m"] <= 0.26 * lost["t"]  # robot.max_speed, not the 1e9 m/s asked


def test_a_map_default_start_outside_the_map_is_refused_with_its_line(cli: Cli, write_map: Callable[..., Path]) -> None:
    path = write_map(SMALL_MAP + "defaults:\n  start: {at: 4}\n", "far.yaml")
    result = cli("maps", "check", path)
    assert result.code == 2
    assert result.err == (
        f"mailsim: error: {path}:16: defaults.start.at: expected a position in [0, 4) office units of {path}, "
        "'random' or 'between'; got 4\n"
    )


def test_a_camera_that_sees_past_the_floor_is_refused(cli: Cli) -> None:
    # refused with the config, before the drawn seed is announced: the one line names where it was set
    result = cli(*DEMO, "--set", "camera.ahead=3")
    assert (result.code, result.out) == (2, "")
    assert result.err == (
        "mailsim: error: --set: camera.ahead: the camera's view reaches 3.13 m from the axle (camera.ahead, "
        ".width, .length); expected less than the 0.95 m of floor drawn around the line of "
        f"{load_map(GALBRAITH).shown}\n"
    )


def test_config_json_is_the_resolved_tree(cli: Cli) -> None:
    tree = json.loads(cli("config", "--map", GALBRAITH, "--noise", "none", "--set", "controller.kp=0.01", "--json").out)
    assert tree["controller"]["kp"] == 0.01
    assert tree["camera"]["rgb_noise"] == 0.0
    assert tree["start"]["at"] == 0.5


def test_python_dash_m_mailsim() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "mailsim", "localize", "--map", str(GALBRAITH), "--json", "orange"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["steps"][0]["office"] == 8


def test_every_outcome_has_a_verdict() -> None:
    from mailsim.cli.logs import VERDICTS
    from mailsim.episode import OUTCOMES

    assert set(VERDICTS) == set(OUTCOMES)


def test_maps_check_warns_where_the_line_would_read_as_an_office(cli: Cli, write_map: Callable[..., Path]) -> None:
    path = write_map(SMALL_MAP.replace("corner_radius: 0.3", "corner_radius: 0"), "sharp.yaml")
    result = cli("maps", "check", path)
    assert result.code == 0  # a valid map, with a warning
    warnings = result.err.splitlines()
    assert len(warnings) == 4
    assert warnings[0].startswith(f"mailsim: warning: {path}: at [0.00, 0.00] the line reads ")
    assert warnings[0].endswith(
        "at or below controller.office_threshold 210: the seed controller would see an office there; "
        "a larger line.corner_radius (or a thinner line) avoids it"
    )
    assert cli("maps", "check", GALBRAITH).err == ""


@pytest.mark.parametrize(("at", "said"), [("3.1", "sits 0.10 m into a curve"), ("2.9", "is 0.10 m from a curve")])
def test_maps_check_warns_of_an_office_too_near_a_curve(cli: Cli, tmp_path: Path, at: str, said: str) -> None:
    # a generated map with office 1 moved 0.8 m along its side, into (or up to) the corner's fillet, which
    # starts 0.5 m before the corner: the seed controller loses the line there (docs/maps.md: at least 0.7 m)
    text = generate_map(offices=8, colours=3, seed=3, name="m")
    assert "{colour: green,  at: [2.3, 0]}" in text
    path = tmp_path / "m.yaml"
    path.write_text(text.replace("at: [2.3, 0]}", f"at: [{at}, 0]}}"), encoding="utf-8")
    result = cli("maps", "check", path)
    assert result.code == 0
    assert result.out.startswith(f"ok  {path}: m, 8 offices")
    (warning,) = result.err.splitlines()
    assert warning.startswith(f"mailsim: warning: {path}: office 1 at [{float(at):.2f}, 0.0")
    assert f"] {said} of the line, where the report's timings need at least 0.7 m" in warning
    assert "0.7 m from a curve" in (ROOT / "docs" / "maps.md").read_text(encoding="utf-8")


def test_maps_check_finds_the_bundled_and_generated_maps_clear_of_the_curves(
    cli: Cli, write_map: Callable[..., Path]
) -> None:
    result = cli("maps", "check", *bundled_maps())
    assert (result.code, result.err) == (0, "")
    assert load_map(write_map(SMALL_MAP)).near_bends(0.7) == []  # offices exactly 0.7 m from a curve pass
    for shape, offices in (("rectangle", 8), ("rectangle", 20), ("L", 16)):
        generated = write_map(generate_map(offices=offices, colours=4, seed=1, shape=shape))
        assert load_map(generated).near_bends(0.7) == [], (shape, offices)


def test_maps_check_reports_every_problem_of_a_file(cli: Cli, write_map: Callable[..., Path]) -> None:
    broken = (
        SMALL_MAP.replace("resolution: 0.01", "resolution: 0.01\nflor: [1, 2, 3]")
        .replace("colour: blue, at: [2, 0]", "colour: bleu, at: [2, 0]")
        .replace("colour: red, at: [3, 1]", "colour: red, at: [5, 5]")
        .replace("colour: blue, at: [1.5, 2]", "colour: blue, at: [1.5, 2], length: -1")
    )
    path = write_map(broken, "broken.yaml")
    result = cli("maps", "check", path)
    assert result.code == 2
    assert result.out == ""
    assert result.err.splitlines() == [
        f"mailsim: error: {path}:3: flor: unknown key 'flor'. Did you mean 'floor'?",
        f"mailsim: error: {path}:13: offices[1].colour: unknown colour 'bleu'. Did you mean 'blue'?",
        f"mailsim: error: {path}:14: offices[2].at: [5, 5] is 3.72 m from the line; expected a point on the line",
        f"mailsim: error: {path}:15: offices[3].length: expected a number > 0; got -1",
    ]
    # run and the library still stop at the first
    one = cli("run", "--map", path, "--deliver", "0")
    assert one.err.splitlines() == [result.err.splitlines()[0]]


def test_maps_check_does_not_follow_a_bad_line_width_with_false_problems(
    cli: Cli, write_map: Callable[..., Path]
) -> None:
    # with no valid width, the offices' distance to the line cannot be judged: only the width is wrong
    for width in ("0", "true", "null", ".nan"):
        path = write_map(SMALL_MAP.replace("width: 0.03", f"width: {width}"), "w.yaml")
        result = cli("maps", "check", path)
        assert result.code == 2
        assert len(result.err.splitlines()) == 1, result.err
        assert result.err.startswith(f"mailsim: error: {path}:7: line.width: expected a number > 0; got ")


def test_a_floor_too_large_for_a_wide_patch_blames_the_patch(cli: Cli, write_map: Callable[..., Path]) -> None:
    shared = write_map(SMALL_MAP.replace("offices:", "office_size: {width: 60}\noffices:"), "wide.yaml")
    assert cli("maps", "check", shared).err.startswith(f"mailsim: error: {shared}:10: office_size.width: 60 m makes ")
    own = write_map(SMALL_MAP.replace("at: [2, 0]}", "at: [2, 0], width: 60}"), "own.yaml")
    assert cli("maps", "check", own).err.startswith(f"mailsim: error: {own}:12: offices[1].width: 60 m makes the floor")
    large = (  # the same loop, ten times as large, at the finest resolution: the path alone is too much
        SMALL_MAP.replace("resolution: 0.01", "resolution: 0.001")
        .replace("[3, 0], [3, 2], [0, 2]", "[30, 0], [30, 20], [0, 20]")
        .replace("at: [3, 1]", "at: [30, 1]")
        .replace("at: [1.5, 2]", "at: [1.5, 20]")
    )
    fine = write_map(large, "fine.yaml")
    assert cli("maps", "check", fine).err.startswith(f"mailsim: error: {fine}:2: resolution: the floor would be ")


def test_localize_takes_moves_back_anywhere_without_a_double_dash(cli: Cli) -> None:
    plain = cli("localize", "--map", GALBRAITH, "orange", "+green", "=green", "-orange", "--json")
    dashed = cli("localize", "--map", GALBRAITH, "--json", "--", "orange", "+green", "=green", "-orange")
    assert plain.code == 0, plain.err
    assert plain.out == dashed.out
    moves = [step["move"] for step in json.loads(plain.out)["steps"]]
    assert moves == ["forward", "forward", "stay", "back"]
    assert cli("localize", "--map", GALBRAITH, "-orage").err.endswith("Did you mean 'orange'?\n")


@pytest.mark.parametrize("command", [(), ("run",), ("localize",), ("sweep",), ("maps", "check"), ("maps", "new")])
def test_help_shows_no_value_after_a_flag(cli: Cli, command: tuple[str, ...]) -> None:
    result = cli(*command, "--help")
    assert result.code == 0
    assert "<bool>" not in result.out
    assert "--help" in result.out


@pytest.mark.parametrize("given", ["seven", 7.0, True])
def test_library_targets_that_are_not_office_ids_are_named(galbraith: World, given: object) -> None:
    with pytest.raises(UsageError) as info:
        check_targets(galbraith, [given])  # type: ignore[list-item]
    assert str(info.value) == f"targets {given!r}: expected office ids, whole numbers 0-10"


@pytest.mark.parametrize(("radius", "warnings"), [("0.2", 0), ("0.15", 4)])
def test_the_corner_radius_where_maps_check_starts_to_warn_is_the_documented_one(
    cli: Cli, tmp_path: Path, radius: str, warnings: int
) -> None:
    # docs/maps.md and the Galbraith map's comment: 0.2 m still checks ok, 0.15 m reads a phantom office
    copy = tmp_path / f"galbraith-{radius}.yaml"
    copy.write_text(GALBRAITH.read_text(encoding="utf-8").replace("corner_radius: 0.5", f"corner_radius: {radius}"))
    result = cli("maps", "check", copy)
    assert result.code == 0
    assert result.out.startswith(f"ok  {copy}")
    assert result.err.count("mailsim: warning:") == warnings
    assert radius in (ROOT / "docs" / "maps.md").read_text(encoding="utf-8")


def test_maps_check_warns_of_palette_colours_the_camera_cannot_tell_apart(
    cli: Cli, write_map: Callable[..., Path]
) -> None:
    path = write_map(SMALL_MAP.replace("blue: [0, 0, 255]", "blue: [254, 1, 0]"), "close.yaml")  # beside red
    result = cli("maps", "check", path)
    assert result.code == 0  # a warning: the map is valid
    [warning] = result.err.splitlines()
    assert warning.startswith(f"mailsim: warning: {path}: palette colours red [255, 0, 0] and blue [254, 1, 0] are ")
    assert warning.endswith(
        "of the time under the map's camera noise: the localizer cannot tell them apart; move them apart in RGB"
    )
    assert cli("maps", "check", write_map(SMALL_MAP, "apart.yaml")).err == ""  # red and blue: never


# --- an environment that lacks one of mailsim's dependencies --------------------------------------------


def test_the_dependency_table_is_pyprojects() -> None:
    import tomllib

    from mailsim.cli import REQUIREMENTS

    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    assert sorted(REQUIREMENTS.values()) == sorted(project["dependencies"])


def _run_without(module: str, args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    """``mailsim ARGS`` in a Python where importing ``module`` fails, as in an environment installed
    before it was a dependency."""
    code = f"import sys; sys.modules[{module!r}] = None; from mailsim.cli import main; sys.exit(main({args!r}))"
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True, check=False)


def test_a_missing_dependency_is_one_line_naming_it_and_the_fix(tmp_path: Path) -> None:
    # Without the cache, loading the map needs YAML.
    args = ["--no-cache", "run", "--map", str(GALBRAITH), "--deliver", "7", "--seed", "1", "-q"]
    done = _run_without("yaml", args, tmp_path)
    assert done.returncode == 2
    (line,) = done.stderr.strip().splitlines()
    assert line == (
        f"mailsim: error: mailsim needs pyyaml>=6.0, which is not installed in this Python ({sys.executable}); "
        "install mailsim again (python -m pip install .) or the package alone "
        "(python -m pip install 'pyyaml>=6.0')"
    )
    assert done.stdout == ""


def test_without_threadpoolctl_the_demo_runs_the_same(tmp_path: Path) -> None:
    # threadpoolctl only keeps BLAS on one thread; the camera's sums are exact, so nothing else changes.
    args = ["run", "--map", str(GALBRAITH), "--deliver", "7", "9", "0", "--seed", "1", "--json", "-q"]
    without, with_it = _run_without("threadpoolctl", args, tmp_path), _run_without("no_such_module", args, tmp_path)
    assert (without.returncode, with_it.returncode) == (0, 0), without.stderr
    runs = [{k: v for k, v in json.loads(done.stdout).items() if k != "wall_time_s"} for done in (without, with_it)]
    assert runs[0] == runs[1]
    assert json.loads(without.stdout)["success"] is True


def test_the_program_freezes_its_start_up_and_an_in_process_call_leaves_the_collector_as_it_was(cli: Cli) -> None:
    import gc

    assert cli("--version").code == 0
    assert gc.isenabled()
    assert gc.get_freeze_count() == 0  # a caller's garbage is collected as before
    code = "import gc, sys; from mailsim.cli import main; sys.argv = ['mailsim', '--version']; main(); "
    code += "print(gc.isenabled(), gc.get_freeze_count() > 0)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.splitlines() == [f"mailsim {__version__}", "True True"]
    # run imports the simulator inside the command (after a ROS node's process has started): frozen too
    code = "import gc, sys; from mailsim.cli import main; import mailsim.cli.run; "
    argv = ["mailsim", *map(str, DEMO), "--max-time", "0.1", "-q"]
    code += f"sys.argv = {argv!r}; main(); "
    code += "import mailsim.episode as e; print(gc.is_tracked(vars(e)), any(o is vars(e) for o in gc.get_objects()))"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.stdout.splitlines()[-1] == "True False", done.stderr  # its module is tracked, and frozen


def test_json_that_cannot_be_written_leaves_no_partial_output() -> None:
    import io

    from mailsim.cli.common import print_json

    out = io.StringIO()
    with pytest.raises(ValueError, match="JSON compliant"):
        print_json({"steps": 3, "reward": math.nan}, out)
    assert out.getvalue() == ""
