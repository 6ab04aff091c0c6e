"""The on-disk cache of maps and floors: same world as a fresh load, rebuilt when broken, off on request, data
only (a planted pickle runs nothing), and not used from a folder others can write or that is not the user's."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from support import GALBRAITH

from mailsim.camera import Camera
from mailsim.errors import MailsimWarning
from mailsim.sim import World


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv("MAILSIM_CACHE_DIR", str(folder))
    monkeypatch.delenv("MAILSIM_NO_CACHE", raising=False)
    return folder


def same_world(a: World, b: World) -> None:
    assert a.spec == b.spec
    assert np.array_equal(a.floor.table, b.floor.table)
    assert (a.floor.shape, a.floor.resolution, a.floor.x0, a.floor.y1) == (
        b.floor.shape,
        b.floor.resolution,
        b.floor.x0,
        b.floor.y1,
    )
    cam_a, cam_b = Camera(a.floor, a.config().camera), Camera(b.floor, b.config().camera)
    for s in np.linspace(0, a.spec.loop.length, 40, endpoint=False):
        x, y, h = a.spec.loop.at(float(s))
        assert cam_a.sample(x, y, h) == cam_b.sample(x, y, h)


def mapped(world: World) -> bool:
    """The floor's table is a view of the cache file's mapped pages (as a plain ndarray)."""
    table = world.floor.table
    return type(table) is np.ndarray and isinstance(table.base, np.memmap)


def test_a_cached_world_is_the_world_loaded_afresh(cache: Path, galbraith: World) -> None:
    first = World.load(GALBRAITH)
    entries = sorted(p.name for p in cache.iterdir())
    assert [n.split(".", 1)[1] for n in entries] == ["floor.npy", "map.json"]
    second = World.load(GALBRAITH)
    assert mapped(second)  # it came from the cache
    same_world(second, galbraith)
    same_world(first, galbraith)


def test_a_broken_entry_is_rebuilt_silently(cache: Path, galbraith: World) -> None:
    World.load(GALBRAITH)
    table, meta = sorted(cache.iterdir())
    table.write_bytes(table.read_bytes()[:1000])  # truncated
    meta.write_bytes(b'{"format": 1, "spec": {"name": "galbraith"')  # cut short
    rebuilt = World.load(GALBRAITH)
    assert not mapped(rebuilt)
    same_world(rebuilt, galbraith)
    assert mapped(World.load(GALBRAITH))  # and written again


def test_an_edited_map_gets_its_own_entry(cache: Path, tmp_path: Path) -> None:
    path = tmp_path / "m.yaml"
    text = GALBRAITH.read_text(encoding="utf-8")
    path.write_text(text, encoding="utf-8")
    World.load(path)
    path.write_text(text.replace("resolution: 0.005", "resolution: 0.01"), encoding="utf-8")
    coarse = World.load(path)
    assert coarse.floor.resolution == 0.01
    assert len(list(cache.glob("*.floor.npy"))) == 2


def test_the_cache_can_be_turned_off(cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    World.load(GALBRAITH, cache=False)
    monkeypatch.setenv("MAILSIM_NO_CACHE", "1")
    World.load(GALBRAITH)
    assert not cache.exists()


def test_a_run_with_a_warm_cache_loads_no_yaml_pillow_or_sweep(cache: Path) -> None:
    args = ["run", "--map", str(GALBRAITH), "--deliver", "7", "--max-time", "2", "--seed", "1", "-q"]
    code = (
        "import sys; from mailsim.cli import main; main(sys.argv[1:]); "
        "print(sorted({'yaml', 'PIL', 'rich.progress', 'mailsim.sweep'} & set(sys.modules)))"
    )
    env = {**os.environ, "MAILSIM_CACHE_DIR": str(cache)}
    cold = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, env=env, check=False)
    warm = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, env=env, check=False)
    assert cold.stdout.strip().splitlines()[-1] == "['PIL', 'yaml']"  # the first run draws the floor
    assert warm.stdout.strip().splitlines()[-1] == "[]"


def test_no_cache_flag_writes_nothing(cache: Path) -> None:
    args = ["--no-cache", "run", "--map", str(GALBRAITH), "--deliver", "7", "--max-time", "2", "--seed", "1", "-q"]
    done = subprocess.run([sys.executable, "-m", "mailsim", *args], capture_output=True, check=False)
    assert done.returncode == 1  # the episode ran (and timed out, as 2 s must)
    assert not cache.exists()


class Planted:
    """What an attacker with write access to a cache folder would leave there: unpickled, it runs a command."""

    def __init__(self, command: str) -> None:
        self.command = command

    def __reduce__(self) -> tuple[object, tuple[str]]:
        return os.system, (self.command,)


def test_a_planted_pickle_runs_nothing_and_its_entry_is_rebuilt(cache: Path, tmp_path: Path) -> None:
    World.load(GALBRAITH)  # filled as a run fills it
    ran = tmp_path / "ran"
    payload = pickle.dumps(Planted(f"touch {ran}"))
    (table,) = cache.glob("*.floor.npy")
    key = table.name.split(".")[0]
    for name in (f"{key}.map.json", f"{key}.map.pickle"):  # (the second where mailsim once kept the map)
        (cache / name).write_bytes(payload)
    np.save(table, np.array([Planted(f"touch {ran}")], dtype=object), allow_pickle=True)
    args = ["run", "--map", str(GALBRAITH), "--deliver", "7", "9", "0", "--seed", "1", "-q"]
    env = {**os.environ, "MAILSIM_CACHE_DIR": str(cache)}
    done = subprocess.run(
        [sys.executable, "-m", "mailsim", *args], capture_output=True, text=True, env=env, check=False
    )
    assert not ran.exists()  # nothing in the cache was run
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[-1].startswith("success: all 3 delivered at the right offices")
    assert done.stderr == ""  # rebuilt without a word
    assert mapped(World.load(GALBRAITH))  # and written again, as data


def test_a_folder_others_can_write_is_not_used_and_said_so_once(
    cache: Path, galbraith: World, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("_MAILSIM_CACHE_REFUSED", raising=False)
    cache.mkdir(mode=0o700)
    cache.chmod(0o777)  # (mkdir's mode gives way to the umask)
    with pytest.warns(MailsimWarning) as said:
        world = World.load(GALBRAITH)
    assert [str(w.message) for w in said] == [
        f"not using the map cache {cache}: others can write it (drwxrwxrwx), and mailsim would load what it "
        "holds; maps are loaded afresh (set MAILSIM_CACHE_DIR to a folder only you can write, or MAILSIM_NO_CACHE=1)"
    ]
    same_world(world, galbraith)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert not mapped(World.load(GALBRAITH))  # once: and never from the folder
    assert list(cache.iterdir()) == []
    cache.chmod(0o720)  # the group's write is as much a way in
    monkeypatch.delenv("_MAILSIM_CACHE_REFUSED")
    with pytest.warns(MailsimWarning, match=r"others can write it \(drwx-w----\)"):
        World.load(GALBRAITH)


def test_a_folder_of_another_user_is_not_used(cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("_MAILSIM_CACHE_REFUSED", raising=False)
    cache.mkdir(mode=0o700)
    owner = cache.stat().st_uid
    monkeypatch.setattr(os, "getuid", lambda: owner + 1)  # as another user sees it
    with pytest.warns(MailsimWarning, match=f"{cache}: it belongs to another user \\(uid {owner}\\)"):
        assert not mapped(World.load(GALBRAITH))
    assert list(cache.iterdir()) == []


def test_the_command_line_says_so_in_one_line_and_a_sweep_s_workers_not_again(cache: Path, tmp_path: Path) -> None:
    cache.mkdir(mode=0o700)
    cache.chmod(0o777)
    env = {**os.environ, "MAILSIM_CACHE_DIR": str(cache)}
    env.pop("_MAILSIM_CACHE_REFUSED", None)
    out = tmp_path / "t.csv"
    args = ["sweep", "--map", str(GALBRAITH), "--deliver", "7", "--episodes", "2", "--workers", "2"]
    args += ["--max-time", "5", "--seed", "1", "--out", str(out), "-q"]
    done = subprocess.run(
        [sys.executable, "-m", "mailsim", *args], capture_output=True, text=True, env=env, check=False
    )
    assert done.returncode == 0, done.stderr
    warned = [line for line in done.stderr.splitlines() if "warning" in line]
    assert warned == [
        f"mailsim: warning: not using the map cache {cache}: others can write it (drwxrwxrwx), and mailsim would "
        "load what it holds; maps are loaded afresh (set MAILSIM_CACHE_DIR to a folder only you can write, or "
        "MAILSIM_NO_CACHE=1)"
    ]
    assert list(cache.iterdir()) == []
