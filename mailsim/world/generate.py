"""Maps generated from a few parameters: a rectilinear loop with offices spaced for the report's timings.

:func:`generate_map` returns the commented YAML text of a map that :func:`~mailsim.world.mapspec.load_map`
accepts and on which ``maps check`` finds no phantom office. Everything but the colours follows from the
shape, the size and the number of offices; the colours are drawn from ``seed`` (one ``SeedSequence``, no
global RNG), so the same parameters always give the same text.

The spacing rule, for the seed report's constants at 0.10 m/s (see ``docs/maps.md``):

- neighbouring office centres at least :data:`SPACING` (1.1 m) apart along the line: 1.0 m is 10 s of
  driving plus the 3 s standing to measure, the report's 13 s detection interval; the 0.1 m is a second of
  slack, so one late detection does not make every following one late;
- every office centre at least :data:`CLEARANCE` (0.7 m) from a curve: the robot drives straight for 9 s
  after it detects an office, which must happen on a straight stretch it is already lined up with;
- corners of radius :data:`CORNER_RADIUS` (0.5 m), where the line's grey reading stays above the 210
  office threshold while the robot follows the curve (tighter ones read as phantom offices).
"""

from __future__ import annotations

import json
import math
import re
import textwrap
from collections.abc import Sequence
from typing import TYPE_CHECKING

from mailsim.errors import UsageError, did_you_mean, param
from mailsim.frozen import frozen
from mailsim.world.mapspec import DOORS

if TYPE_CHECKING:  # numpy is imported where a map is coloured: `maps new --help` needs none of it
    import numpy as np

__all__ = [
    "CLEARANCE",
    "CORNER_RADIUS",
    "PALETTE",
    "SHAPES",
    "SPACING",
    "Layout",
    "generate_map",
    "layout",
    "localizing_window",
]

TICK = 0.05
"""Grid of every generated coordinate, metres: the YAML shows round numbers and spacing checks are exact."""
SPACING = 1.1
"""Least distance between neighbouring office centres along the line, metres (14 s at 0.10 m/s + 3 s)."""
CLEARANCE = 0.7
"""Least distance from an office centre to the nearest curve of the line, metres."""
CORNER_RADIUS = 0.5
"""Radius of every corner, metres: the Galbraith map's, above which no phantom office is read."""
LINE_WIDTH = 0.03
OFFICE_SIZE = (0.5, 0.4)
MIN_SIDE, MAX_SIDE = 2.0, 20.0
"""Sides allowed for ``size``, metres: room for the corners' curves; a floor that stays under 20 M pixels."""
SHAPES = ("rectangle", "L")
"""``rectangle``: W x H. ``L``: the W x H rectangle without its top-right quarter, a concave corner."""
PALETTE: tuple[tuple[str, tuple[int, int, int]], ...] = (
    ("green", (72, 255, 72)),  # the seed report's four colour codes first, in its order
    ("orange", (255, 174, 0)),
    ("purple", (145, 145, 255)),
    ("yellow", (255, 255, 0)),
    ("red", (220, 40, 40)),
    ("blue", (30, 90, 230)),
    ("cyan", (0, 200, 200)),
    ("brown", (140, 90, 40)),
)
"""Colours the generator draws from, the first K: each at least 80 RGB units from every other (the report's
classifier takes the nearest) and each with a channel of 150 or less (its detector wants one <= 210)."""
MAX_RUN = 2
"""Most neighbouring offices of one colour. The Bayes filter gives 5% to "the robot stayed", so after the
third office of a run its belief there stays at 0.90, under the 0.92 it delivers at (0.948 after two)."""
CANDIDATES = 256
"""Colourings drawn from the seed; the one whose offices are told apart by the shortest run of colours wins."""

_T = round(1 / TICK)  # ticks per metre
_R, _C, _S = round(CORNER_RADIUS * _T), round(CLEARANCE * _T), round(SPACING * _T)

Point = tuple[int, int]


