"""The simulation core: worlds, phantom offices, the floor's edge."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import pytest
from support import SMALL_MAP

from mailsim.config import apply_settings, parse_setting
from mailsim.errors import ConfigError, UsageError
from mailsim.robot import Command
from mailsim.sim import Simulation, World


def test_the_galbraith_line_never_reads_as_an_office(galbraith: World) -> None:
    assert galbraith.phantom_offices() == []


def test_sharp_corners_read_as_phantom_offices(write_map: Callable[..., Path]) -> None:
    world = World.load(write_map(SMALL_MAP.replace("corner_radius: 0.3", "corner_radius: 0")))
    phantoms = world.phantom_offices()
    assert [(round(x, 2), round(y, 2)) for x, y, _ in phantoms] == [(0, 0), (3, 0), (3, 2), (0, 2)]
    assert all(darkest <= 210 for _, _, darkest in phantoms)
    # The same map with the threshold lowered below what the corners read has none.
    lenient = world.config([parse_setting("controller.office_threshold=150")])
    assert world.phantom_offices(lenient) == []


def test_a_camera_reaching_past_the_floor_is_refused(galbraith: World) -> None:
    config = apply_settings(galbraith.config(), [parse_setting("camera.width=3")])
    with pytest.raises(ConfigError, match=r"^camera: the view reaches 1\.65 m from the axle"):
        Simulation(galbraith, config)


def test_driving_past_the_floor_marks_the_simulation_off_the_map(galbraith: World) -> None:
    sim = Simulation(galbraith, galbraith.config())
    reading = sim.reset(0)
    assert not sim.off_map
    assert reading.line_idx != 0
    for _ in range(2000):  # 0.26 m/s straight out from the bottom edge, towards -y
        reading = sim.step(Command(0.26, -1.82) if sim.steps < 43 else Command(0.26, 0.0))
        if sim.off_map:
            break
    assert sim.off_map
    assert reading.rgb == (255.0, 255.0, 255.0)
    assert reading.line_idx == 0


def test_a_start_between_the_patches_has_no_patch_in_the_camera_s_view(galbraith: World) -> None:
    from mailsim.layers import layered_settings

    def first_views(at: str) -> list[tuple[float, tuple[float, float, float]]]:
        config = galbraith.config(layered_settings(noise="none", start=at))
        views = []
        for seed in range(60):
            sim = Simulation(galbraith, config)
            reading = sim.reset(seed)
            views.append((sim.start_at, reading.rgb))
        return views

    between, anywhere = first_views("between"), first_views("random")
    assert all(min(rgb) > 210 for _, rgb in between)  # floor and line only: no office's colour
    assert any(min(rgb) <= 210 for _, rgb in anywhere)  # where a random start can begin
    starts = [at for at, _ in between]
    assert len(set(starts)) == 60  # drawn, one per seed
    assert starts == [at for at, _ in first_views("between")]  # and the same for the same seeds
    spec, length = galbraith.spec, galbraith.spec.loop.length
    gaps = spec.gaps(galbraith.config().camera.reach)
    for at in starts:  # each within a gap between two patches (the last one wraps past the loop's end)
        s = spec.position_s(at)
        assert any(lo <= t <= hi for lo, hi in gaps for t in (s, s + length))
    assert len({math.floor(at) for at in starts}) >= 5  # gaps all round the loop


def test_a_map_with_no_place_between_its_patches_refuses_a_start_between_them(galbraith: World) -> None:
    from mailsim.sim import _start_position

    assert galbraith.spec.gaps(5.0) == []  # every place within 5 m of a patch
    with pytest.raises(UsageError, match="between: galbraith has no place where the camera sees no office patch"):
        _start_position("between", galbraith.spec, 5.0, 0.5)


DENSE_OFFICES = ["[0.5, 0]", "[1.2, 0]", "[1.9, 0]", "[2.6, 0]", "[3, 0.7]", "[3, 1.4]", "[2.4, 2]", "[1.7, 2]"]
DENSE_OFFICES += ["[1.0, 2]", "[0.3, 2]", "[0, 1.2]", "[0, 0.5]"]


def test_a_start_between_patches_on_a_map_without_room_between_them_is_refused_with_where_it_was_set(
    write_map: Callable[..., Path],
) -> None:
    offices = "".join(f"  - {{colour: {('red', 'blue')[i % 2]}, at: {at}}}\n" for i, at in enumerate(DENSE_OFFICES))
    path = write_map(SMALL_MAP.split("offices:")[0] + "offices:\n" + offices, "dense.yaml")
    world = World.load(path)
    world.config([parse_setting("start.at=between")])  # 11 mm at one corner: room enough
    with pytest.raises(ConfigError) as caught:  # a camera that sees farther: none
        world.config([parse_setting("camera.ahead=0.2"), parse_setting("start.at=between")])
    assert str(caught.value) == (
        f"settings: start.at: between: {path} has no place where the camera sees no office patch; "
        "expected a position in office units or 'random'"
    )
