"""The map format: the shipped Galbraith map, travel direction, office positions, and every validation error."""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from pathlib import Path

import pytest
from support import SMALL_MAP

from mailsim.errors import ConfigError, MailsimError, MapError
from mailsim.sim import World
from mailsim.source import parse_yaml
from mailsim.world.mapspec import MapSpec, load_map, map_from_document

# --- the shipped map ----------------------------------------------------------------------------------


def test_galbraith_has_the_seed_reports_eleven_offices(galbraith: World) -> None:
    spec = galbraith.spec
    assert spec.name == "galbraith"
    assert [o.id for o in spec.offices] == list(range(11))
    assert [o.colour for o in spec.offices] == [
        "yellow",
        "orange",
        "green",
        "yellow",
        "orange",
        "purple",
        "green",
        "purple",
        "orange",
        "green",
        "yellow",
    ]
    # The seed report's color_maps.
    assert spec.office_colours == (3, 1, 0, 3, 1, 2, 0, 2, 1, 0, 3)


def test_galbraith_palette_is_the_seed_reports_colour_codes(galbraith: World) -> None:
    assert list(galbraith.spec.palette.items()) == [
        ("green", (72, 255, 72)),
        ("orange", (255, 174, 0)),
        ("purple", (145, 145, 255)),
        ("yellow", (255, 255, 0)),
    ]
    assert galbraith.spec.colour_names == ("green", "orange", "purple", "yellow")


def test_galbraith_line_and_travel_direction(galbraith: World) -> None:
    spec = galbraith.spec
    assert spec.line_width == 0.03
    assert spec.corner_radius == 0.5
    assert spec.line_colour == (0, 0, 0)
    assert spec.doors == "inside"
    assert spec.loop.ccw
    assert spec.inward == 1.0
    assert spec.loop.length == pytest.approx(4 * 4.6 - 8 * 0.5 + 2 * math.pi * 0.5)


def test_galbraith_offices_sit_where_the_file_puts_them(galbraith: World) -> None:
    at = [(1.2, 0), (3.4, 0), (4.6, 1.2), (4.6, 2.3), (4.6, 3.4), (3.4, 4.6)]
    for office, (x, y) in zip(galbraith.spec.offices, at, strict=False):
        px, py, _ = galbraith.spec.loop.at(office.s)
        assert (px, py) == pytest.approx((x, y), abs=1e-9)
        assert (office.length, office.width) == (0.5, 0.4)


def test_galbraith_defaults_start_between_offices_0_and_1(galbraith: World) -> None:
    assert [(s.key, s.value) for s in galbraith.spec.defaults] == [("start.at", 0.5)]
    assert galbraith.spec.defaults[0].origin.endswith("galbraith.yaml:51: defaults.start.at")
    assert galbraith.config().start.at == 0.5


def test_load_map_gives_the_same_spec_as_the_document_path(write_map: Callable[[str], Path]) -> None:
    path = write_map(SMALL_MAP)
    spec = load_map(path)
    assert spec.source == str(path)
    assert spec.name == "small"
    assert spec == map_from_document(parse_yaml(SMALL_MAP, str(path)))


def test_defaults_of_optional_keys(write_map: Callable[[str], Path]) -> None:
    spec = load_map(write_map(SMALL_MAP.replace("name: small\n", ""), name="unnamed.yaml"))
    assert spec.name == "unnamed"  # the file's stem
    assert spec.description == ""
    assert spec.floor == (255, 255, 255)
    assert spec.line_colour == (0, 0, 0)
    assert spec.doors == "inside"
    assert spec.defaults == ()
    assert {(o.length, o.width) for o in spec.offices} == {(0.5, 0.4)}


def test_office_size_can_be_set_per_map_and_per_office(write_map: Callable[[str], Path]) -> None:
    text = SMALL_MAP.replace("offices:\n", "office_size: {length: 0.3, width: 0.2}\noffices:\n").replace(
        "{colour: red, at: [3, 1]}", "{colour: red, at: [3, 1], length: 0.4, width: 0.35}"
    )
    spec = load_map(write_map(text))
    assert [(o.length, o.width) for o in spec.offices] == [(0.3, 0.2), (0.3, 0.2), (0.4, 0.35), (0.3, 0.2)]


