"""The loop's geometry: a closed polyline with rounded corners, parametrised by arc length.

Arc length ``s`` runs in travel order from the end of the first corner's fillet (just after ``path[0]``)
and wraps at :attr:`Loop.length`. Lateral offsets are positive to the left of the travel direction.
Everything here is pure Python floats: it runs at set-up and for ground truth, not per camera pixel.
"""

from __future__ import annotations

import bisect
import math

from mailsim.frozen import frozen

__all__ = ["Arc", "Loop", "Segment", "Straight", "build_loop"]

Point = tuple[float, float]


@frozen
class Straight:
    """A straight piece from ``start`` in direction ``heading`` for ``length`` metres."""

    start: Point
    heading: float
    length: float

    def at(self, u: float) -> tuple[float, float, float]:
        c, s = math.cos(self.heading), math.sin(self.heading)
        return self.start[0] + u * c, self.start[1] + u * s, self.heading

    def project(self, x: float, y: float) -> tuple[float, float, float]:
        """(u along the piece, clamped; lateral offset, left positive; distance)."""
        c, s = math.cos(self.heading), math.sin(self.heading)
        dx, dy = x - self.start[0], y - self.start[1]
        u = min(max(dx * c + dy * s, 0.0), self.length)
        px, py = self.start[0] + u * c, self.start[1] + u * s
        lateral = -(x - px) * s + (y - py) * c
        return u, lateral, math.hypot(x - px, y - py)


@frozen
class Arc:
    """A circular fillet about ``centre``; ``sweep`` is signed (CCW positive), ``start_angle`` polar."""

    centre: Point
    radius: float
    start_angle: float
    sweep: float

    @property
    def length(self) -> float:
        return self.radius * abs(self.sweep)

    def at(self, u: float) -> tuple[float, float, float]:
        turn = math.copysign(1.0, self.sweep)
        angle = self.start_angle + turn * u / self.radius
        x = self.centre[0] + self.radius * math.cos(angle)
        y = self.centre[1] + self.radius * math.sin(angle)
        return x, y, angle + turn * math.pi / 2

    def project(self, x: float, y: float) -> tuple[float, float, float]:
        turn = math.copysign(1.0, self.sweep)
        rel = math.atan2(y - self.centre[1], x - self.centre[0]) - self.start_angle
        rel = (turn * rel) % (2 * math.pi)  # angle travelled from the start, in [0, 2 pi)
        span = abs(self.sweep)
        if rel > span:  # outside the fillet: the nearer end
            rel = span if rel - span < 2 * math.pi - rel else 0.0
        u = rel * self.radius
        px, py, _ = self.at(u)
        r = math.hypot(x - self.centre[0], y - self.centre[1])
        lateral = turn * (self.radius - r)
        return u, lateral, math.hypot(x - px, y - py)


Segment = Straight | Arc


@frozen
class Loop:
    """A closed path of segments with cumulative arc lengths."""

    segments: tuple[Segment, ...]
    starts: tuple[float, ...]
    length: float
    ccw: bool

    def at(self, s: float) -> tuple[float, float, float]:
        """(x, y, heading) at arc length ``s`` (wrapped)."""
        s %= self.length
        i = max(bisect.bisect_right(self.starts, s) - 1, 0)
        seg = self.segments[i]
        return seg.at(min(s - self.starts[i], seg.length))

    def normal(self, s: float) -> Point:
        """Unit normal pointing to the left of travel at ``s``."""
        _, _, heading = self.at(s)
        return -math.sin(heading), math.cos(heading)

    def project(self, x: float, y: float) -> tuple[float, float, float]:
        """(arc length of the nearest point, lateral offset left positive, distance) of ``(x, y)``."""
        best = (0.0, 0.0, math.inf)
        for start, seg in zip(self.starts, self.segments, strict=True):
            u, lateral, dist = seg.project(x, y)
            if dist < best[2]:
                best = ((start + u) % self.length, lateral, dist)
        return best

    def bends(self) -> list[tuple[float, float]]:
        """Arc lengths ``(start, end)`` of each place where the line turns: a corner's fillet, or a sharp
        corner (``start == end``) where two straight pieces meet at an angle."""
        out = []
        for i, (start, seg) in enumerate(zip(self.starts, self.segments, strict=True)):
            if isinstance(seg, Arc):
                out.append((start, start + seg.length))
                continue
            before = self.segments[i - 1]
            if isinstance(before, Straight) and abs(_wrap(seg.heading - before.heading)) > 1e-9:
                out.append((start, start))
        return out

    def clearance(self, s: float) -> float:
        """The distance along the line from arc length ``s`` to the nearest bend (see :meth:`bends`), metres;
        negative when ``s`` is on a fillet: how far into it, from its nearer end. ``inf`` on a loop without one.

        >>> loop = build_loop([(0, 0), (4, 0), (4, 3), (0, 3)], 0.5)
        >>> round(loop.clearance(1.0), 6), round(loop.clearance(2.7), 6)  # the first side runs from 0 to 3
        (1.0, 0.3)
        >>> round(loop.clearance(3.1), 6)  # 0.1 m into the next corner's fillet
        -0.1
        """
        s %= self.length
        best = math.inf
        for a, b in self.bends():
            into = (s - a) % self.length
            if into <= b - a:
                return -min(into, b - a - into)
            best = min(best, (a - s) % self.length, (s - b) % self.length)
        return best

    def ribbon(self, s0: float, s1: float, left: float, right: float, step: float) -> list[Point]:
        """Polygon covering arc lengths ``s0..s1`` from ``right`` (metres, right of travel) to ``left``.

        Corners of the path inside the span are followed; ``step`` bounds the spacing of the points.
        """
        ss = _stations(self, s0, s1, step)
        left_side, right_side = [], []
        for s in ss:
            x, y, h = self.at(s)
            nx, ny = -math.sin(h), math.cos(h)
            left_side.append((x + left * nx, y + left * ny))
            right_side.append((x - right * nx, y - right * ny))
        return left_side + right_side[::-1]


