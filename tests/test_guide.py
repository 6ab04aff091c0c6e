"""docs/controllers.md runs: its worked examples are taken from the page itself and run, rendered and
swept as the page says, and its snippets are executed, so the guide cannot go stale."""

from __future__ import annotations

import contextlib
import io
import json
import re
from collections.abc import Callable
from pathlib import Path

import pytest
from support import ROOT, CliResult

GUIDE = ROOT / "docs" / "controllers.md"
BLOCK = re.compile(r"<!-- (file: (?P<name>\S+)|run) -->\n```python\n(?P<code>.*?)```", re.S)

Cli = Callable[..., CliResult]


def blocks() -> list[tuple[str | None, str]]:
    """(file name or None for a snippet to run, code) of every marked block of the guide."""
    return [(m["name"], m["code"]) for m in BLOCK.finditer(GUIDE.read_text(encoding="utf-8"))]


@pytest.fixture(scope="module")
def examples(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The guide's example files, written as a reader would save them."""
    folder = tmp_path_factory.mktemp("guide")
    for name, code in blocks():
        if name is not None:
            (folder / name).write_text(code, encoding="utf-8")
    return folder


def test_the_guide_has_two_worked_examples_and_snippets() -> None:
    names = [name for name, _ in blocks()]
    assert [n for n in names if n] == ["stop_and_look.py", "back_for_one.py"]
    assert names.count(None) >= 2


@pytest.mark.parametrize("index", range(len([n for n, _ in blocks() if n is None])))
def test_the_guides_snippets_run(index: int, monkeypatch: pytest.MonkeyPatch) -> None:
    code = [c for n, c in blocks() if n is None][index]
    monkeypatch.chdir(ROOT)  # the snippets name maps/galbraith.yaml from the project's root
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, f"{GUIDE}:snippet{index}", "exec"), {})  # the guide's own code, as a reader runs it
    if "print(" in code:
        assert out.getvalue().strip()


def test_worked_example_1_runs_renders_and_sweeps(cli: Cli, examples: Path, tmp_path: Path) -> None:
    spec = f"{examples}/stop_and_look.py:StopAndLook"
    run = cli("run", "--map", "galbraith", "--deliver", "7", "9", "0", "--seed", "1", "--controller", spec, "--json")
    assert run.code == 0, run.err
    data = json.loads(run.out)
    assert [d["office"] for d in data["deliveries"]] == [7, 9, 0]
    assert (data["end_reason"], f"{data['finish_time_s']:.1f}") == ("done", "194.9")
    assert f"{data['finish_time_s']:.1f} s on the demo's seed" in GUIDE.read_text(encoding="utf-8")
    png = tmp_path / "look.png"
    assert cli("run", "--map", "galbraith", "--deliver", "7", "--seed", "1", "--controller", spec,
               "--render", png, "-q").code == 0  # fmt: skip
    assert png.stat().st_size > 0
    out = tmp_path / "look.csv"
    sweep = cli("sweep", "--map", "galbraith", "--deliver", "7", "--episodes", "2", "--seed", "1",
                "--controller", spec, "--workers", "1", "--out", out, "--json", "-q")  # fmt: skip
    assert sweep.code == 0, sweep.err
    assert json.loads(sweep.out)["errors"] == 0


def test_worked_example_2_turns_for_the_office_just_passed_and_races_in_a_sweep(
    cli: Cli, examples: Path, tmp_path: Path
) -> None:
    spec = f"{examples}/back_for_one.py:BackForOne"
    run = cli("run", "--map", "galbraith", "--deliver", "3", "--seed", "1", "--planner", spec, "--json")
    assert run.code == 0, run.err
    data = json.loads(run.out)
    assert [e["direction"] for e in data["events"] if e["kind"] == "turned"] == ["back"]
    (delivery,) = data["deliveries"]
    assert (delivery["office"], f"{delivery['t']:.1f}") == (3, "80.3")
    assert f"delivers at office 3 at {delivery['t']:.1f} s" in GUIDE.read_text(encoding="utf-8")
    out = tmp_path / "race.csv"
    race = f"controller.planner=loop,{spec}"
    sweep = cli("sweep", "--map", "galbraith", "--deliver", "random:1", "--episodes", "1", "--seed", "1",
                "--vary", race, "--workers", "1", "--out", out, "--json", "-q")  # fmt: skip
    assert sweep.code == 0, sweep.err
    assert [c["errors"] for c in json.loads(sweep.out)["cells"]] == [0, 0]
