"""Shell completion through Typer's own machinery: commands, options, config keys and map names."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from mailsim.cli import main
from mailsim.config import config_keys
from mailsim.plan import PLANNERS
from mailsim.presets import PRESETS

BIN = Path(sys.executable).parent


def _complete(words: str, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> list[str]:
    """What bash would be offered for the last word of ``words`` (a trailing space: a new, empty word)."""
    parts = words.split(" ")
    monkeypatch.setenv("_MAILSIM_COMPLETE", "complete_bash")
    monkeypatch.setenv("COMP_WORDS", words)
    monkeypatch.setenv("COMP_CWORD", str(len(parts) - 1))
    with pytest.raises(SystemExit) as done:  # click's completion ends the process, as it does in a shell
        main([])
    assert done.value.code == 0
    return capsys.readouterr().out.splitlines()


CASES = {
    "commands": ("mailsim ", ["run", "localize", "maps", "render", "config", "sweep"]),
    "a command": ("mailsim ma", ["maps"]),
    "maps commands": ("mailsim maps ", ["check", "list", "new"]),
    "options": ("mailsim run --ma", ["--map", "--max-time"]),
    "a config key": ("mailsim run --set camera.rgb", ["camera.rgb_noise="]),
    "keys of a section": ("mailsim sweep --set start.", [k + "=" for k in config_keys() if k.startswith("start.")]),
    "a map name": ("mailsim run --map gal", ["galbraith", "galbraith-2020-starter"]),
    "map names after maps check": ("mailsim maps check la", ["lab-2022"]),
    "map names for config": ("mailsim config --map l-", ["l-building"]),
    "a map file here": ("mailsim localize --map mi", ["mine.yaml"]),
    "map files in a folder": ("mailsim run --map sub/", ["sub/deep/", "sub/other.yml"]),
    "a key to vary": ("mailsim sweep --vary camera.rgb", ["camera.rgb_noise="]),
    "the planners to vary": (
        "mailsim sweep --vary controller.planner=",
        [f"controller.planner={p}" for p in PLANNERS],
    ),
    "the next planner": ("mailsim sweep --vary controller.planner=loop,ex", ["controller.planner=loop,expected"]),
    "the planners not yet listed": (
        "mailsim sweep --vary controller.planner=likely,",
        ["controller.planner=likely,loop", "controller.planner=likely,expected"],
    ),
    "a planner to set": ("mailsim run --set controller.planner=li", ["controller.planner=likely"]),
    "planners": ("mailsim run --planner ", list(PLANNERS)),
    "a planner": ("mailsim sweep --planner ex", ["expected"]),
    "noise presets and files": ("mailsim run --noise ", [*PRESETS, "mine.yaml", "sub/"]),
    "a noise preset": ("mailsim ros --noise cou", ["course2020"]),
}


@pytest.mark.parametrize("case", list(CASES))
def test_completion_offers(
    case: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "mine.yaml").write_text("", encoding="utf-8")
    (tmp_path / "mine.txt").write_text("", encoding="utf-8")  # not a map file: not offered
    (tmp_path / "sub" / "deep").mkdir(parents=True)
    (tmp_path / "sub" / "other.yml").write_text("", encoding="utf-8")
    words, expected = CASES[case]
    offered = _complete(words, monkeypatch, capsys)
    if case == "commands":
        assert set(expected) <= set(offered)
    else:
        assert offered == expected


def test_every_config_key_completes_after_set(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _complete("mailsim run --set ", monkeypatch, capsys) == [f"{key}=" for key in config_keys()]


@pytest.mark.skipif(shutil.which("bash") is None, reason="no bash")
def test_bash_completes_map_names_with_the_installed_script(tmp_path: Path) -> None:
    # The script Typer installs, sourced by a real bash, asked as bash asks on TAB.
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}"}
    env["_TYPER_COMPLETE_TEST_DISABLE_SHELL_DETECTION"] = "1"  # name the shell instead of detecting it
    script = subprocess.run(
        ["mailsim", "--show-completion", "bash"], env=env, capture_output=True, text=True, check=True, timeout=60
    ).stdout
    assert "complete -o default -F _mailsim_completion mailsim" in script
    (tmp_path / "completion.sh").write_text(script, encoding="utf-8")
    probe = (
        "source ./completion.sh; COMP_WORDS=(mailsim run --map gal); COMP_CWORD=3; "
        '_mailsim_completion mailsim; printf "%s\\n" "${COMPREPLY[@]}"'
    )
    done = subprocess.run(
        ["bash", "--norc", "-c", probe], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60
    )
    assert done.stdout.splitlines() == ["galbraith", "galbraith-2020-starter"], done.stderr


def test_install_completion_writes_typers_script_for_the_shell(tmp_path: Path) -> None:
    env = {**os.environ, "HOME": str(tmp_path), "_TYPER_COMPLETE_TEST_DISABLE_SHELL_DETECTION": "1"}
    done = subprocess.run(
        [BIN / "mailsim", "--install-completion", "bash"], env=env, capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 0, done.stderr
    assert "bash completion installed in" in done.stdout
    installed = tmp_path / ".bash_completions" / "mailsim.sh"
    assert "_MAILSIM_COMPLETE=complete_bash" in installed.read_text(encoding="utf-8")
    assert str(installed) in (tmp_path / ".bashrc").read_text(encoding="utf-8")
