"""Recognising a delivery from what a node makes the robot do: stand, turn in place, turn back.

A course node does not announce its deliveries; it turns towards the doors and back. The detector
follows the commanded motion step by step: while the robot stands (|v| <= ``stand_speed``) it adds up
the turn; once the turn has reached ``min_turn`` (either way) and come back to within ``back_within``
of where it started, that is one delivery, made at the moment of the largest turn.

>>> import math
>>> d = ManoeuvreDetector(stand_speed=0.01, min_turn=math.pi / 4, back_within=math.pi / 12)
>>> seen = [d.update(i * 0.1, 0.0, math.pi / 12 if i < 60 else -math.pi / 12, 0.1) for i in range(120)]
>>> [m for m in seen if m is not None]
[Manoeuvre(at=6.0, turn=1.5708, side='left')]
"""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["Manoeuvre", "ManoeuvreDetector"]


class Manoeuvre(NamedTuple):
    """A recognised delivery manoeuvre."""

    at: float
    """simulated time of the largest turn, s"""
    turn: float
    """the largest turn, rad (rounded to 1e-4), positive to the left"""
    side: str
    """``left`` or ``right``"""


class ManoeuvreDetector:
    """Turn in place by at least ``min_turn`` rad and back to within ``back_within`` rad, standing."""

    def __init__(self, *, stand_speed: float, min_turn: float, back_within: float) -> None:
        self.stand_speed, self.min_turn, self.back_within = stand_speed, min_turn, back_within
        self._start()

    def _start(self) -> None:
        self.turned = 0.0
        self.peak = 0.0
        self.peak_t = 0.0

    def update(self, t: float, v: float, w: float, dt: float) -> Manoeuvre | None:
        """The robot is commanded ``(v, w)`` for the step from ``t`` to ``t + dt``; a manoeuvre it ends."""
        if abs(v) > self.stand_speed:
            self._start()
            return None
        self.turned += w * dt
        if abs(self.turned) > abs(self.peak) + 1e-12:
            self.peak, self.peak_t = self.turned, t + dt
        if abs(self.peak) >= self.min_turn - 1e-9 and abs(self.turned) <= self.back_within + 1e-9:
            found = Manoeuvre(round(self.peak_t, 9), round(self.peak, 4), "left" if self.peak > 0 else "right")
            self._start()
            return found
        return None