# --- travel direction ---------------------------------------------------------------------------------

CLOCKWISE = """\
palette:
  red: [255, 0, 0]
  blue: [0, 0, 255]
line:
  width: 0.03
  corner_radius: 0.3
  path: [[0, 0], [0, 2], [3, 2], [3, 0], [0, 0]]
offices:
  - {colour: blue, at: [1.5, 2]}
  - {colour: red, at: [3, 1]}
  - {colour: blue, at: [2, 0]}
  - {colour: red, at: [1, 0]}
"""


@pytest.mark.parametrize(
    ("text", "doors", "ccw", "inward"),
    [
        (SMALL_MAP, "inside", True, 1.0),
        (SMALL_MAP, "outside", True, -1.0),
        (CLOCKWISE, "inside", False, -1.0),
        (CLOCKWISE, "outside", False, 1.0),
    ],
    ids=["ccw-inside", "ccw-outside", "cw-inside", "cw-outside"],
)
def test_inward_is_the_side_of_the_doors(
    write_map: Callable[[str], Path], text: str, doors: str, ccw: bool, inward: float
) -> None:
    spec = load_map(write_map(text + f"doors: {doors}\n"))
    assert spec.loop.ccw is ccw
    assert spec.inward == inward
    # Cross-check against the geometry: the loop's centre lies to the left of travel on a CCW loop.
    x, y, _ = spec.loop.at(spec.offices[0].s)
    nx, ny = spec.loop.normal(spec.offices[0].s)
    to_centre = (1.5 - x) * nx + (1.0 - y) * ny
    assert math.copysign(1.0, to_centre) == (1.0 if ccw else -1.0)


# --- position_s and office_at -------------------------------------------------------------------------


def test_position_s_at_whole_numbers_is_the_office_centre(galbraith: World) -> None:
    spec = galbraith.spec
    for office in spec.offices:
        assert spec.position_s(office.id) == pytest.approx(office.s)


def test_position_s_midway_between_offices_3_and_4(galbraith: World) -> None:
    spec = galbraith.spec
    s = spec.position_s(3.5)
    assert s == pytest.approx((spec.offices[3].s + spec.offices[4].s) / 2)
    x, y, heading = spec.loop.at(s)
    assert (x, y, heading) == pytest.approx((4.6, 2.85, math.pi / 2))


def test_position_s_wraps_from_the_last_office_to_office_0(galbraith: World) -> None:
    spec = galbraith.spec
    s = spec.position_s(10.5)
    # Offices 10 (0, 1.2) and 0 (1.2, 0) are symmetric about the bottom-left fillet (centre (0.5, 0.5)):
    # midway between them along the line is the fillet's midpoint.
    r = 0.5
    x, y, heading = spec.loop.at(s)
    assert (x, y) == pytest.approx((r - r / math.sqrt(2), r - r / math.sqrt(2)))
    assert heading % (2 * math.pi) == pytest.approx(7 * math.pi / 4)
    assert s > spec.offices[10].s  # not wrapped back before office 10
    assert spec.position_s(11) == pytest.approx(spec.position_s(0))
    assert spec.position_s(-0.5) == pytest.approx(s)
    assert spec.position_s(10.999) < spec.loop.length


def test_position_s_is_monotonic_between_offices(galbraith: World) -> None:
    spec = galbraith.spec
    values = [spec.position_s(k / 10) for k in range(110)]
    steps = [(b - a) % spec.loop.length for a, b in itertools.pairwise(values)]
    assert all(step > 0 for step in steps)
    assert sum(steps) + (values[0] - values[-1]) % spec.loop.length == pytest.approx(spec.loop.length)