@frozen
class Layout:
    """A loop and its offices on the 5 cm grid: ``vertices`` counter-clockwise, ``offices`` in travel order."""

    shape: str
    vertices: tuple[Point, ...]
    offices: tuple[Point, ...]
    capacity: int
    """most offices the loop holds under the spacing rule"""

    @property
    def size(self) -> tuple[float, float]:
        xs, ys = [v[0] for v in self.vertices], [v[1] for v in self.vertices]
        return (max(xs) - min(xs)) * TICK, (max(ys) - min(ys)) * TICK

    @property
    def length(self) -> float:
        """Length of the filleted loop, metres (every corner turns 90 degrees)."""
        n = len(self.vertices)
        edges = sum(math.dist(self.vertices[i], self.vertices[(i + 1) % n]) for i in range(n)) * TICK
        return edges - n * (2 - math.pi / 2) * CORNER_RADIUS


def _vertices(shape: str, w: int, h: int) -> tuple[Point, ...]:
    if shape == "rectangle":
        return ((0, 0), (w, 0), (w, h), (0, h))
    return ((0, 0), (w, 0), (w, h // 2), (w // 2, h // 2), (w // 2, h), (0, h))


def _edge_capacity(length: int) -> int:
    usable = length - 2 * _R - 2 * _C
    return usable // _S + 1 if usable >= 0 else 0


def _edges(vertices: Sequence[Point]) -> list[tuple[Point, Point, int]]:
    n = len(vertices)
    out = []
    for i in range(n):
        a, b = vertices[i], vertices[(i + 1) % n]
        out.append((a, b, abs(b[0] - a[0]) + abs(b[1] - a[1])))  # axis-aligned: the length in ticks
    return out


def _allocate(capacities: Sequence[int], n: int) -> list[int]:
    """``n`` offices over the edges in proportion to their capacities (largest remainder, capped)."""
    total = sum(capacities)
    shares = [n * c / total for c in capacities]
    counts = [math.floor(s) for s in shares]
    order = sorted(range(len(shares)), key=lambda i: (-(shares[i] - counts[i]), i))
    while sum(counts) < n:
        for i in order:
            if sum(counts) < n and counts[i] < capacities[i]:
                counts[i] += 1
    return counts


def _place(a: Point, b: Point, length: int, count: int) -> list[Point]:
    """``count`` office centres spread evenly over the part of edge a->b clear of its curves."""
    usable = length - 2 * _R - 2 * _C
    if count == 0:
        return []
    if count == 1:
        offsets = [usable // 2]
    else:
        step = usable // (count - 1)
        first = (usable - step * (count - 1)) // 2
        offsets = [first + i * step for i in range(count)]
    dx, dy = (b[0] - a[0]) // length, (b[1] - a[1]) // length
    return [(a[0] + dx * (_R + _C + o), a[1] + dy * (_R + _C + o)) for o in offsets]


def layout(shape: str, size: tuple[float, float], n_offices: int) -> Layout:
    """The loop of ``shape`` and ``size`` (metres, rounded to 5 cm) with ``n_offices`` placed on it.

    Raises :class:`UsageError` when the loop cannot hold that many offices under the spacing rule.
    """
    w, h = (round(side * _T) for side in size)
    vertices = _vertices(shape, w, h)
    edges = _edges(vertices)
    capacities = [_edge_capacity(length) for _, _, length in edges]
    capacity = sum(capacities)
    if n_offices > capacity:
        fits = default_size(shape, n_offices)  # itself an error when no size fits
        raise UsageError(
            f"{param('offices')}: too many offices for the {_fmt(w * TICK)} x {_fmt(h * TICK)} m {shape}; "
            f"got {n_offices}, "
            f"expected at most {capacity} (centres {SPACING:g} m apart and {CLEARANCE:g} m clear of every curve). "
            f"A {_fmt(fits[0])} x {_fmt(fits[1])} m {shape} holds {n_offices}: "
            f"leave out {param('size')}, or ask for fewer."
        )
    counts = _allocate(capacities, n_offices)
    offices = [p for (a, b, length), count in zip(edges, counts, strict=True) for p in _place(a, b, length, count)]
    return Layout(shape, vertices, tuple(offices), capacity)


def _capacity(shape: str, side: int) -> int:
    return sum(_edge_capacity(length) for _, _, length in _edges(_vertices(shape, side, side)))


def default_size(shape: str, n_offices: int) -> tuple[float, float]:
    """The smallest square (in 5 cm steps, at most :data:`MAX_SIDE`) whose loop of ``shape`` holds
    ``n_offices``; a :class:`UsageError` when even the largest does not."""
    largest = round(MAX_SIDE * _T)
    if _capacity(shape, largest) < n_offices:
        raise UsageError(
            f"{param('offices')}: too many offices for any {shape} of the generator; got {n_offices}, expected at most "
            f"{_capacity(shape, largest)} (a {MAX_SIDE:g} x {MAX_SIDE:g} m loop)"
        )
    side = round(MIN_SIDE * _T)
    while _capacity(shape, side) < n_offices:
        side += 1
    return side * TICK, side * TICK


def localizing_window(colours: Sequence[int]) -> int | None:
    """The fewest offices in a row whose colours tell every office of the loop from every other.

    After that many measurements the colours seen so far happen at one office only. None when no run is
    enough: the colours repeat with a period shorter than the loop, and no robot could localize on it.

    >>> localizing_window([0, 1, 2]), localizing_window([0, 0, 1]), localizing_window([0, 1, 0, 1])
    (1, 2, None)
    """
    n = len(colours)
    for w in range(1, n + 1):
        windows = {tuple(colours[(i - j) % n] for j in range(w)) for i in range(n)}
        if len(windows) == n:
            return w
    return None


def longest_run(colours: Sequence[int]) -> int:
    """The most neighbouring offices, around the loop, that share a colour.

    >>> longest_run([0, 1, 1, 2]), longest_run([0, 1, 2, 0]), longest_run([1, 1, 1])
    (2, 2, 3)
    """
    n = len(colours)
    if len(set(colours)) == 1:
        return n
    start = next(i for i in range(n) if colours[i] != colours[i - 1])  # the start of a run
    best = run = 0
    for j in range(n):
        run = run + 1 if j and colours[(start + j) % n] == colours[(start + j - 1) % n] else 1
        best = max(best, run)
    return best


def _draw_colours(rng: np.random.Generator, n: int, k: int) -> list[int]:
    """One colouring: each office's colour uniform among those allowed, never a third in a row, and the
    colours not used yet forced once only as many offices are left as there are such colours."""
    colours: list[int] = []
    unused = set(range(k))
    for i in range(n):
        if len(unused) == n - i:
            allowed = sorted(unused)
        else:
            banned = colours[-1] if len(colours) >= MAX_RUN and len(set(colours[-MAX_RUN:])) == 1 else None
            allowed = [c for c in range(k) if c != banned]
        colour = allowed[int(rng.integers(len(allowed)))]
        colours.append(colour)
        unused.discard(colour)
    return colours


def colour_offices(n_offices: int, n_colours: int, seed: int) -> list[int]:
    """Palette indices for ``n_offices``, every colour used, from ``seed``: of :data:`CANDIDATES` drawn
    without a run of more than :data:`MAX_RUN` offices of one colour around the loop, the one with the
    shortest :func:`localizing_window` (the first of equals)."""
    import numpy as np

    rng = np.random.default_rng(np.random.SeedSequence(seed))
    best: list[int] = []
    best_window = math.inf
    for _ in range(CANDIDATES):
        candidate = _draw_colours(rng, n_offices, n_colours)
        if longest_run(candidate) > MAX_RUN:  # a run across office 0, where the loop closes
            continue
        window = localizing_window(candidate)
        if window is not None and window < best_window:
            best, best_window = candidate, window
    if not best:  # e.g. 3 offices of 2 colours: a run of 3, or colours that repeat around the loop
        raise UsageError(
            f"{param('offices')}, {param('colours')}: none of {CANDIDATES} colourings of {n_offices} offices "
            f"in {n_colours} colours drawn from the seed tells every office apart without a colour three times "
            "in a row; "
            f"expected more offices or colours, or another {param('seed')}"
        )
    return best


def check_parameters(n_offices: int, n_colours: int, shape: str, doors: str) -> str:
    """``shape`` as spelled in :data:`SHAPES`, or a :class:`UsageError` naming the bad parameter."""
    if n_offices < 2:
        raise UsageError(f"{param('offices')}: too few offices for a loop; got {n_offices}, expected at least 2")
    if not 2 <= n_colours <= len(PALETTE):
        what = "too few colours to tell offices apart" if n_colours < 2 else "more colours than the palette has"
        raise UsageError(f"{param('colours')}: {what}; got {n_colours}, expected 2 to {len(PALETTE)}")
    if n_colours > n_offices:
        raise UsageError(
            f"{param('colours')}: more colours than offices; got {n_colours} for {n_offices} offices, "
            f"expected at most {n_offices} (every colour is used)"
        )
    spelled = next((s for s in SHAPES if s.lower() == shape.lower()), None)
    if spelled is None:
        hint = did_you_mean(shape, SHAPES)
        raise UsageError(f"{param('shape')}: unknown shape {shape!r}; expected {' or '.join(SHAPES)}.{hint}")
    if doors not in DOORS:
        raise UsageError(f"{param('doors')}: got {doors!r}, expected inside or outside.{did_you_mean(doors, DOORS)}")
    return spelled


def check_size(size: tuple[float, float]) -> None:
    for side in size:
        if not (math.isfinite(side) and MIN_SIDE <= side <= MAX_SIDE):
            raise UsageError(
                f"{param('size')}: got {_fmt(size[0])} x {_fmt(size[1])} m, "
                f"expected sides of {MIN_SIDE:g} to {MAX_SIDE:g} m"
            )


def generate_map(
    *,
    offices: int,
    colours: int,
    seed: int,
    size: tuple[float, float] | None = None,
    shape: str = "rectangle",
    doors: str = "inside",
    name: str = "generated",
) -> str:
    """The commented YAML text of a map of ``offices`` offices in ``colours`` colours drawn from ``seed``.

    ``size`` is the loop's width and height in metres (rounded to 5 cm; default: the smallest square that
    holds the offices); ``shape`` one of :data:`SHAPES`; ``doors`` ``inside`` or ``outside``. Parameters
    that cannot make a valid map raise :class:`UsageError`.
    """
    shape = check_parameters(offices, colours, shape, doors)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise UsageError(f"{param('seed')}: got {seed!r}, expected an integer >= 0")
    if size is not None:
        check_size(size)
    plan = layout(shape, size or default_size(shape, offices), offices)
    indices = colour_offices(offices, colours, seed)
    return _yaml(plan, indices, colours, seed, doors, name, given_size=size is not None)


# --- the YAML text ---------------------------------------------------------------------------------------


def _fmt(x: float) -> str:
    return f"{round(x, 3):g}"


def _scalar(text: str) -> str:
    """``text`` as a YAML scalar: bare when it is a plain word, else double-quoted (JSON is valid YAML)."""
    return text if re.fullmatch(r"[A-Za-z][A-Za-z0-9_.-]*", text) else json.dumps(text)


def _point(p: Point) -> str:
    return f"[{_fmt(p[0] * TICK)}, {_fmt(p[1] * TICK)}]"


def _yaml(plan: Layout, indices: Sequence[int], k: int, seed: int, doors: str, name: str, given_size: bool) -> str:
    n = len(plan.offices)
    names = [PALETTE[i][0] for i in range(k)]
    lap = plan.length / 0.10 + 3.0 * n  # seconds: driven at 0.10 m/s, standing 3 s at each office
    max_time = math.ceil(3 * lap / 100) * 100
    lines = [
        *_header(plan, indices, k, seed, doors, given_size),
        f"name: {_scalar(name)}",
        f"description: generated {plan.shape}, {n} offices, {k} colours, doors {doors}, seed {seed}",
        "resolution: 0.005            # metres per pixel of the rasterised floor",
        "floor: [255, 255, 255]",
        "",
        "palette:                     # the first colours of the generator's palette, the report's four first",
        *(f"  {c}: [{', '.join(map(str, rgb))}]" for c, rgb in PALETTE[:k]),
        "",
        "line:",
        "  colour: [0, 0, 0]",
        f"  width: {LINE_WIDTH:g}                # 12.5% of the camera's 0.24 m view: the line reads (223, 223, 223)",
        f"  corner_radius: {CORNER_RADIUS:g}",
        f"  path: [{', '.join(_point(v) for v in (*plan.vertices, plan.vertices[0]))}]",
        "",
        f"office_size: {{length: {OFFICE_SIZE[0]:g}, width: {OFFICE_SIZE[1]:g}}}",
        f"doors: {doors}",
        "",
        "offices:",
    ]
    width = max(len(c) for c in names)
    for i, (p, c) in enumerate(zip(plan.offices, indices, strict=True)):
        entry = f"  - {{colour: {names[c] + ',':<{width + 1}} at: {_point(p)}}}"
        lines.append(f"{entry:<44}# {i}")
    lines += ["", "defaults:", "  start: {at: 0.5}           # between office 0 and office 1"]
    if max_time > 900:
        lines.append(f"  sim: {{max_time: {max_time}}}       # about three laps; the default 900 s is less")
    return "\n".join(lines) + "\n"


def _header(plan: Layout, indices: Sequence[int], k: int, seed: int, doors: str, given_size: bool) -> list[str]:
    """The comment at the top of a generated map: how it was made, and why it is spaced as it is."""
    (w, h), n, window = plan.size, len(plan.offices), localizing_window(indices)
    command = f"mailsim maps new --offices {n} --colours {k}"
    command += f" --size {_fmt(w)} {_fmt(h)}" if given_size else ""
    command += "" if plan.shape == "rectangle" else f" --shape {plan.shape}"
    command += "" if doors == "inside" else f" --doors {doors}"
    if plan.shape == "rectangle":
        outline = f"A {_fmt(w)} x {_fmt(h)} m rectangle"
    else:
        outline = (
            f"An L-shaped loop in a {_fmt(w)} x {_fmt(h)} m box (the top-right quarter cut away: a concave corner)"
        )
    paragraphs = [
        f"Generated by: {command} --seed {seed}",
        f"{outline}, run counter-clockwise: {plan.length:.2f} m of line with {n} offices in {k} colours, the doors "
        f"{doors} the loop (the robot turns {'left' if doors == 'inside' else 'right'} to deliver).",
        "The offices are spaced for the seed report's timing constants at 0.10 m/s: neighbouring centres at least "
        f"{SPACING:g} m apart (10 s of driving and 3 s standing reach the 13 s detection interval, with a second of "
        f"slack), every centre at least {CLEARANCE:g} m from a curve (after a detection the robot drives straight "
        "for 9 s, so it must detect an office on a straight it is lined up with), and corners of "
        f"{CORNER_RADIUS:g} m radius, which keep the line's grey reading above the 210 office threshold.",
        f"The colours are drawn from seed {seed}: every colour is used, no colour three times in a row (the Bayes "
        "filter would stay under its 0.92 delivery confidence at the third), and any "
        f"{window} offices in a row have colours that no other {window} in a row have, so the robot can tell "
        f"where it is once it has measured {window} (a few more to be 0.92 sure).",
    ]
    lines: list[str] = []
    for paragraph in paragraphs:
        lines += ["#"] if lines else []
        lines += textwrap.wrap(paragraph, 108, initial_indent="# ", subsequent_indent="# ", break_on_hyphens=False)
    return lines
