"""The map format: a YAML file describing the floor, the line loop and the offices along it.

A map is validated completely when it is loaded; every error names the file, the line, the key path,
the value and what was expected. See ``maps/galbraith.yaml`` for a commented example and
``docs/maps.md`` for the reference.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, TypeVar

from mailsim.config import Config, Number, Setting, apply_settings, flatten
from mailsim.errors import ConfigError, MailsimError, did_you_mean
from mailsim.frozen import frozen
from mailsim.source import Document, KeyPath, format_path, load_yaml
from mailsim.world.bundled import bundled_maps, resolve_map
from mailsim.world.geometry import Loop, build_loop

__all__ = ["RGB", "MapSpec", "Office", "load_map", "map_document", "map_from_document"]

RGB = tuple[int, int, int]

_TOP_KEYS = (
    "name",
    "description",
    "resolution",
    "floor",
    "palette",
    "line",
    "office_size",
    "doors",
    "offices",
    "defaults",
)
_T = TypeVar("_T")

_REQUIRED_TOP = ("palette", "line", "offices")
_LINE_KEYS = ("colour", "width", "corner_radius", "path")
_OFFICE_KEYS = ("colour", "at", "length", "width")
_SIZE_KEYS = ("length", "width")
DOORS = ("inside", "outside")
"""The sides of the loop a map's ``doors:`` may name."""
_NAME = re.compile(r"^[a-z][a-z0-9_-]*$")

POSITIVE, NONNEGATIVE = Number(lo=0.0, lo_open=True), Number(lo=0.0)
RESOLUTION = Number(lo=0.001, hi=0.05)
"""Metres per floor pixel: finer than 1 mm costs memory for nothing the camera could see."""
FLOOR_MARGIN = 0.75
"""Floor drawn around the offices' outline, metres: room for the robot and its camera to stray."""
MAX_PIXELS = 25_000_000
"""Largest floor raster (pixels): 25 M is a 25 m loop at the default 5 mm, about 1 GB while drawing."""


@frozen
class Office:
    """One office patch across the line, in travel order; ``s`` is the arc length of its centre."""

    id: int
    colour: str
    s: float
    length: float
    width: float

    @property
    def span(self) -> tuple[float, float]:
        """Arc lengths of its entry and exit edges (the exit may exceed the loop's length)."""
        return self.s - self.length / 2, self.s + self.length / 2