def test_office_at_on_each_centre_and_edge(galbraith: World) -> None:
    spec = galbraith.spec
    for office in spec.offices:
        a, b = office.span
        assert spec.office_at(office.s, 0.0) == office.id
        assert spec.office_at(office.s, 0.19) == office.id
        assert spec.office_at(office.s, -0.19) == office.id
        assert spec.office_at(office.s, 0.21) is None
        assert spec.office_at(a + 1e-6, 0.0) == office.id
        assert spec.office_at(b - 1e-6, 0.0) == office.id
        assert spec.office_at(a - 1e-3, 0.0) is None
        assert spec.office_at(b + 1e-3, 0.0) is None


def test_office_at_between_offices_is_none(galbraith: World) -> None:
    spec = galbraith.spec
    for k in range(11):
        assert spec.office_at(spec.position_s(k + 0.5), 0.0) is None


def test_office_at_sees_a_patch_that_runs_past_the_end_of_the_loop(write_map: Callable[[str], Path]) -> None:
    # The last office's exit edge passes s = L; arc lengths just after 0 are inside it.
    spec = load_map(
        write_map(SMALL_MAP.replace("{colour: blue, at: [1.5, 2]}", "{colour: blue, at: [0, 0.2], length: 1.0}"))
    )
    _, b = spec.offices[3].span
    assert b > spec.loop.length
    assert spec.office_at(b - spec.loop.length - 1e-3, 0.0) == 3
    assert spec.office_at(b - spec.loop.length + 1e-3, 0.0) is None


def test_office_at_sees_a_patch_that_starts_before_arc_length_zero(write_map: Callable[[str], Path]) -> None:
    # s = 0 is the end of the first fillet, at x = 0.3; an office centred at x = 0.35 spans s = -0.2 .. 0.3.
    spec = load_map(write_map(SMALL_MAP.replace("at: [1, 0]", "at: [0.35, 0]")))
    a, _ = spec.offices[0].span
    assert a < 0
    s, lateral, _ = spec.loop.project(*spec.loop.at(-0.1)[:2])
    assert s == pytest.approx(spec.loop.length - 0.1)
    assert spec.office_at(s, lateral) == 0


# --- validation errors, one table ---------------------------------------------------------------------

# SMALL_MAP with a yellow office colour (so a misspelt colour has a close match). Line numbers:
#  1 name  2 resolution  3 palette  4 yellow  5 blue  6 line  7 width  8 corner_radius  9 path
# 10 offices  11-14 the four offices.
BASE = SMALL_MAP.replace("red", "yellow")

SQUARE = "[[0, 0], [3, 0], [3, 2], [0, 2], [0, 0]]"

