"""The on-disk cache of maps and floors: same world as a fresh load, rebuilt when broken, off on request."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from support import GALBRAITH

from mailsim.camera import Camera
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
    assert [n.split(".", 1)[1] for n in entries] == ["floor.npy", "map.pickle"]
    second = World.load(GALBRAITH)
    assert mapped(second)  # it came from the cache
    same_world(second, galbraith)
    same_world(first, galbraith)


def test_a_broken_entry_is_rebuilt_silently(cache: Path, galbraith: World) -> None:
    World.load(GALBRAITH)
    table, meta = sorted(cache.iterdir())
    table.write_bytes(table.read_bytes()[:1000])  # truncated
    meta.write_bytes(b"not a pickle")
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
