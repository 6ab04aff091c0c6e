"""One picture of a whole episode: the path driven, the colours measured, the deliveries, the confidence.

On the map: the trajectory, the start (arrow) and the final pose, a disc in the measured colour on the
outside of each office patch for every measurement there (several visits side by side, a wrong
colour ringed in red), and the offices' ids badged with how their deliveries went. Beside it: the
outcome, and a plot of the belief's confidence at each measurement against simulated time.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from pathlib import Path

from PIL import Image, ImageDraw

from mailsim.episode import EpisodeResult
from mailsim.files import check_output, save_atomic
from mailsim.frozen import frozen
from mailsim.messages import Event, EventKind
from mailsim.render.mapimage import XY, Font, MapView, font
from mailsim.render.marks import (
    BAD,
    BODY,
    BODY_EDGE,
    GOOD,
    HEADING,
    INK,
    MUTED,
    PANEL,
    TRACK,
    TRAIL,
    badge,
    cross,
    dashed,
    disc,
    end_mark,
    heading_mark,
    map_badges,
    robot_outline,
    tick,
)
from mailsim.render.timeline import Timeline
from mailsim.robot import Pose
from mailsim.sim import World

__all__ = ["ConfidencePlot", "MeasureMark", "Summary", "measure_marks", "render_png"]

PANEL_WIDTH = 400
MIN_HEIGHT = 600
MARK_RADIUS = 0.05
"""metres: a measurement's disc on the map"""
MARGIN = 0.45
"""metres of floor shown around the loop: room for the discs outside the patches"""
OUTSIDE = 0.08
"""metres from a patch's outer edge to its measurements' discs"""
MARK_SPACING = 0.13
"""metres along the loop between the discs of repeated visits to one office"""


@frozen
class MeasureMark:
    """Where a measurement is drawn on the map, in image pixels, and how."""

    event: Event
    centre: XY
    radius: float
    colour: tuple[int, int, int]
    """the palette colour of the colour measured"""
    correct: bool


def measured_colour(world: World, event: Event) -> tuple[int, int, int]:
    """The palette colour of the colour a ``measured`` event classified (grey if not in the palette)."""
    r, g, b = world.spec.palette.get(str(event.data["colour"]), (128, 128, 128))
    return int(r), int(g), int(b)


def measure_marks(result: EpisodeResult, world: World, view: MapView) -> list[MeasureMark]:
    """A disc per ``measured`` event, just outside the office the camera was over (opposite the doors).

    A measurement off any patch is placed beside the loop where the camera was.
    """
    spec = world.spec
    timeline = Timeline(result, len(spec.offices))
    places: list[tuple[Event, int, float]] = []
    for event in result.measurements:
        office = event.data.get("true_office")
        if office is None:
            x, y, th = timeline.pose(event.t)
            ahead = result.config.camera.ahead
            s, _, _ = spec.loop.project(x + ahead * math.cos(th), y + ahead * math.sin(th))
            places.append((event, -1, s))
        else:
            places.append((event, int(office), spec.offices[office].s))
    visits = Counter(office for _, office, _ in places)
    seen: Counter[int] = Counter()
    marks = []
    for event, office, s in places:
        k, n = seen[office], visits[office]
        seen[office] += 1
        at = s if office == -1 else s + (k - (n - 1) / 2) * MARK_SPACING
        x, y, _ = spec.loop.at(at)
        nx, ny = spec.loop.normal(at)
        out = -spec.inward * (spec.offices[office].width / 2 + OUTSIDE if office != -1 else OUTSIDE)
        centre = view.to_image(x + out * nx, y + out * ny)
        marks.append(
            MeasureMark(
                event, centre, view.meters(MARK_RADIUS), measured_colour(world, event), bool(event.data["correct"])
            )
        )
    return marks


PLOT_TOP = 162
PLOT_HEIGHT = 160