def _stations(loop: Loop, s0: float, s1: float, step: float) -> list[float]:
    """Arc lengths from s0 to s1 (s1 > s0, may exceed one lap) including every segment joint."""
    n = max(math.ceil((s1 - s0) / step), 1)
    points = {s0 + (s1 - s0) * k / n for k in range(n + 1)}
    lap = math.floor(s0 / loop.length) * loop.length
    for base in (lap, lap + loop.length):
        points.update(base + start for start in loop.starts if s0 < base + start < s1)
    return sorted(points)


def signed_area(vertices: list[Point]) -> float:
    """Shoelace area: positive when the vertices run counter-clockwise."""
    area = 0.0
    for (x0, y0), (x1, y1) in zip(vertices, vertices[1:] + vertices[:1], strict=True):
        area += x0 * y1 - x1 * y0
    return area / 2


def build_loop(vertices: list[Point], corner_radius: float) -> Loop:
    """The loop through ``vertices`` (closed, without repeating the first) with filleted corners.

    Raises ``ValueError`` with a sentence a map validator can quote when the corners do not fit.
    """
    n = len(vertices)
    headings = []
    for i in range(n):
        (x0, y0), (x1, y1) = vertices[i], vertices[(i + 1) % n]
        headings.append(math.atan2(y1 - y0, x1 - x0))
    edge_len = [math.dist(vertices[i], vertices[(i + 1) % n]) for i in range(n)]
    # The turn at vertex i, from edge i-1 into edge i, and the fillet's tangent length there.
    turns = [_wrap(headings[i] - headings[i - 1]) for i in range(n)]
    for i, turn in enumerate(turns):
        if abs(abs(turn) - math.pi) < 1e-9:
            raise ValueError(f"the path doubles back at point {i} {_show(vertices[i])}")
    tangent = [corner_radius * math.tan(abs(t) / 2) for t in turns]
    for i in range(n):
        if tangent[i] + tangent[(i + 1) % n] > edge_len[i] + 1e-12:
            raise ValueError(
                f"corner_radius {corner_radius:g} does not fit the edge from {_show(vertices[i])} "
                f"to {_show(vertices[(i + 1) % n])} ({edge_len[i]:g} m long); expected at most "
                f"{math.floor(_largest_radius(turns, edge_len, i) * 1000) / 1000:g} m"
            )
    segments: list[Segment] = []
    for i in range(n):
        h = headings[i]
        c, s = math.cos(h), math.sin(h)
        x0, y0 = vertices[i]
        straight_len = edge_len[i] - tangent[i] - tangent[(i + 1) % n]
        if straight_len > 1e-12:
            segments.append(Straight((x0 + tangent[i] * c, y0 + tangent[i] * s), h, straight_len))
        j = (i + 1) % n
        turn = turns[j]
        if tangent[j] > 1e-12:
            xa, ya = vertices[j][0] - tangent[j] * c, vertices[j][1] - tangent[j] * s
            side = math.copysign(1.0, turn)  # centre to the left for a left turn
            cx, cy = xa - side * corner_radius * s, ya + side * corner_radius * c
            segments.append(Arc((cx, cy), corner_radius, math.atan2(ya - cy, xa - cx), turn))
    starts, total = [], 0.0
    for seg in segments:
        starts.append(total)
        total += seg.length
    return Loop(tuple(segments), tuple(starts), total, signed_area(vertices) > 0)


def _show(point: Point) -> str:
    return f"[{point[0]:g}, {point[1]:g}]"


def _largest_radius(turns: list[float], edge_len: list[float], i: int) -> float:
    """The largest corner radius whose two fillets fit on edge ``i``."""
    n = len(edge_len)
    per_radius = math.tan(abs(turns[i]) / 2) + math.tan(abs(turns[(i + 1) % n]) / 2)
    return edge_len[i] / per_radius if per_radius else math.inf


def _wrap(angle: float) -> float:
    """``angle`` wrapped to (-pi, pi]."""
    angle = math.fmod(angle + math.pi, 2 * math.pi)
    if angle <= 0:
        angle += 2 * math.pi
    return angle - math.pi
