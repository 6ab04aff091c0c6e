"""The loop's geometry: arc length <-> xy, lateral offsets, headings, corner fillets, ribbons."""

from __future__ import annotations

import itertools
import math
import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mailsim.world.geometry import Arc, Loop, Straight, build_loop


def square(side: float) -> list[tuple[float, float]]:
    return [(0.0, 0.0), (side, 0.0), (side, side), (0.0, side)]


def wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def s_distance(loop: Loop, a: float, b: float) -> float:
    """Distance between two arc lengths around the loop."""
    d = (a - b) % loop.length
    return min(d, loop.length - d)


# --- length and shape ---------------------------------------------------------------------------------


@pytest.mark.parametrize(("side", "radius"), [(4.6, 0.5), (1.0, 0.25), (2.0, 1.0), (3.0, 0.0)])
def test_square_loop_length(side: float, radius: float) -> None:
    loop = build_loop(square(side), radius)
    assert loop.length == pytest.approx(4 * side - 8 * radius + 2 * math.pi * radius, rel=1e-12)
    assert sum(seg.length for seg in loop.segments) == pytest.approx(loop.length)


def test_segments_alternate_straights_and_quarter_arcs() -> None:
    loop = build_loop(square(4.6), 0.5)
    assert [type(seg) for seg in loop.segments] == [Straight, Arc] * 4
    for seg in loop.segments:
        if isinstance(seg, Arc):
            assert seg.radius == 0.5
            assert seg.sweep == pytest.approx(math.pi / 2)
        else:
            assert seg.length == pytest.approx(3.6)
    assert loop.starts[0] == 0.0
    assert list(loop.starts) == pytest.approx([0.0, *itertools.accumulate(s.length for s in loop.segments[:-1])])


def test_radius_equal_to_half_the_side_leaves_no_straights() -> None:
    loop = build_loop(square(2.0), 1.0)
    assert all(isinstance(seg, Arc) for seg in loop.segments)
    assert loop.length == pytest.approx(2 * math.pi)


def test_zero_radius_has_no_arcs() -> None:
    loop = build_loop(square(3.0), 0.0)
    assert all(isinstance(seg, Straight) for seg in loop.segments)
    assert loop.at(1.0) == pytest.approx((1.0, 0.0, 0.0))
    assert loop.at(4.0) == pytest.approx((3.0, 1.0, math.pi / 2))


def test_arc_length_starts_after_the_first_fillet() -> None:
    loop = build_loop(square(4.6), 0.5)
    assert loop.at(0.0) == pytest.approx((0.5, 0.0, 0.0))
    assert loop.at(loop.length) == pytest.approx(loop.at(0.0))
    assert loop.at(-1.0) == pytest.approx(loop.at(loop.length - 1.0))
    # Midway round the first (bottom-right) fillet, centre (4.1, 0.5).
    x, y, h = loop.at(3.6 + 0.25 * math.pi / 2)
    assert (x, y) == pytest.approx((4.1 + 0.5 / math.sqrt(2), 0.5 - 0.5 / math.sqrt(2)))
    assert h == pytest.approx(math.pi / 4)


def test_ccw_flag() -> None:
    assert build_loop(square(2.0), 0.3).ccw
    assert not build_loop(square(2.0)[::-1], 0.3).ccw
    triangle = [(0.0, 0.0), (2.0, 0.0), (1.0, 2.0)]
    assert build_loop(triangle, 0.1).ccw
    assert not build_loop(triangle[::-1], 0.1).ccw


def test_clockwise_loop_turns_right() -> None:
    loop = build_loop(square(2.0)[::-1], 0.3)
    arcs = [seg for seg in loop.segments if isinstance(seg, Arc)]
    assert all(arc.sweep == pytest.approx(-math.pi / 2) for arc in arcs)
    # Going round clockwise, the left normal points out of the square.
    s = 0.5  # on the first straight, along the top from (0, 2) towards (2, 2)
    x, y, h = loop.at(s)
    nx, ny = loop.normal(s)
    assert (x, y, h, nx, ny) == pytest.approx((0.8, 2.0, 0.0, 0.0, 1.0), abs=1e-12)
    assert loop.project(x, y + 0.05)[1] == pytest.approx(0.05)


# --- headings -----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "vertices",
    [square(4.6), square(2.0)[::-1], [(0.0, 0.0), (3.0, 0.0), (4.0, 2.0), (1.0, 3.0), (-1.0, 1.5)]],
    ids=["ccw-square", "cw-square", "pentagon"],
)
def test_headings_are_continuous_across_joints(vertices: list[tuple[float, float]]) -> None:
    loop = build_loop(vertices, 0.3)
    eps = 1e-7
    for start in (*loop.starts[1:], loop.length):
        _, _, before = loop.at(start - eps)
        _, _, after = loop.at(start + eps)
        assert abs(wrap(after - before)) < 1e-5
        xb, yb, _ = loop.at(start - eps)
        xa, ya, _ = loop.at(start + eps)
        assert math.hypot(xa - xb, ya - yb) == pytest.approx(2 * eps, rel=1e-3)


