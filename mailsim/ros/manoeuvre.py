"""Recognising a delivery from what a node makes the robot do: stand, turn to one side, turn back, go on.

A course node does not announce its deliveries; it turns towards the doors and back, as a person
watching the robot would see it. The detector follows the commanded motion step by step. While the robot
stands (|v| <= ``stand_speed``) it adds up the turn. A delivery is a turn of at least ``min_turn`` to one
side (the peak), then a turn back of at least ``back_turn`` from the peak, ending within ``back_within``
of the heading the robot stood with: it may end tens of degrees off and re-find the line by steering.
The turn back has ended when the robot no longer turns back: it drives off, stands still, or turns the
other way. The delivery is made at the moment of the peak.

So a U-turn (half a turn, then driving off the other way: no turn back), spinning in place (never
back), a wiggle (below ``min_turn``) and a turn while driving (not standing) are none.

>>> import math
>>> d = ManoeuvreDetector(stand_speed=0.01, min_turn=math.pi / 4, back_turn=math.pi / 4, back_within=math.pi / 3)
>>> commands = [(0.0, math.pi / 12)] * 60 + [(0.0, -math.pi / 12)] * 60 + [(0.1, 0.0)]  # 90 deg in and back
>>> seen = [d.update(i * 0.1, v, w, 0.1) for i, (v, w) in enumerate(commands)]
>>> [m for m in seen if m is not None]
[Manoeuvre(at=6.0, turn=1.5708, end=0.0, side='left')]
"""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["Manoeuvre", "ManoeuvreDetector"]

TOL = 1e-9
"""Angles closer than this (rad) are the same angle: a turn of exactly ``min_turn`` counts."""


class Manoeuvre(NamedTuple):
    """A recognised delivery manoeuvre."""

    at: float
    """simulated time of the largest turn, s"""
    turn: float
    """the largest turn, rad (rounded to 1e-4), positive to the left"""
    end: float
    """where the turn back ended, rad from the heading the robot stood with (rounded to 1e-4)"""
    side: str
    """``left`` or ``right``"""


class ManoeuvreDetector:
    """Standing, turn at least ``min_turn`` rad to one side, then at least ``back_turn`` rad back, to within
    ``back_within`` rad of the heading the robot stood with (see the module's description)."""

    def __init__(self, *, stand_speed: float, min_turn: float, back_turn: float, back_within: float) -> None:
        self.stand_speed, self.min_turn, self.back_turn, self.back_within = (
            stand_speed,
            min_turn,
            back_turn,
            back_within,
        )
        self._start()

    def _start(self) -> None:
        self.turned = 0.0
        """the turn since the robot began to stand, rad, positive to the left"""
        self.peak = 0.0
        self.peak_t = 0.0

    def _turned_back(self) -> bool:
        """Whether the turn so far is a delivery's, if the turn back ends here."""
        peak, turned = self.peak, self.turned
        back = abs(peak - turned) if (peak - turned) * peak > 0 else 0.0
        return (
            abs(peak) >= self.min_turn - TOL and back >= self.back_turn - TOL and abs(turned) <= self.back_within + TOL
        )

    def update(self, t: float, v: float, w: float, dt: float) -> Manoeuvre | None:
        """The robot is commanded ``(v, w)`` for the step from ``t`` to ``t + dt``; a manoeuvre it ends."""
        standing = abs(v) <= self.stand_speed
        found = None
        if self.peak and (not standing or w * self.peak >= 0) and self._turned_back():  # no longer turning back
            peak = self.peak  # (+ 0.0: an end of -0.0 reads 0.0)
            found = Manoeuvre(
                round(self.peak_t, 9), round(peak, 4), round(self.turned, 4) + 0.0, "left" if peak > 0 else "right"
            )
            self._start()
        if not standing:
            self._start()
            return found
        self.turned += w * dt
        if abs(self.turned) > abs(self.peak) + 1e-12:
            self.peak, self.peak_t = self.turned, t + dt
        return found
