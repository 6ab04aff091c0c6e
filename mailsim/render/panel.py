"""The replay's side panel: time and controller state, the belief as bars, the events so far.

:meth:`BeliefPanel.draw_static` paints what never changes (bar tracks, swatches, legend) into the base
picture once; :meth:`BeliefPanel.draw` paints one moment over it. :meth:`BeliefPanel.bars` returns the
bars' geometry, which is what is drawn and what tests measure.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from PIL import ImageDraw

from mailsim.episode import Event
from mailsim.frozen import frozen
from mailsim.render.mapimage import font
from mailsim.render.marks import (
    BAD,
    BODY,
    GOOD,
    INK,
    MUTED,
    PANEL,
    STATE_COLOURS,
    TRACK,
    WHITE,
    badge,
    cross,
    dashed,
    tick,
    triangle,
)
from mailsim.render.timeline import TargetStatus
from mailsim.sim import World

__all__ = ["Bar", "BeliefPanel"]

BARS_TOP = 150
"""offset of the bars' p = 1 line below the panel's top, pixels"""
BARS_HEIGHT = 170
"""pixels from p = 0 to p = 1"""
EVENT_ROW = 19
"""pixels per line of the event list"""
LEFT = 34
"""room left of the bars for the axis labels"""


@frozen
class Bar:
    """One office's bar, in image pixels: columns ``x0..x1``, rows ``top`` to ``bottom - 1``.

    Its height is ``p`` times :data:`BARS_HEIGHT`, rounded to whole pixels.
    """

    office: int
    p: float
    x0: float
    x1: float
    top: int
    bottom: int

    @property
    def height(self) -> int:
        """pixels filled"""
        return self.bottom - self.top

    @property
    def centre(self) -> float:
        return (self.x0 + self.x1) / 2


class BeliefPanel:
    """The panel in image box ``(left, top, right, bottom)`` for episodes on ``world``."""

    def __init__(
        self,
        world: World,
        box: tuple[int, int, int, int],
        *,
        title: str,
        threshold: float | None,
        speedup: float | None = None,
        time_decimals: int = 1,
    ) -> None:
        self.world = world
        self.box = box
        self.title = title
        self.threshold = threshold
        self.speedup = speedup
        self.time_decimals = time_decimals
        left, top, right, _ = box
        self.n = len(world.spec.offices)
        self.slot = (right - left - LEFT - 12) / self.n
        self.x_bars = left + LEFT
        self.bar_bottom = top + BARS_TOP + BARS_HEIGHT
        self.bar_width = max(4.0, 0.7 * self.slot)
        self.id_y = self.bar_bottom + 14
        self.swatch_y = self.bar_bottom + 30
        self.robot_y = self.bar_bottom + 46
        self.legend_y = self.bar_bottom + 66
        self.events_y = self.legend_y + 30

    def bars(self, belief: Sequence[float] | np.ndarray) -> list[Bar]:
        """The bar of each office for ``belief`` (one probability per office, map order)."""
        out = []
        for k, p in enumerate(belief):
            c = self.x_bars + (k + 0.5) * self.slot
            p = float(min(max(p, 0.0), 1.0))
            out.append(
                Bar(
                    k,
                    p,
                    c - self.bar_width / 2,
                    c + self.bar_width / 2,
                    self.bar_bottom - round(p * BARS_HEIGHT),
                    self.bar_bottom,
                )
            )
        return out

    def slot_centre(self, office: int) -> float:
        return self.x_bars + (office + 0.5) * self.slot

    def draw_static(self, draw: ImageDraw.ImageDraw) -> None:
        """Background, bar tracks, axis, delivery threshold, office ids and colours, legend."""
        left, top, _, bottom = self.box
        draw.rectangle(self.box, fill=PANEL)
        draw.line([(left, top), (left, bottom)], fill=TRACK, width=1)
        small, label = font(12), font(13)
        draw.text((left + 14, top + 12), self.title, fill=MUTED, font=small)
        draw.text((left + 14, top + BARS_TOP - 26), "belief over offices", fill=INK, font=label)
        for bar in self.bars(np.ones(self.n)):
            draw.rectangle((bar.x0, bar.top, bar.x1, bar.bottom - 1), fill=TRACK)
        for p in (0.0, 0.5, 1.0):
            y = self.bar_bottom - p * BARS_HEIGHT
            draw.text((self.x_bars - 6, y), f"{p:g}", fill=MUTED, font=small, anchor="rm")
        if self.threshold is not None:
            y = self.bar_bottom - self.threshold * BARS_HEIGHT
            x_end = self.x_bars + self.n * self.slot
            dashed(draw, self.x_bars, x_end, y, INK)
            draw.text(
                (x_end, top + BARS_TOP - 19), f"deliver at p >= {self.threshold:g}", fill=MUTED, font=small, anchor="rm"
            )
        spec = self.world.spec
        for office in spec.offices:
            c = self.slot_centre(office.id)
            draw.text((c, self.id_y), str(office.id), fill=INK, font=label, anchor="mm")
            half = self.bar_width / 2
            draw.rectangle(
                (c - half, self.swatch_y - 4, c + half, self.swatch_y + 4),
                fill=spec.palette[office.colour],
                outline=MUTED,
            )
        x, y = left + 14, self.legend_y
        triangle(draw, (x + 5, y), 5, BODY)
        draw.text((x + 14, y), "robot here", fill=MUTED, font=small, anchor="lm")
        x += 88
        badge(draw, (x + 8, y), 8, "", "target", small)
        draw.text((x + 20, y), "target", fill=MUTED, font=small, anchor="lm")
        x += 66
        badge(draw, (x + 8, y), 8, "", "delivered", small)
        draw.text((x + 20, y), "delivered", fill=MUTED, font=small, anchor="lm")
        x += 80
        badge(draw, (x + 8, y), 8, "", "wrong", small)
        draw.text((x + 20, y), "wrong", fill=MUTED, font=small, anchor="lm")
        draw.text((left + 14, self.events_y), "events", fill=INK, font=label)

    def draw(
        self,
        draw: ImageDraw.ImageDraw,
        *,
        t: float,
        state: str | None,
        outcome: bool | None = None,
        belief: np.ndarray,
        direction: str | None = None,
        robot_office: int | None,
        targets: Sequence[TargetStatus],
        log: Sequence[Event],
    ) -> None:
        """One moment: time, state, bars, target badges, the robot's office and the latest events.

        At the end ``state`` names the outcome, and ``outcome`` (success or not) colours it."""
        left, top, right, bottom = self.box
        draw.text((left + 14, top + 32), f"t = {t:6.{self.time_decimals}f} s", fill=INK, font=font(26))
        if self.speedup is not None:
            draw.text((right - 14, top + 44), f"{self.speedup:g}x speed", fill=MUTED, font=font(12), anchor="rm")
        name = state or "-"
        chip = font(15)
        w = draw.textlength(name, font=chip) + 20
        colour = STATE_COLOURS.get(name, MUTED) if outcome is None else GOOD if outcome else BAD
        draw.rounded_rectangle((left + 14, top + 76, left + 14 + w, top + 100), radius=8, fill=colour)
        draw.text((left + 24, top + 88), name, fill=WHITE, font=chip, anchor="lm")
        if direction is not None:  # shown for episodes that turn around: which way along the map's order
            arrow = "travelling forward (office ids rising) >>" if direction == "forward" else "<< travelling back"
            draw.text((left + 24 + w, top + 88), arrow, fill=INK, font=chip, anchor="lm")
        small = font(11)
        best = int(np.argmax(belief))
        for bar in self.bars(belief):
            if bar.height > 0:
                draw.rectangle((bar.x0, bar.top, bar.x1, bar.bottom - 1), fill=self._fill(bar.office))
            if bar.p >= 0.05 or bar.office == best:
                text = f"{bar.p:.2f}".removeprefix("0")
                draw.text((bar.centre, bar.top - 2), text, fill=INK, font=small, anchor="mb")
        label = font(13)
        for status in targets:
            badge(draw, (self.slot_centre(status.target), self.id_y), 9, str(status.target), status.kind, label)
            for office in status.wrong_at:
                if office is not None:
                    badge(draw, (self.slot_centre(office), self.id_y), 9, str(office), "wrong", label)
        if robot_office is not None:
            triangle(draw, (self.slot_centre(robot_office), self.robot_y), 6, BODY)
        rows = max(1, int((bottom - self.events_y - 24) // EVENT_ROW))
        y = self.events_y + 22
        for event in log[-rows:]:
            self._event_row(draw, left + 14, y, event)
            y += EVENT_ROW

    def _fill(self, office: int) -> tuple[int, int, int]:
        spec = self.world.spec
        return spec.palette[spec.offices[office].colour]

    def _event_row(self, draw: ImageDraw.ImageDraw, x: float, y: float, event: Event) -> None:
        """``t  [swatch] colour -> office k (p)`` for a measurement, ``t  [tick] delivered ...`` for a delivery."""
        text = font(12)
        mid = y + EVENT_ROW / 2 - 2
        draw.text((x + 44, mid), f"{event.t:.1f} s", fill=MUTED, font=text, anchor="rm")
        d = event.data
        x += 54
        if event.kind == "measured":
            r, g, b = (round(c) for c in d["rgb"])
            draw.rectangle((x, mid - 6, x + 14, mid + 6), fill=(r, g, b), outline=MUTED)
            line = f"{d['colour']}: most likely {d['office']} (p {d['confidence']:.3f})"
            draw.text((x + 22, mid), line, fill=INK, font=text, anchor="lm")
            if not d["correct"]:
                x_end = x + 22 + draw.textlength(line, font=text) + 10
                cross(draw, (x_end + 5, mid), 5, BAD)
                draw.text((x_end + 15, mid), f"was {d['true_colour'] or 'floor'}", fill=BAD, font=text, anchor="lm")
        elif event.kind == "delivered":
            ok = bool(d["correct"])
            (tick if ok else cross)(draw, (x + 7, mid), 6, GOOD if ok else BAD)
            where = "off any office" if d["office"] is None else f"at office {d['office']}"
            line = f"delivered mail for {d['target']} {where}" + ("" if ok else " (wrong)")
            draw.text((x + 22, mid), line, fill=GOOD if ok else BAD, font=text, anchor="lm")
        elif event.kind == "line_lost":
            line = f"line lost: last seen at {d['since']:.1f} s"
            draw.text((x + 22, mid), line, fill=BAD, font=text, anchor="lm")
        elif event.kind == "end":
            ok = d["outcome"] == "success"
            draw.text(
                (x + 22, mid),
                f"ended: {d['outcome'].replace('_', ' ')}",
                fill=GOOD if ok else BAD,
                font=text,
                anchor="lm",
            )
        elif event.kind == "turned":
            draw.text(
                (x + 22, mid), f"turned around: now travelling {d['direction']}", fill=INK, font=text, anchor="lm"
            )
        elif event.kind == "log":  # a ROS node's line, without rospy's stamp (the row has the time)
            said = str(d["text"]).split("\n", 1)[0].split("]: ", 1)[-1]
            line = f"{d['node']}: {said}"
            draw.text((x, mid), line if len(line) <= 48 else line[:47] + "…", fill=INK, font=text, anchor="lm")