ERRORS = [
    pytest.param(
        "resolution: 0.01",
        "resolutoin: 0.01",
        MapError,
        "{f}:2: resolutoin: unknown key 'resolutoin'. Did you mean 'resolution'?",
        id="unknown-top-key",
    ),
    pytest.param(
        "name: small\n",
        "name: small\nzzz: 1\n",
        MapError,
        "{f}:2: zzz: unknown key 'zzz'. Expected one of: name, description, resolution, floor, palette, line, "
        "office_size, doors, offices, defaults.",
        id="unknown-top-key-no-match",
    ),
    pytest.param(
        "{colour: blue, at: [1.5, 2]}",
        "{colour: yelow, at: [1.5, 2]}",
        MapError,
        "{f}:14: offices[3].colour: unknown colour 'yelow'. Did you mean 'yellow'?",
        id="unknown-colour",
    ),
    pytest.param(
        "{colour: blue, at: [1.5, 2]}",
        "{colour: magenta, at: [1.5, 2]}",
        MapError,
        "{f}:14: offices[3].colour: unknown colour 'magenta'. Palette colours: yellow, blue.",
        id="unknown-colour-no-match",
    ),
    pytest.param(
        "width: 0.03",
        'width: "wide"',
        MapError,
        "{f}:7: line.width: expected a number > 0; got 'wide'",
        id="wrong-type",
    ),
    pytest.param(
        "width: 0.03",
        "width: -0.03",
        MapError,
        "{f}:7: line.width: expected a number > 0; got -0.03",
        id="negative-width",
    ),
    pytest.param(
        "resolution: 0.01",
        "resolution: 0.1",
        MapError,
        "{f}:2: resolution: expected a number >= 0.001 and <= 0.05; got 0.1",
        id="resolution-too-coarse",
    ),
    pytest.param(
        "[0, 2], [0, 0]]",
        "[0, 2], [0, 0.5]]",
        MapError,
        "{f}:9: line.path[4]: the path is open: it ends at [0, 0.5] but starts at [0, 0]; "
        "expected a closed loop (repeat the first point at the end)",
        id="open-path",
    ),
    pytest.param(
        SQUARE,
        "[[0, 0], [3, 0], [0, 2], [3, 2], [0, 0]]",
        MapError,
        "{f}:9: line.path[3]: the edge from point 3 crosses the edge from point 1; the loop must not cross itself",
        id="self-crossing",
    ),
    pytest.param(
        SQUARE,
        "[[0, 0], [3, 0], [3, 0], [3, 2], [0, 2], [0, 0]]",
        MapError,
        "{f}:9: line.path[2]: repeats the point before it [3, 0]",
        id="repeated-point",
    ),
    pytest.param(
        SQUARE,
        "[[0, 0], [3, 0], [1, 0], [1, 2], [0, 0]]",
        MapError,
        "{f}:9: line.path: the path doubles back at point 1 [3, 0]",
        id="doubling-back",
    ),
    pytest.param(
        "corner_radius: 0.3",
        "corner_radius: 1.5",
        MapError,
        "{f}:8: line.corner_radius: corner_radius 1.5 does not fit the edge from [3, 0] to [3, 2] (2 m long); "
        "expected at most 1 m",
        id="corner-radius-too-large",
    ),
    pytest.param(
        "at: [1.5, 2]",
        "at: [1.5, 1]",
        MapError,
        "{f}:14: offices[3].at: [1.5, 1] is 1 m from the line; expected a point on the line",
        id="office-off-the-line",
    ),
    pytest.param(
        "at: [2, 0]",
        "at: [2]",
        MapError,
        "{f}:12: offices[1].at: expected a point [x, y] in metres; got [2]",
        id="office-at-not-a-point",
    ),
    pytest.param(
        "{colour: yellow, at: [1, 0]}\n  - {colour: blue, at: [2, 0]}",
        "{colour: blue, at: [2, 0]}\n  - {colour: yellow, at: [1, 0]}",
        MapError,
        "{f}:13: offices[2].at: office 2 comes before office 1 along the line (counting from office 0); "
        "expected offices listed in travel order (the direction of line.path)",
        id="offices-out-of-order",
    ),
    pytest.param(
        "at: [2, 0]",
        "at: [1.3, 0]",
        MapError,
        "{f}:12: offices[1]: overlaps office 0; expected patches that do not touch",
        id="overlapping-offices",
    ),
    pytest.param(
        "at: [2, 0]",
        "at: [1, 0]",
        MapError,
        "{f}:12: offices[1].at: office 1 is at the same place as office 0; expected each office at its own place",
        id="offices-at-one-place",
    ),
    pytest.param(
        "{colour: blue, at: [1.5, 2]}",
        "{colour: blue, at: [0, 0.5], length: 2.4}",
        MapError,
        "{f}:11: offices[0]: overlaps office 3; expected patches that do not touch",
        id="overlap-across-the-wrap",
    ),
    pytest.param(
        "{colour: yellow, at: [1, 0]}",
        "{colour: yellow}",
        MapError,
        "{f}:11: offices[0]: missing key 'at'",
        id="office-missing-at",
    ),
    pytest.param(
        "{colour: yellow, at: [1, 0]}",
        "{color: yellow, at: [1, 0]}",
        MapError,
        "{f}:11: offices[0].color: unknown key 'color'. Did you mean 'colour'?",
        id="office-unknown-key",
    ),
    pytest.param(
        "yellow: [255, 0, 0]",
        "yellow: [256, 0, 0]",
        MapError,
        "{f}:4: palette.yellow: expected an RGB triple of integers 0-255, e.g. [255, 174, 0]; got [256, 0, 0]",
        id="rgb-out-of-range",
    ),
    pytest.param(
        "yellow: [255, 0, 0]",
        "yellow: [255, 0]",
        MapError,
        "{f}:4: palette.yellow: expected an RGB triple of integers 0-255, e.g. [255, 174, 0]; got [255, 0]",
        id="rgb-two-channels",
    ),
    pytest.param(
        "blue: [0, 0, 255]",
        "blue: [255, 0, 0]",
        MapError,
        "{f}:5: palette.blue: same RGB as 'yellow'; colours must be distinguishable",
        id="palette-duplicate-rgb",
    ),
    pytest.param(
        "yellow: [255",
        "Yellow: [255",
        MapError,
        "{f}:4: palette.Yellow: colour name 'Yellow' must be lower-case letters, digits, '_' or '-'",
        id="palette-bad-name",
    ),
    pytest.param(
        "  blue: [0, 0, 255]\n",
        "",
        MapError,
        "{f}:3: palette: expected a mapping of at least two colour names to RGB triples; got {{'yellow': [255, 0, 0]}}",
        id="palette-one-colour",
    ),
    pytest.param(
        "offices:\n",
        "doors: in\noffices:\n",
        MapError,
        "{f}:10: doors: expected 'inside' or 'outside'; got 'in'",
        id="doors",
    ),
    pytest.param(
        "offices:\n",
        "doors: insde\noffices:\n",
        MapError,
        "{f}:10: doors: expected 'inside' or 'outside'; got 'insde'. Did you mean 'inside'?",
        id="doors-misspelt",
    ),
    pytest.param(
        "line:\n",
        "defaults:\n  camera:\n    rgb_nois: 3\nline:\n",
        ConfigError,
        "{f}:8: defaults.camera.rgb_nois: unknown key 'camera.rgb_nois'. Did you mean 'camera.rgb_noise'?",
        id="defaults-unknown-key",
    ),
    pytest.param(
        "line:\n",
        "defaults:\n  camera: {rgb_noise: -1}\nline:\n",
        ConfigError,
        "{f}:7: defaults.camera.rgb_noise: expected a number >= 0; got -1",
        id="defaults-bad-value",
    ),
    pytest.param(
        "palette:\n  yellow: [255, 0, 0]\n  blue: [0, 0, 255]\n",
        "",
        MapError,
        "{f}:1: missing key 'palette' at the top level",
        id="missing-palette",
    ),
    pytest.param(
        "  path: [[0, 0], [3, 0], [3, 2], [0, 2], [0, 0]]\n",
        "",
        MapError,
        "{f}:6: line: missing key 'path'",
        id="missing-line-path",
    ),
]