class ConfidencePlot:
    """Confidence (0-1) against simulated time (0 to ``duration``) in image box ``(left, top, right, bottom)``."""

    def __init__(self, box: tuple[float, float, float, float], duration: float) -> None:
        self.box = box
        self.duration = max(duration, 1e-9)

    def point(self, t: float, p: float) -> XY:
        """Image point of confidence ``p`` at time ``t``."""
        left, top, right, bottom = self.box
        return left + (right - left) * t / self.duration, bottom - (bottom - top) * p

    def ticks(self) -> list[float]:
        """Time ticks: a round step giving at most six of them.

        >>> ConfidencePlot((0, 0, 100, 100), 230.9).ticks()
        [0.0, 50.0, 100.0, 150.0, 200.0]
        """
        for step in (1, 2, 5, 10, 20, 25, 50, 100, 200, 250, 500, 1000, 2000, 5000):
            if self.duration / step <= 5:
                break
        return [k * float(step) for k in range(int(self.duration // step) + 1)]

    def draw(self, draw: ImageDraw.ImageDraw, result: EpisodeResult, world: World) -> None:
        """Axes, the delivery threshold (dashed), deliveries (vertical lines) and the belief as step lines.

        The peak belief is black and the belief in the office truly under the camera green (drawn
        inside the black where they agree), so a confident but wrong belief shows as the two apart;
        both start at the uniform belief's 1/n, and each measurement is a disc in the colour
        measured. The threshold is the controller's ``delivery_confidence``, drawn only when it said one.
        """
        left, top, right, bottom = self.box
        small = font(11)
        draw.rectangle(self.box, fill=(255, 255, 255), outline=TRACK)
        for p in (0.0, 0.5, 1.0):
            y = self.point(0, p)[1]
            draw.line([(left, y), (right, y)], fill=TRACK)
            draw.text((left - 5, y), f"{p:g}", fill=MUTED, font=small, anchor="rm")
        for t in self.ticks():
            x = self.point(t, 0)[0]
            draw.line([(x, bottom), (x, bottom + 3)], fill=MUTED)
            draw.text((x, bottom + 5), f"{t:g}", fill=MUTED, font=small, anchor="mt")
        draw.text((right, bottom + 5), "s", fill=MUTED, font=small, anchor="lt")
        threshold = result.delivery_confidence  # what the controller said, or nothing
        second = "vertical lines: deliveries"
        if threshold is not None:
            second += f"; dashed: delivers at p >= {threshold:g}"
            dashed(draw, left, right, self.point(0, threshold)[1], INK)
        draw.text((left, bottom + 18), "black: peak belief; green: belief in the true office", fill=MUTED, font=small)
        draw.text((left, bottom + 31), second, fill=MUTED, font=small)
        for d in result.deliveries:
            x = self.point(d.t, 0)[0]
            draw.line([(x, top), (x, bottom)], fill=GOOD if d.correct else BAD, width=1)
        measured = result.measurements
        if not measured:  # a controller that reports no belief (a ROS node, one of a user's own): no lines to draw
            middle = ((left + right) / 2, (top + bottom) / 2)
            draw.text(middle, "the controller reported no belief", fill=MUTED, font=font(13), anchor="mm")
            return
        n = len(world.spec.offices)
        peak = [float(e.data["confidence"]) for e in measured]
        draw.line(self.steps(peak, measured, n), fill=INK, width=4)
        # On top and thinner: where the peak is the true office the line is green edged in black.
        draw.line(self.steps([true_belief(e) for e in measured], measured, n), fill=GOOD, width=2)
        for e in measured:
            point = self.point(e.t, float(e.data["confidence"]))
            disc(draw, point, 5, measured_colour(world, e), bool(e.data["correct"]))

    def steps(self, values: Sequence[float], events: Sequence[Event], n: int) -> list[XY]:
        """A step line from the uniform belief 1/``n`` through ``values`` at the ``events``' times."""
        right = self.box[2]
        steps = [self.point(0.0, 1.0 / n)]
        for e, p in zip(events, values, strict=True):
            steps += [(self.point(e.t, 0)[0], steps[-1][1]), self.point(e.t, p)]
        steps.append((right, steps[-1][1]))
        return steps


def fitted(draw: ImageDraw.ImageDraw, line: str, face: Font, room: float) -> str:
    """``line`` as drawn in ``face`` within ``room`` pixels: whole, or with its middle cut to an ellipsis (a long
    controller name keeps its start, which says what kind it is, and its end, the file or class)."""
    if draw.textlength(line, font=face) <= room:
        return line
    head, tail = line[: len(line) // 2], line[len(line) // 2 :]
    while head and tail and draw.textlength(f"{head}…{tail}", font=face) > room:
        head, tail = head[:-1], tail[1:]
    return f"{head}…{tail}"


def true_belief(event: Event) -> float:
    """The belief in the office truly under the camera after a measurement (0 between offices)."""
    true = event.data["true_office"]
    return 0.0 if true is None else float(event.data["belief"][true])


class Summary:
    """The layout of the summary picture of ``result``; :meth:`image` draws it."""

    def __init__(self, result: EpisodeResult, world: World, *, map_size: int = 600) -> None:
        self.result, self.world = result, world
        self.timeline = Timeline(result, len(world.spec.offices))
        self.view = MapView.fit(world, map_size, margin=MARGIN)
        w, h = self.view.size
        self.size = (w + PANEL_WIDTH, max(h, MIN_HEIGHT))
        self.panel_box = (w, 0, self.size[0], self.size[1])
        self.plot = ConfidencePlot((w + 40, PLOT_TOP, self.size[0] - 16, PLOT_TOP + PLOT_HEIGHT), result.sim_time_s)
        self.marks = measure_marks(result, world, self.view)

    def image(self) -> Image.Image:
        """The picture :func:`render_png` writes."""
        result, view, timeline = self.result, self.view, self.timeline
        image = Image.new("RGB", self.size, (255, 255, 255))
        scene = view.base().copy()  # the map's marks on the map alone: nothing past its edge covers the panel
        draw = ImageDraw.Draw(scene)
        path = [(float(c), float(r)) for c, r in view.points(result.trajectory[:, :2])]
        draw.line(path, fill=TRAIL, width=3, joint="curve")
        view.draw_arrow(draw, *Pose(*map(float, result.trajectory[0])))
        end = timeline.pose(timeline.duration)
        end_mark(draw, view, end, result.outcome, result.success)  # under the robot, which stays visible
        draw.polygon(view.polygon(robot_outline(end)), fill=BODY, outline=BODY_EDGE)
        draw.polygon(view.polygon(heading_mark(end)), fill=HEADING)
        for mark in self.marks:
            disc(draw, mark.centre, mark.radius, mark.colour, mark.correct)
        map_badges(draw, view, timeline.targets(timeline.duration))
        for d in result.deliveries:
            if not d.correct and d.office is None:
                x, y, _ = timeline.pose(d.t)
                cross(draw, view.to_image(x, y), 6, BAD, width=3)
        image.paste(scene, (0, 0))
        self._panel(ImageDraw.Draw(image))
        return image

    def _panel(self, draw: ImageDraw.ImageDraw) -> None:
        result, world = self.result, self.world
        left, top, _, bottom = self.panel_box
        draw.rectangle(self.panel_box, fill=PANEL)
        draw.line([(left, top), (left, bottom)], fill=TRACK)
        x = left + 14
        small, text = font(12), font(13)
        seed = "" if result.seed is None else f", seed {result.seed}"
        targets = " ".join(map(str, result.targets))
        draw.text((x, top + 12), f"{result.map_name}{seed}: deliver {targets}", fill=MUTED, font=small)
        draw.text((x, top + 32), result.outcome.replace("_", " "), fill=GOOD if result.success else BAD, font=font(26))
        measured = result.measurements
        right_colours = result.measurements_correct
        room = self.panel_box[2] - x - 10
        lines = [
            f"{result.sim_time_s:.1f} s simulated, {result.steps} steps",
            fitted(draw, f"controller {result.controller}", text, room),
            f"colours measured: {len(measured)}, {right_colours} right, {len(measured) - right_colours} wrong",
            f"deliveries: {result.correct} right, {result.wrong} wrong, {result.missed} missed",
        ]
        for k, line in enumerate(lines):
            draw.text((x, top + 70 + 18 * k), line, fill=INK, font=text)
        draw.text((x, PLOT_TOP - 22), "belief after each measurement: peak and true office", fill=INK, font=text)
        self.plot.draw(draw, result, world)
        y = PLOT_TOP + PLOT_HEIGHT + 48
        draw.text((x, y), "deliveries", fill=INK, font=text)
        y += 22
        for d in result.deliveries[:6]:
            (tick if d.correct else cross)(draw, (x + 6, y + 7), 6, GOOD if d.correct else BAD)
            where = "off any office" if d.office is None else f"at office {d.office}"
            said = f"believed {d.believed}, p {d.confidence:.3f}" if d.confidence is not None else f"turned {d.turn}"
            line = f"{d.t:.1f} s  mail for {d.target} {where} ({said})"
            draw.text((x + 20, y + 7), line, fill=INK, font=small, anchor="lm")
            y += 19
        if not result.deliveries:
            draw.text((x, y), "none", fill=MUTED, font=small)
        _legend(draw, x, bottom - 52, world)


def _legend(draw: ImageDraw.ImageDraw, x: float, y: float, world: World) -> None:
    small = font(12)
    sample = measured_colour(world, Event(0.0, EventKind.MEASURED, {"colour": next(iter(world.spec.palette))}))
    draw.line([(x, y), (x + 22, y)], fill=TRAIL, width=3)
    draw.text((x + 28, y), "path driven", fill=MUTED, font=small, anchor="lm")
    disc(draw, (x + 118, y), 6, sample, True)
    draw.text((x + 128, y), "colour measured", fill=MUTED, font=small, anchor="lm")
    disc(draw, (x + 250, y), 6, sample, False)
    draw.text((x + 263, y), "wrong colour", fill=MUTED, font=small, anchor="lm")
    y += 24
    for k, (kind, name) in enumerate((("target", "target"), ("delivered", "delivered"), ("wrong", "wrong office"))):
        cx = x + 8 + 110 * k
        badge(draw, (cx, y), 8, "", kind, small)
        draw.text((cx + 13, y), name, fill=MUTED, font=small, anchor="lm")


def render_png(result: EpisodeResult, world: World, path: str | Path) -> None:
    """Write the summary picture of ``result`` to ``path`` (``.png``)."""
    path = Path(path)
    check_output(path, (".png",))
    image = Summary(result, world).image()
    save_atomic(path, lambda tmp: image.save(tmp, format="PNG"))