@frozen
class MapSpec:
    """A validated map."""

    name: str
    description: str
    source: str
    resolution: float
    floor: RGB
    palette: Mapping[str, RGB]
    line_colour: RGB
    line_width: float
    corner_radius: float
    path: tuple[tuple[float, float], ...]
    doors: str
    offices: tuple[Office, ...]
    defaults: tuple[Setting, ...]
    loop: Loop

    @property
    def colour_names(self) -> tuple[str, ...]:
        """Palette names in palette order; a colour's index is its class in the localizer."""
        return tuple(self.palette)

    @property
    def office_colours(self) -> tuple[int, ...]:
        """Palette index of each office's colour, in office order (the seed's ``color_maps``)."""
        names = self.colour_names
        return tuple(names.index(o.colour) for o in self.offices)

    @property
    def inward(self) -> float:
        """+1 when the doors are to the robot's left as it travels, -1 when to its right."""
        return 1.0 if (self.doors == "inside") == self.loop.ccw else -1.0

    def office_at(self, s: float, lateral: float) -> int | None:
        """The id of the office whose patch holds the point at arc length ``s``, offset ``lateral``."""
        length = self.loop.length
        for office in self.offices:
            along = (s - office.s + length / 2) % length - length / 2  # signed distance from its centre
            if abs(along) <= office.length / 2 and abs(lateral) <= office.width / 2:
                return office.id
        return None

    def config(self, settings: Sequence[Setting] = ()) -> Config:
        """The config for an episode on this map: the defaults, the map's ``defaults:``, then ``settings``.

        Values that only make sense against the map (``start.at`` must be one of its positions) are
        checked here, naming where the offending value was set.
        """
        layered = [*self.defaults, *settings]
        config = apply_settings(Config(), layered)
        at, n = config.start.at, len(self.offices)
        if at not in ("random", "between") and not 0 <= float(at) < n:
            origin = next((s.origin for s in reversed(layered) if s.key == "start.at"), "start.at")
            expected = f"a position in [0, {n}) office units of {self.shown}, 'random' or 'between'"
            raise ConfigError(f"{origin}: expected {expected}; got {float(at):g}")
        if at == "between" and not self.gaps(config.camera.reach):
            origin = next((s.origin for s in reversed(layered) if s.key == "start.at"), "start.at")
            raise ConfigError(
                f"{origin}: between: {self.shown} has no place where the camera sees no office patch; "
                "expected a position in office units or 'random'"
            )
        room = self.room_within(self.floor_bounds(self.resolution)) - self.resolution
        if config.camera.reach >= room:
            keys = ("camera.ahead", "camera.width", "camera.length")
            origin = next((s.origin for s in reversed(layered) if s.key in keys), "camera")
            raise ConfigError(
                f"{origin}: the camera's view reaches {config.camera.reach:.2f} m from the axle (camera.ahead, "
                f".width, .length); expected less than the {room:.2f} m of floor drawn around the line of {self.shown}"
            )
        return config

    def floor_bounds(self, resolution: float) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) of the floor raster drawn at ``resolution``, m: whole pixels
        around the path with :data:`FLOOR_MARGIN` beyond its widest office."""
        x0, y1, cols, rows = floor_grid(self.path, max(o.width for o in self.offices), resolution)
        return x0, x0 + cols * resolution, y1 - rows * resolution, y1

    def room_within(self, bounds: tuple[float, float, float, float]) -> float:
        """The least distance from the path's extremes to the edges of ``bounds`` (x_min, x_max, y_min,
        y_max, as :meth:`floor_bounds` gives them), m."""
        x0, x1, y0, y1 = bounds
        xs, ys = [p[0] for p in self.path], [p[1] for p in self.path]
        return min(min(xs) - x0, x1 - max(xs), min(ys) - y0, y1 - max(ys))

    @functools.cached_property
    def shown(self) -> str:
        """How messages name this map: a bundled map by its name (``galbraith``), a file by its path.
        Worked out once per map (it lists the bundled maps' folder): each episode's check of its targets
        asks for it."""
        source = Path(self.source)
        return source.stem if bundled_maps().get(source.stem) == source else self.source

    def gaps(self, reach: float) -> list[tuple[float, float]]:
        """Arc-length spans where an axle is at least ``reach`` (m) from every office patch, either way along
        the line: the camera, within ``reach`` of the axle, sees no patch there. In loop order; each
        ``(start, end)`` with ``start < end``, the last one's end past the loop's length if it wraps."""
        length = self.loop.length
        blocked = sorted((lo - reach, hi + reach) for lo, hi in (o.span for o in self.offices))
        spans: list[tuple[float, float]] = []
        for (_, hi), (lo, _) in zip(blocked, [*blocked[1:], (blocked[0][0] + length, 0.0)], strict=True):
            if lo > hi:
                spans.append((hi, lo))
        return spans

    def near_bends(self, clearance: float) -> list[tuple[Office, float]]:
        """The offices whose centres are less than ``clearance`` metres along the line from a bend of it,
        each with that distance (negative: the centre is on a fillet, that far from its nearer end; see
        :meth:`~mailsim.world.geometry.Loop.clearance`). Distances within a micrometre of ``clearance`` pass,
        so that an office placed exactly at it is not flagged for a rounding error."""
        near = [(office, self.loop.clearance(office.s)) for office in self.offices]
        return [(office, d) for office, d in near if d < clearance - 1e-6]

    def units_at(self, s: float) -> float:
        """The position in office units of arc length ``s``: the inverse of :meth:`position_s`."""
        n, length = len(self.offices), self.loop.length
        s %= length
        for k in range(n):
            s0, s1 = self.offices[k].s, self.offices[(k + 1) % n].s
            if s1 <= s0:
                s1 += length
            for t in (s, s + length):
                if s0 <= t < s1:
                    return (k + (t - s0) / (s1 - s0)) % n
        return 0.0

    def position_s(self, at: float) -> float:
        """Arc length of position ``at`` in office units: office k's centre is ``k``; wraps."""
        n = len(self.offices)
        k = math.floor(at) % n
        frac = at - math.floor(at)
        s0 = self.offices[k].s
        s1 = self.offices[(k + 1) % n].s
        if s1 <= s0:
            s1 += self.loop.length
        return (s0 + frac * (s1 - s0)) % self.loop.length


def load_map(path: str | Path) -> MapSpec:
    """Read and validate the map at ``path``, or the bundled map of that name (``"galbraith"``).

    Args:
        path: a map file; a path that exists wins over a bundled map's name.

    Returns:
        The validated map, with its loop built.

    Raises:
        MapError: no such file or bundled map (naming the bundled ones), a file that is not a regular
            file or is too large, malformed YAML, or an invalid map (file, line, key path, expectation).

    >>> spec = load_map("galbraith")
    >>> spec.name, len(spec.offices), spec.colour_names
    ('galbraith', 11, ('green', 'orange', 'purple', 'yellow'))
    """
    return map_from_document(map_document(path))


def map_document(path: str | Path) -> Document:
    """The parsed YAML of the map at ``path``, or of the bundled map of that name; not yet validated.

    See :func:`mailsim.world.bundled.resolve_map` for how a name is resolved.
    """
    return load_yaml(resolve_map(path))


def map_from_document(doc: Document) -> MapSpec:
    """Validate a parsed YAML document as a map."""
    return _Validator(doc).run()


class _Validator:
    """Checks a map document part by part; a part that fails is noted and the parts that do not depend
    on it are still checked, so that one run finds every independent problem (:attr:`problems`)."""

    def __init__(self, doc: Document) -> None:
        self.doc = doc
        self.problems: list[MailsimError] = []

    def note(self, problem: Exception) -> None:
        assert isinstance(problem, MailsimError)  # what Document.error makes
        self.problems.append(problem)

    def keep(self, check: Callable[[], _T], fallback: _T) -> _T:
        """``check()``, or ``fallback`` with its error noted."""
        try:
            return check()
        except MailsimError as exc:
            self.problems.append(exc)
            return fallback

    def fail(self, path: KeyPath, message: str) -> Exception:
        return self.doc.error(path, message)

    # --- generic checks ---

    def mapping(
        self, value: Any, path: KeyPath, allowed: tuple[str, ...], required: tuple[str, ...] = ()
    ) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(path, f"expected a mapping with keys {', '.join(allowed)}; got {_show(value)}")
        for key in value:
            if key not in allowed:  # noted, and the known keys still checked
                hint = did_you_mean(key, allowed) or f" Expected one of: {', '.join(allowed)}."
                self.note(self.fail((*path, key), f"unknown key {key!r}.{hint}"))
        for key in required:
            if key not in value:
                raise self.fail(path, f"missing key {key!r}" + ("" if path else " at the top level"))
        return value

    def number(self, value: Any, path: KeyPath, kind: Number) -> float:
        try:
            number = kind.parse(value)
        except ValueError:
            raise self.fail(path, f"expected {kind.expect}; got {_show(value)}") from None
        assert number is not None
        return number

    def rgb(self, value: Any, path: KeyPath) -> RGB:
        ok = (
            isinstance(value, list)
            and len(value) == 3
            and all(isinstance(c, int) and not isinstance(c, bool) and 0 <= c <= 255 for c in value)
        )
        if not ok:
            raise self.fail(path, f"expected an RGB triple of integers 0-255, e.g. [255, 174, 0]; got {_show(value)}")
        return (value[0], value[1], value[2])

    def point(self, value: Any, path: KeyPath) -> tuple[float, float]:
        ok = (
            isinstance(value, list)
            and len(value) == 2
            and all(isinstance(c, int | float) and not isinstance(c, bool) and math.isfinite(c) for c in value)
        )
        if not ok:
            raise self.fail(path, f"expected a point [x, y] in metres; got {_show(value)}")
        return (float(value[0]), float(value[1]))

    def text(self, value: Any, path: KeyPath) -> str:
        if not isinstance(value, str):
            raise self.fail(path, f"expected a string; got {_show(value)}")
        return value

    # --- the map ---

    def run(self) -> MapSpec:
        if self.doc.data is None:
            raise self.fail((), "the file is empty; expected a map with keys palette, line and offices")
        top = self.mapping(self.doc.data, (), _TOP_KEYS, _REQUIRED_TOP)
        keep = self.keep
        name = keep(lambda: self.text(top.get("name", Path(self.doc.name).stem), ("name",)), "")
        description = keep(lambda: self.text(top.get("description", ""), ("description",)), "")
        resolution = keep(lambda: self.number(top.get("resolution", 0.005), ("resolution",), RESOLUTION), 0.005)
        floor = keep(lambda: self.rgb(top.get("floor", [255, 255, 255]), ("floor",)), (255, 255, 255))
        palette = keep(lambda: self.palette(top["palette"]), None)
        line = keep(lambda: self.mapping(top["line"], ("line",), _LINE_KEYS, ("width", "path")), None)
        loop: Loop | None = None
        line_colour: RGB = (0, 0, 0)
        width: float | None = None  # unknown (missing or invalid): the offices' distance to it is not checked
        radius = 0.0
        vertices: list[tuple[float, float]] = []
        if line is not None:
            line_colour = keep(lambda: self.rgb(line.get("colour", [0, 0, 0]), ("line", "colour")), (0, 0, 0))
            width = keep(lambda: self.number(line["width"], ("line", "width"), POSITIVE), None)
            radius = keep(
                lambda: self.number(line.get("corner_radius", 0.0), ("line", "corner_radius"), NONNEGATIVE), -1.0
            )
            vertices = keep(lambda: self.path(line["path"]), [])
            if vertices and radius >= 0:
                loop = keep(lambda: self.loop(vertices, radius), None)
        size: dict[str, Any] = keep(lambda: self.mapping(top.get("office_size", {}), ("office_size",), _SIZE_KEYS), {})
        default_length = keep(lambda: self.number(size.get("length", 0.5), ("office_size", "length"), POSITIVE), 0.5)
        default_width = keep(lambda: self.number(size.get("width", 0.4), ("office_size", "width"), POSITIVE), 0.4)
        doors = top.get("doors", "inside")
        if doors not in DOORS:
            hint = did_you_mean(doors, DOORS) if isinstance(doors, str) else ""
            got = f"{_show(doors)}.{hint}" if hint else _show(doors)
            self.note(self.fail(("doors",), f"expected 'inside' or 'outside'; got {got}"))
        no_offices: tuple[Office, ...] = ()
        offices = keep(
            lambda: self.offices(top["offices"], palette, loop, width, default_length, default_width), no_offices
        )
        no_defaults: tuple[Setting, ...] = ()
        defaults = keep(lambda: self.defaults(top.get("defaults", {})), no_defaults)
        if self.problems or palette is None or loop is None:  # (no palette or loop: a problem was noted)
            first = self.problems[0]
            first.problems = tuple(self.problems)
            raise first
        self.check_floor(vertices, offices, resolution, top)
        assert width is not None  # (else a problem was noted)
        spec = MapSpec(
            name=name,
            description=description,
            source=self.doc.name,
            resolution=resolution,
            floor=floor,
            palette=palette,
            line_colour=line_colour,
            line_width=width,
            corner_radius=radius,
            path=tuple(vertices),
            doors=doors,
            offices=offices,
            defaults=defaults,
            loop=loop,
        )
        spec.config()  # the defaults' map-dependent values, e.g. start.at, checked with their lines
        return spec

    def check_floor(
        self, vertices: list[tuple[float, float]], offices: tuple[Office, ...], resolution: float, top: dict[str, Any]
    ) -> None:
        """The floor raster must stay within :data:`MAX_PIXELS`; blame the widest patch if it alone makes
        the floor too large (the path's own extent fits), else the resolution."""
        widest = max(offices, key=lambda o: o.width)
        cols, rows = floor_size(vertices, widest.width, resolution)
        if cols * rows <= MAX_PIXELS:
            return
        bare_cols, bare_rows = floor_size(vertices, 0.0, resolution)
        if bare_cols * bare_rows <= MAX_PIXELS:
            entry = top["offices"][widest.id]
            path: KeyPath = ("offices", widest.id, "width") if "width" in entry else ("office_size", "width")
            raise self.fail(
                path,
                f"{widest.width:g} m makes the floor {cols} x {rows} pixels at {resolution:g} m per pixel, more than "
                f"the {MAX_PIXELS // 1_000_000} million allowed; expected a patch a few tenths of a metre wide",
            )
        raise self.fail(
            ("resolution",),
            f"the floor would be {cols} x {rows} pixels at {resolution:g} m per pixel; "
            f"expected at most {MAX_PIXELS // 1_000_000} million: use a coarser resolution",
        )

    def loop(self, vertices: list[tuple[float, float]], radius: float) -> Loop:
        try:
            return build_loop(vertices, radius)
        except ValueError as exc:
            raise self.fail(
                ("line", "corner_radius") if "corner_radius" in str(exc) else ("line", "path"), str(exc)
            ) from None

    def palette(self, value: Any) -> dict[str, RGB]:
        path: KeyPath = ("palette",)
        if not isinstance(value, dict) or len(value) < 2:
            raise self.fail(path, f"expected a mapping of at least two colour names to RGB triples; got {_show(value)}")
        out: dict[str, RGB] = {}
        for name, rgb in value.items():
            if not _NAME.match(name):
                raise self.fail((*path, name), f"colour name {name!r} must be lower-case letters, digits, '_' or '-'")
            out[name] = self.rgb(rgb, (*path, name))
        seen: dict[RGB, str] = {}
        for name, rgb in out.items():
            if rgb in seen:
                raise self.fail((*path, name), f"same RGB as {seen[rgb]!r}; colours must be distinguishable")
            seen[rgb] = name
        return out

    def path(self, value: Any) -> list[tuple[float, float]]:
        path: KeyPath = ("line", "path")
        if not isinstance(value, list) or len(value) < 4:
            raise self.fail(
                path,
                f"expected a closed list of at least 4 points [x, y] (the first repeated last); got {_show(value)}",
            )
        points = [self.point(p, (*path, i)) for i, p in enumerate(value)]
        if math.dist(points[0], points[-1]) > 1e-9:
            raise self.fail(
                (*path, len(points) - 1),
                f"the path is open: it ends at {value[-1]} but starts at {value[0]}; "
                "expected a closed loop (repeat the first point at the end)",
            )
        points = points[:-1]
        for i in range(len(points)):
            if math.dist(points[i], points[(i + 1) % len(points)]) < 1e-9:
                raise self.fail((*path, i + 1), f"repeats the point before it [{points[i][0]:g}, {points[i][1]:g}]")
        if len(points) < 3:
            raise self.fail(path, "expected at least 3 distinct corners")
        crossing = _self_crossing(points)
        if crossing is not None:
            i, j = crossing
            raise self.fail(
                (*path, j), f"the edge from point {j} crosses the edge from point {i}; the loop must not cross itself"
            )
        return points

    def offices(
        self,
        value: Any,
        palette: Mapping[str, RGB] | None,
        loop: Loop | None,
        line_width: float | None,
        length: float,
        width: float,
    ) -> tuple[Office, ...]:
        """The offices, each checked on its own; their order only once every one is valid (and the
        colours and places only against a valid palette and loop)."""
        path: KeyPath = ("offices",)
        if not isinstance(value, list) or not value:
            raise self.fail(path, f"expected a list of offices in travel order; got {_show(value)}")
        offices = [
            self.keep(lambda i=i, item=item: self.office(i, item, palette, loop, line_width, length, width), None)  # type: ignore[misc]
            for i, item in enumerate(value)
        ]
        if any(o is None for o in offices) or loop is None or palette is None:
            return ()
        checked = [o for o in offices if o is not None]
        self.check_order(checked, loop)
        return tuple(checked)

    def office(
        self,
        i: int,
        item: Any,
        palette: Mapping[str, RGB] | None,
        loop: Loop | None,
        line_width: float | None,
        length: float,
        width: float,
    ) -> Office:
        ipath: KeyPath = ("offices", i)
        entry = self.mapping(item, ipath, _OFFICE_KEYS, ("colour", "at"))
        colour = entry["colour"]
        names = palette or {}
        if not isinstance(colour, str):
            raise self.fail(
                (*ipath, "colour"), f"expected a palette colour name, one of {', '.join(names)}; got {_show(colour)}"
            )
        if palette is not None and colour not in palette:
            hint = did_you_mean(str(colour), palette) or f" Palette colours: {', '.join(palette)}."
            raise self.fail((*ipath, "colour"), f"unknown colour {colour!r}.{hint}")
        x, y = self.point(entry["at"], (*ipath, "at"))
        s = 0.0
        if loop is not None:
            s, _, dist = loop.project(x, y)
            if line_width is not None and dist > line_width:
                raise self.fail(
                    (*ipath, "at"), f"[{x:g}, {y:g}] is {dist:.3g} m from the line; expected a point on the line"
                )
        office_length = self.number(entry.get("length", length), (*ipath, "length"), POSITIVE)
        office_width = self.number(entry.get("width", width), (*ipath, "width"), POSITIVE)
        return Office(i, colour, s, office_length, office_width)

    def check_order(self, offices: list[Office], loop: Loop) -> None:
        """Offices must follow each other along the travel direction, within one lap, not touching."""
        n = len(offices)
        previous = 0.0
        for i in range(1, n):
            ahead = (offices[i].s - offices[0].s) % loop.length  # distance travelled from office 0
            if abs(offices[i].s - offices[i - 1].s) < 1e-9:
                raise self.fail(
                    ("offices", i, "at"),
                    f"office {i} is at the same place as office {i - 1}; expected each office at its own place",
                )
            if ahead <= previous:
                raise self.fail(
                    ("offices", i, "at"),
                    f"office {i} comes before office {i - 1} along the line (counting from office 0); "
                    "expected offices listed in travel order (the direction of line.path)",
                )
            previous = ahead
        for i in range(n if n > 1 else 0):
            a, b = offices[i], offices[(i + 1) % n]
            gap = (b.s - a.s) % loop.length
            if gap - a.length / 2 - b.length / 2 <= 0:
                raise self.fail(("offices", b.id), f"overlaps office {a.id}; expected patches that do not touch")

    def defaults(self, value: Any) -> tuple[Setting, ...]:
        path: KeyPath = ("defaults",)
        if not isinstance(value, dict):
            raise self.fail(path, f"expected a mapping of config sections; got {_show(value)}")
        settings = []
        for key, raw in flatten(value):
            key_path: KeyPath = (*path, *key.split("."))
            settings.append(Setting(key, raw, self.doc.where(key_path), format_path(key_path)))
        apply_settings(Config(), settings)  # every key and value is checked now, with its line
        return tuple(settings)


def floor_grid(
    path: Sequence[tuple[float, float]], office_width: float, resolution: float
) -> tuple[float, float, int, int]:
    """(x_min, y_max, columns, rows) of the floor raster around ``path``: whole pixels of ``resolution``
    m, with :data:`FLOOR_MARGIN` beyond offices ``office_width`` wide (what :func:`~mailsim.world.raster.rasterise`
    draws)."""
    reach = office_width / 2 + FLOOR_MARGIN
    xs, ys = [p[0] for p in path], [p[1] for p in path]
    x0 = math.floor((min(xs) - reach) / resolution) * resolution
    y1 = math.ceil((max(ys) + reach) / resolution) * resolution
    cols = math.ceil((max(xs) + reach - x0) / resolution)
    rows = math.ceil((y1 - (min(ys) - reach)) / resolution)
    return x0, y1, cols, rows


def floor_size(path: Sequence[tuple[float, float]], office_width: float, resolution: float) -> tuple[int, int]:
    """(columns, rows) of the floor raster around ``path`` (see :func:`floor_grid`)."""
    return floor_grid(path, office_width, resolution)[2:]


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _self_crossing(points: list[tuple[float, float]]) -> tuple[int, int] | None:
    """Indices (i, j) of two non-adjacent edges that intersect, or None."""
    n = len(points)
    edges = [(points[i], points[(i + 1) % n]) for i in range(n)]
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue
            if _segments_cross(*edges[i], *edges[j]):
                return i, j
    return None


def _segments_cross(
    p1: tuple[float, float], p2: tuple[float, float], q1: tuple[float, float], q2: tuple[float, float]
) -> bool:
    def orient(a: tuple[float, float], b: tuple[float, float], c: tuple[float, float]) -> float:
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

    d1, d2 = orient(q1, q2, p1), orient(q1, q2, p2)
    d3, d4 = orient(p1, p2, q1), orient(p1, p2, q2)
    return (d1 * d2 < 0) and (d3 * d4 < 0)
