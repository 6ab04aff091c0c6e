"""The rasterised floor: metre <-> pixel transform, line coverage, office colours and ids, the gather table."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from support import SMALL_MAP

from mailsim.sim import World
from mailsim.world.mapspec import load_map
from mailsim.world.raster import COVER_SCALE, Floor, rasterise


def pixel_at(floor: Floor, x: float, y: float) -> tuple[int, int]:
    """(row, col) of the pixel that holds world point (x, y)."""
    col, row = floor.to_pixel(x, y)
    return math.floor(row), math.floor(col)


# --- the transform ------------------------------------------------------------------------------------


@settings(max_examples=50, deadline=None)
@given(x=st.floats(-1.0, 6.0), y=st.floats(-1.0, 6.0))
def test_to_pixel_and_to_world_round_trip(galbraith: World, x: float, y: float) -> None:
    floor = galbraith.floor
    col, row = floor.to_pixel(x, y)
    assert floor.to_world(col, row) == pytest.approx((x, y), abs=1e-12)
    assert floor.to_pixel(*floor.to_world(col, row)) == pytest.approx((col, row), abs=1e-9)


def test_pixel_axes_point_right_and_down(galbraith: World) -> None:
    floor = galbraith.floor
    res = floor.resolution
    assert floor.to_pixel(floor.x0, floor.y1) == pytest.approx((0.0, 0.0))
    assert floor.to_world(1.0, 0.0) == pytest.approx((floor.x0 + res, floor.y1))  # col -> +x
    assert floor.to_world(0.0, 1.0) == pytest.approx((floor.x0, floor.y1 - res))  # row -> -y


def test_floor_covers_the_loop_with_a_margin(galbraith: World) -> None:
    floor = galbraith.floor
    h, w = floor.shape
    assert floor.rgb.shape == (h, w, 3)
    assert floor.rgb.dtype == np.uint8
    for channel in (floor.line, floor.office, floor.office_id):
        assert channel.shape == (h, w)
        assert channel.dtype == np.float32
    x_min, x_max, y_min, y_max = floor.bounds
    reach = 0.2 + 0.75  # half an office's width plus the margin
    assert x_min <= -reach
    assert x_max >= 4.6 + reach
    assert y_min <= -reach
    assert y_max >= 4.6 + reach
    assert x_max - x_min == pytest.approx(w * floor.resolution)


def test_rasterise_at_another_resolution(write_map: Callable[[str], Path]) -> None:
    spec = load_map(write_map(SMALL_MAP))
    fine, coarse = rasterise(spec), rasterise(spec, resolution=0.02)
    assert fine.resolution == 0.01
    assert coarse.resolution == 0.02
    assert coarse.shape == pytest.approx((fine.shape[0] / 2, fine.shape[1] / 2), abs=1)


# --- the line -----------------------------------------------------------------------------------------


def line_area_expected(world: World) -> float:
    spec = world.spec
    return spec.line_width * (spec.loop.length - sum(o.length for o in spec.offices))


def test_line_area_is_width_times_the_uncovered_length(galbraith: World) -> None:
    floor = galbraith.floor
    area = float(floor.line.sum(dtype=np.float64)) * floor.resolution**2
    assert area == pytest.approx(line_area_expected(galbraith), rel=0.01)


def test_line_area_with_sharp_corners(write_map: Callable[[str], Path]) -> None:
    text = SMALL_MAP.replace("resolution: 0.01", "resolution: 0.005").replace("corner_radius: 0.3", "corner_radius: 0")
    world = World.load(write_map(text))
    area = float(world.floor.line.sum(dtype=np.float64)) * world.floor.resolution**2
    assert world.spec.loop.length == pytest.approx(10.0)
    assert area == pytest.approx(line_area_expected(world), rel=0.01)
    # The outer corner is filled (the joins are rounded), not notched.
    row, col = pixel_at(world.floor, 3.0, 2.0)
    assert world.floor.line[row, col] == 1.0


def test_line_pixels_are_black_and_fully_covered(galbraith: World) -> None:
    floor, loop = galbraith.floor, galbraith.spec.loop
    for s in (2.0, 4.0, 8.0, 12.5, 17.2):
        x, y, _ = loop.at(s)
        row, col = pixel_at(floor, x, y)
        assert galbraith.spec.office_at(s, 0.0) is None
        assert floor.line[row, col] == 1.0
        assert tuple(floor.rgb[row, col]) == (0, 0, 0)
        assert floor.office[row, col] == 0.0
        # 5 cm to the side is bare white floor.
        nx, ny = loop.normal(s)
        row, col = pixel_at(floor, x + 0.05 * nx, y + 0.05 * ny)
        assert floor.line[row, col] == 0.0
        assert tuple(floor.rgb[row, col]) == (255, 255, 255)


def test_line_is_as_wide_as_the_map_says(galbraith: World) -> None:
    floor = galbraith.floor
    row = pixel_at(floor, 2.3, 0.0)[0]
    col = pixel_at(floor, 2.3, 0.0)[1]
    column = floor.line[row - 20 : row + 20, col]  # a vertical cut across the bottom side
    assert float(column.sum()) * floor.resolution == pytest.approx(galbraith.spec.line_width, rel=0.02)


# --- offices ------------------------------------------------------------------------------------------


def test_office_centre_pixels_have_their_exact_palette_colour(galbraith: World) -> None:
    spec, floor = galbraith.spec, galbraith.floor
    for office in spec.offices:
        x, y, _ = spec.loop.at(office.s)
        row, col = pixel_at(floor, x, y)
        assert tuple(int(c) for c in floor.rgb[row, col]) == spec.palette[office.colour]
        assert floor.office[row, col] == 1.0
        assert floor.office_id[row, col] == office.id + 1
        assert floor.line[row, col] == 0.0  # the patch hides the line


def test_office_patch_has_its_size(galbraith: World) -> None:
    floor = galbraith.floor
    area = float(galbraith.floor.office.sum(dtype=np.float64)) * floor.resolution**2
    assert area == pytest.approx(sum(o.length * o.width for o in galbraith.spec.offices), rel=0.01)


def test_office_id_channel_gives_the_id_wherever_covered(galbraith: World) -> None:
    floor = galbraith.floor
    covered = floor.office > 0
    ratio = floor.office_id[covered] / floor.office[covered] - 1
    ids = np.round(ratio)
    assert np.abs(ratio - ids).max() < 0.3  # the mask is stored in 1/255 steps, the ids exactly
    assert set(ids.astype(int).tolist()) == set(range(11))
    assert np.all(floor.office_id[~covered] == 0)
    full = floor.office == 1.0
    assert np.all(floor.office_id[full] == np.round(floor.office_id[full]))


def test_office_ids_agree_with_ground_truth(galbraith: World) -> None:
    floor, spec = galbraith.floor, galbraith.spec
    rows, cols = np.nonzero(floor.office == 1.0)
    rng = np.random.default_rng(7)
    for i in rng.choice(len(rows), size=300, replace=False):
        row, col = int(rows[i]), int(cols[i])
        x, y = floor.to_world(col + 0.5, row + 0.5)
        s, lateral, _ = spec.loop.project(x, y)
        assert spec.office_at(s, lateral) == int(floor.office_id[row, col]) - 1


# --- the gather table ---------------------------------------------------------------------------------


def test_table_rows_hold_every_channel(galbraith: World) -> None:
    floor = galbraith.floor
    h, w = floor.shape
    table = floor.table
    assert table.shape == (h * w, 6)
    assert table.dtype == np.uint8  # a byte holds every entry: a quarter of the memory of float32
    office = galbraith.spec.offices[4]
    x, y, _ = galbraith.spec.loop.at(office.s + 0.2)  # inside the patch, near its exit edge
    for px, py in ((x, y), (2.3, 0.0), (2.3, 0.012), (1.0, 1.0)):
        row, col = pixel_at(floor, px, py)
        coverage = round(float(floor.line[row, col]) * COVER_SCALE)  # the table holds it in 0-255 steps
        expected = [*floor.rgb[row, col].tolist(), coverage, floor.office[row, col], floor.office_id[row, col]]
        assert table[row * w + col].tolist() == pytest.approx(expected)
        assert all(float(v).is_integer() for v in table[row * w + col])


def test_table_is_built_once(galbraith: World) -> None:
    assert galbraith.floor.table is galbraith.floor.table