def test_heading_turns_through_a_full_circle() -> None:
    for vertices, total in ((square(3.0), 2 * math.pi), (square(3.0)[::-1], -2 * math.pi)):
        loop = build_loop(vertices, 0.4)
        ss = [loop.length * k / 400 for k in range(401)]
        headings = [loop.at(s)[2] for s in ss]
        turned = sum(wrap(b - a) for a, b in itertools.pairwise(headings))
        assert turned == pytest.approx(total, abs=1e-9)


# --- project ------------------------------------------------------------------------------------------

SIDES = st.floats(1.0, 5.0)
FRACTIONS = st.floats(0.0, 1.0, exclude_max=True)


@settings(max_examples=60, deadline=None)
@given(side=SIDES, radius_frac=st.floats(0.02, 0.45), u=FRACTIONS, ccw=st.booleans())
def test_points_on_the_loop_project_back(side: float, radius_frac: float, u: float, ccw: bool) -> None:
    vertices = square(side) if ccw else square(side)[::-1]
    loop = build_loop(vertices, radius_frac * side)
    s = u * loop.length
    x, y, _ = loop.at(s)
    s2, lateral, dist = loop.project(x, y)
    assert s_distance(loop, s, s2) < 1e-9
    assert abs(lateral) < 1e-9
    assert dist < 1e-9


@settings(max_examples=60, deadline=None)
@given(side=SIDES, radius_frac=st.floats(0.05, 0.45), u=FRACTIONS, d_frac=st.floats(-0.95, 0.95), ccw=st.booleans())
def test_offset_along_the_left_normal_is_the_lateral(
    side: float, radius_frac: float, u: float, d_frac: float, ccw: bool
) -> None:
    radius = radius_frac * side
    vertices = square(side) if ccw else square(side)[::-1]
    loop = build_loop(vertices, radius)
    s = u * loop.length
    d = d_frac * radius
    x, y, _ = loop.at(s)
    nx, ny = loop.normal(s)
    s2, lateral, dist = loop.project(x + d * nx, y + d * ny)
    assert lateral == pytest.approx(d, abs=1e-9)
    assert dist == pytest.approx(abs(d), abs=1e-9)
    assert s_distance(loop, s, s2) < 1e-9 * max(1.0, side)


def test_project_far_from_the_line() -> None:
    loop = build_loop(square(4.0), 0.5)
    s, lateral, dist = loop.project(2.0, 2.0)  # the centre: 2 m left of every side
    assert lateral == pytest.approx(2.0)
    assert dist == pytest.approx(2.0)
    s, lateral, dist = loop.project(2.0, -1.0)  # below the bottom side: to the right
    assert (s, lateral, dist) == pytest.approx((1.5, -1.0, 1.0))


def test_normal_is_left_of_the_heading() -> None:
    loop = build_loop(square(3.0), 0.4)
    for k in range(20):
        s = loop.length * k / 20
        _, _, h = loop.at(s)
        nx, ny = loop.normal(s)
        assert math.cos(h) * ny - math.sin(h) * nx == pytest.approx(1.0)  # cross(heading, normal) = +1
        assert math.hypot(nx, ny) == pytest.approx(1.0)


# --- errors -------------------------------------------------------------------------------------------


def test_corner_radius_too_large_for_an_edge() -> None:
    rect = [(0.0, 0.0), (3.0, 0.0), (3.0, 2.0), (0.0, 2.0)]
    message = "corner_radius 1.5 does not fit the edge from [3, 0] to [3, 2] (2 m long); expected at most 1 m"
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        build_loop(rect, 1.5)
    assert build_loop(rect, 1.0).length == pytest.approx(2.0 + 2 * math.pi)  # exactly fits the short edges


def test_corner_radius_too_large_for_a_sharp_corner() -> None:
    # The bottom edge runs from a 90-degree corner to a 135-degree one: its fillets take r*tan(45) + r*tan(67.5).
    triangle = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]
    per_radius = math.tan(math.radians(135) / 2) + math.tan(math.radians(90) / 2)
    largest = 1.0 / per_radius
    assert largest == pytest.approx(0.2929, abs=1e-4)
    assert build_loop(triangle, largest * 0.999).ccw
    with pytest.raises(ValueError, match=r"^corner_radius 0\.293186 does not fit the edge from \[0, 0\] to \[1, 0\]"):
        build_loop(triangle, largest * 1.001)
    message = "corner_radius 0.3 does not fit the edge from [0, 0] to [1, 0] (1 m long); expected at most 0.292 m"
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        build_loop(triangle, 0.3)


def test_doubling_back_is_an_error() -> None:
    message = "the path doubles back at point 1 [3, 0]"
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        build_loop([(0.0, 0.0), (3.0, 0.0), (1.0, 0.0), (1.0, 2.0)], 0.1)


# --- ribbon -------------------------------------------------------------------------------------------