@pytest.mark.parametrize(("old", "new", "kind", "message"), ERRORS)
def test_validation_error_message(
    write_map: Callable[[str], Path], old: str, new: str, kind: type[MailsimError], message: str
) -> None:
    assert BASE.count(old) == 1, "the case must edit the base map exactly once"
    path = write_map(BASE.replace(old, new))
    with pytest.raises(MailsimError) as info:
        load_map(path)
    assert type(info.value) is kind
    assert str(info.value) == message.format(f=path)
    assert "\n" not in str(info.value)


def test_the_table_base_map_is_valid(write_map: Callable[[str], Path]) -> None:
    spec: MapSpec = load_map(write_map(BASE))
    assert spec.colour_names == ("yellow", "blue")
    assert spec.office_colours == (0, 1, 0, 1)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("- 1\n- 2\n", "{f}:1: expected a mapping with keys name, description, resolution, floor, palette, line, "),
        ("", "{f}: the file is empty; expected a map with keys palette, line and offices"),
        ("# nothing but a comment\n", "{f}: the file is empty; expected a map with keys palette, line and offices"),
    ],
    ids=["a-list", "empty-file", "only-a-comment"],
)
def test_a_map_that_is_not_a_mapping(write_map: Callable[[str], Path], text: str, message: str) -> None:
    path = write_map(text)
    with pytest.raises(MapError) as info:
        load_map(path)
    assert str(info.value).startswith(message.format(f=path))
