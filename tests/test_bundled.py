"""Bundled maps: resolved by name from any directory, listed by ``maps list``, each one a valid, clean map."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest
from support import GALBRAITH, ROOT, SMALL_MAP, CliResult

from mailsim.errors import MapError
from mailsim.world.bundled import bundled_maps, map_name, resolve_map
from mailsim.world.mapspec import load_map

Cli = Callable[..., CliResult]

NAMES = ["galbraith", "galbraith-2020-starter", "l-building", "lab-2022"]
LISTED = "galbraith, galbraith-2020-starter, l-building, lab-2022"


def test_the_bundled_maps_are_the_repositorys_maps_folder() -> None:
    maps = bundled_maps()
    assert list(maps) == NAMES
    assert sorted(p.name for p in maps.values()) == sorted(p.name for p in (ROOT / "maps").glob("*.yaml"))


@pytest.mark.parametrize("name", NAMES)
def test_each_bundled_map_is_named_and_described_as_its_file(name: str) -> None:
    spec = load_map(name)
    assert spec.name == name
    assert spec.description
    assert spec.source == str(bundled_maps()[name])


@pytest.mark.parametrize("ref", ["galbraith", "galbraith.yaml", "galbraith.yml"])
def test_a_name_resolves_from_any_directory(ref: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert resolve_map(ref) == bundled_maps()["galbraith"]
    assert load_map(ref).name == "galbraith"


def test_a_path_that_exists_wins_over_a_bundled_name(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "galbraith.yaml").write_text(SMALL_MAP, encoding="utf-8")
    assert load_map("galbraith.yaml").name == "small"  # the file here
    assert load_map("galbraith").name == "galbraith"  # no file of that name: the bundled map
    assert load_map(GALBRAITH).source == str(GALBRAITH)


def test_a_path_with_a_folder_is_never_a_name() -> None:
    assert map_name("maps/galbraith.yaml") is None
    assert map_name("./galbraith") is None
    assert map_name("galbraith") == "galbraith"


MISSES = {
    "nope": f"nope: no such file, nor a bundled map of that name; expected a map file or a bundled map ({LISTED}).",
    "galbrath.yaml": (
        "galbrath.yaml: no such file, nor a bundled map of that name; expected a map file or a bundled map "
        f"({LISTED}). Did you mean 'galbraith'?"
    ),
    "maps/galbraith.yaml": (  # tried from a folder without a maps/ folder in it
        "maps/galbraith.yaml: no such file, nor a bundled map of that name; expected a map file or a bundled "
        f"map ({LISTED}). Did you mean 'galbraith'?"
    ),
    "lab-2020": (
        "lab-2020: no such file, nor a bundled map of that name; expected a map file or a bundled map "
        f"({LISTED}). Did you mean 'lab-2022'?"
    ),
}


@pytest.mark.parametrize("ref", list(MISSES))
def test_a_miss_names_the_bundled_maps(ref: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(MapError) as info:
        load_map(ref)
    assert str(info.value) == MISSES[ref]


def test_a_miss_beside_a_map_file_of_its_name_suggests_it(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "sub").mkdir()
    for name in ("m.yaml", "sub/galbraith.yml", "lab-2020.yaml.yaml"):
        (tmp_path / name).write_text(SMALL_MAP, encoding="utf-8")
    for ref, meant in (("m", "m.yaml"), ("sub/galbraith", "sub/galbraith.yml"), ("lab-2020.yaml", "lab-2022")):
        with pytest.raises(MapError) as info:
            load_map(ref)
        assert str(info.value).endswith(f"({LISTED}). Did you mean {meant!r}?"), ref


_SWEEP_OUT = ("--set", "sim.max_time=1", "--out", "table.csv")
COMMANDS: dict[str, tuple[tuple[str, ...], int]] = {
    "run": (("run", "--map", "{m}", "--deliver", "7", "--seed", "1", "--max-time", "1", "-q"), 1),  # times out
    "localize": (("localize", "--map", "{m}", "orange"), 0),
    "render": (("render", "--map", "{m}", "--out", "map.png", "--scale", "0.1"), 0),
    "config": (("config", "--map", "{m}"), 0),
    "maps check": (("maps", "check", "{m}"), 0),
    "sweep": (
        ("sweep", "--map", "{m}", "--deliver", "7", "--episodes", "1", "--seed", "1", "--workers", "1", *_SWEEP_OUT),
        0,
    ),
}


@pytest.mark.parametrize("command", list(COMMANDS))
@pytest.mark.parametrize("ref", ["galbraith", "galbraith.yaml"])
def test_every_command_that_reads_a_map_resolves_a_name(
    cli: Cli, command: str, ref: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)  # no maps/ here
    args, code = COMMANDS[command]
    result = cli(*(a.replace("{m}", ref) for a in args))
    assert (result.code, "error:" in result.err) == (code, False), result.err


def test_every_command_that_reads_a_map_says_the_same_on_a_miss(
    cli: Cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    expected = f"mailsim: error: {MISSES['galbrath.yaml']}\n"
    for command, (args, _) in COMMANDS.items():
        result = cli(*(a.replace("{m}", "galbrath.yaml") for a in args))
        assert (result.code, result.err) == (2, expected), command


# --- maps list ------------------------------------------------------------------------------------------


def test_maps_list_shows_every_bundled_map(cli: Cli) -> None:
    result = cli("maps", "list")
    assert result.code == 0
    lines = result.out.splitlines()
    assert lines[0].split() == ["name", "offices", "colours", "loop", "(m)", "doors", "description"]
    rows = {line.split()[0]: line for line in lines[1:] if line and not line.startswith("4 bundled")}
    assert list(rows) == NAMES
    assert rows["galbraith"].split()[:7] == ["galbraith", "11", "green,", "orange,", "purple,", "yellow", "17.54"]
    assert "inside   ROB301 mail-delivery loop, Galbraith Building (seed report, Figure 1)" in rows["galbraith"]
    assert rows["l-building"].split()[1] == "16"
    assert " outside " in rows["l-building"]
    assert "red, green, blue, yellow" in rows["lab-2022"]
    assert lines[-1] == "4 bundled maps; use one with --map NAME, e.g. --map galbraith"


def test_maps_list_json_is_one_object_for_scripts(cli: Cli) -> None:
    result = cli("maps", "list", "--json")
    assert result.code == 0
    maps = json.loads(result.out)["maps"]
    assert [m["name"] for m in maps] == NAMES
    starter = maps[1]
    assert starter == {
        "name": "galbraith-2020-starter",
        "offices": 11,
        "colours": ["green", "orange", "purple", "yellow"],
        "palette": {
            "green": [72, 255, 72],
            "orange": [255, 144, 0],
            "purple": [145, 145, 255],
            "yellow": [255, 255, 0],
        },
        "loop_m": 17.542,
        "doors": "inside",
        "description": starter["description"],
        "path": str(bundled_maps()["galbraith-2020-starter"]),
    }
    assert {m["doors"] for m in maps} == {"inside", "outside"}


# --- what every bundled map promises --------------------------------------------------------------------


@pytest.mark.parametrize("name", NAMES)
def test_maps_check_passes_every_bundled_map_without_a_warning(cli: Cli, name: str) -> None:
    result = cli("maps", "check", name)
    assert (result.code, result.err) == (0, "")
    assert result.out.startswith(f"ok  {name}: {name}, ")


def test_the_starter_map_has_the_2020_starter_codes_colour_order_and_codes() -> None:
    spec = load_map("galbraith-2020-starter")
    assert spec.office_colours == (3, 0, 1, 2, 2, 0, 1, 2, 3, 0, 1)  # the starter's color_maps
    assert list(spec.palette.items()) == [
        ("green", (72, 255, 72)),
        ("orange", (255, 144, 0)),
        ("purple", (145, 145, 255)),
        ("yellow", (255, 255, 0)),
    ]
    galbraith = load_map("galbraith")
    assert [o.s for o in spec.offices] == [o.s for o in galbraith.offices]  # the same building
    assert spec.path == galbraith.path


def test_the_lab_map_has_the_2022_starter_codes_palette_and_order() -> None:
    spec = load_map("lab-2022")
    assert spec.office_colours == (3, 0, 1, 2, 2, 0, 1, 2, 3, 0, 1)
    assert list(spec.palette.items()) == [
        ("red", (167, 146, 158)),
        ("green", (163, 184, 100)),
        ("blue", (173, 166, 171)),
        ("yellow", (167, 170, 117)),
    ]


def test_the_l_building_is_larger_non_square_with_a_concave_corner_and_doors_outside() -> None:
    spec = load_map("l-building")
    assert len(spec.offices) >= 15
    assert len(spec.palette) == 5
    assert spec.doors == "outside"
    assert spec.inward == -1.0  # the robot turns right to deliver
    assert len(spec.path) == 6
    turns = [
        (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])
        for a, b, c in zip(spec.path, spec.path[1:] + spec.path[:1], spec.path[2:] + spec.path[:2], strict=True)
    ]
    assert sum(t < 0 for t in turns) == 1  # one right turn on a counter-clockwise loop: a concave corner


def test_resolving_a_bundled_name_imports_no_resource_machinery(tmp_path: Path) -> None:
    # importlib.resources would bring zipfile and tempfile into every start that names a map.
    code = (
        "import sys; from mailsim.world.bundled import resolve_map; print(resolve_map('galbraith').name); "
        "print(sorted({'importlib.resources', 'zipfile'} & set(sys.modules)))"
    )
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True)
    assert done.stdout.splitlines() == ["galbraith.yaml", "[]"]


def test_messages_name_a_bundled_map_by_its_name_and_a_copy_by_its_path(tmp_path: Path) -> None:
    copy = tmp_path / "galbraith.yaml"
    copy.write_bytes(GALBRAITH.read_bytes())
    assert load_map("galbraith").shown == "galbraith"
    assert load_map(copy).shown == str(copy)  # the same name and text, but not the bundled file