def test_ribbon_on_a_straight_has_evenly_spaced_stations() -> None:
    loop = build_loop(square(4.6), 0.5)
    poly = loop.ribbon(1.0, 2.0, 0.1, 0.2, 0.1)
    assert len(poly) == 2 * 11  # 10 steps of 0.1 m, both edges
    left, right = poly[:11], poly[11:][::-1]
    assert left[0] == pytest.approx((1.5, 0.1))
    assert right[0] == pytest.approx((1.5, -0.2))
    assert left[-1] == pytest.approx((2.5, 0.1))
    assert right[-1] == pytest.approx((2.5, -0.2))


def test_ribbon_count_rounds_the_step_up_and_adds_joints() -> None:
    loop = build_loop(square(4.6), 0.5)
    # 0.35 m in 0.1 m steps -> 4 intervals, 5 stations.
    assert len(loop.ribbon(1.0, 1.35, 0.1, 0.1, 0.1)) == 2 * 5
    # Across the first fillet: 1.5 m in 0.25 m steps (7 stations), plus the two joints strictly inside.
    s0 = loop.starts[1] - 0.3
    s1 = s0 + 1.5
    assert s0 < loop.starts[1] < loop.starts[2] < s1
    assert len(loop.ribbon(s0, s1, 0.1, 0.1, 0.25)) == 2 * (7 + 2)


def test_ribbon_across_the_wrap_point() -> None:
    loop = build_loop(square(4.6), 0.5)
    s0 = loop.length - 0.25
    poly = loop.ribbon(s0, s0 + 0.45, 0.05, 0.05, 0.1)
    # 5 steps of 0.09 m (6 stations) and the joint at s = L, where the next lap starts.
    assert len(poly) == 2 * 7
    s_left = [loop.project(x, y)[0] for x, y in poly[:7]]
    assert min(s_distance(loop, s, 0.0) for s in s_left) < 1e-9
    assert s_left[0] == pytest.approx(loop.length - 0.25)
    assert s_left[-1] == pytest.approx(0.2)


@pytest.mark.parametrize(
    ("s0", "s1", "left", "right"),
    [(0.5, 3.0, 0.2, 0.2), (3.0, 5.0, 0.015, 0.015), (2.0, 12.0, 0.3, 0.1), (16.0, 19.0, 0.2, 0.4)],
    ids=["straight", "corner-line", "several-corners", "across-wrap-asymmetric"],
)
def test_ribbon_points_lie_at_the_requested_offsets(s0: float, s1: float, left: float, right: float) -> None:
    loop = build_loop(square(4.6), 0.5)
    poly = loop.ribbon(s0, s1, left, right, 0.05)
    n = len(poly) // 2
    assert len(poly) == 2 * n
    for x, y in poly[:n]:
        assert loop.project(x, y)[1] == pytest.approx(left, abs=1e-9)
    for x, y in poly[n:]:
        assert loop.project(x, y)[1] == pytest.approx(-right, abs=1e-9)
    # Stations run forward, at most one step apart (a joint may sit a rounding error from a grid point).
    stations = [loop.project(x, y)[0] for x, y in poly[:n]]
    half = loop.length / 2
    for a, b in itertools.pairwise(stations):
        assert -1e-9 < (b - a + half) % loop.length - half <= 0.05 + 1e-9
    assert (stations[0], stations[-1]) == pytest.approx((s0 % loop.length, s1 % loop.length))


# --- bends: how far an office is from a curve ---------------------------------------------------------


def test_bends_are_the_fillets_or_the_sharp_corners_and_not_a_straight_vertex() -> None:
    rounded = build_loop(square(3.0), 0.5)
    assert [(round(a, 9), round(b - a, 9)) for a, b in rounded.bends()] == [
        (round(2.0 + k * (2.0 + math.pi / 4), 9), round(math.pi / 4, 9)) for k in range(4)
    ]
    sharp = build_loop([(0.0, 0.0), (1.5, 0.0), (3.0, 0.0), (3.0, 2.0), (0.0, 2.0)], 0.0)  # (1.5, 0) is no bend
    assert sharp.bends() == [(0.0, 0.0), (3.0, 3.0), (5.0, 5.0), (8.0, 8.0)]
    assert [sharp.clearance(s) for s in (1.5, 2.5, 3.0, 9.5)] == [1.5, 0.5, 0.0, 0.5]


@given(st.floats(0.0, 40.0))
def test_clearance_is_negative_exactly_on_a_fillet(s: float) -> None:
    loop = build_loop([(0.0, 0.0), (4.0, 0.0), (4.0, 2.0), (2.0, 2.0), (2.0, 4.0), (0.0, 4.0)], 0.5)
    d = loop.clearance(s)
    on_arc = isinstance(loop.segments[max(i for i, a in enumerate(loop.starts) if a <= s % loop.length)], Arc)
    assert (d < 0) == on_arc or d == 0
    assert abs(d) <= loop.length / 2
