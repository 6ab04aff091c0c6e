"""A different line follower in the seed controller: bang-bang steering instead of PID.

The follower is passed to the seed controller as a factory, so the rest (office detection, measuring,
localizing, delivering) stays the seed's:

    mailsim run --map maps/galbraith.yaml --deliver 7 9 0 --controller examples/bang_bang.py:make
"""

from __future__ import annotations

from mailsim import SeedController
from mailsim.camera import IMAGE_WIDTH


class BangBang:
    """Turn at a fixed rate towards the line whenever it is off centre by more than ``deadband`` pixels."""

    def __init__(self, rate: float = 0.4, deadband: float = 15.0) -> None:
        self.rate, self.deadband = rate, deadband

    def reset(self) -> None:
        pass

    def update(self, line_idx: int) -> float:
        if line_idx == 0:  # no line: keep going straight and hope
            return 0.0
        error = IMAGE_WIDTH / 2 - line_idx
        if abs(error) <= self.deadband:
            return 0.0
        return self.rate if error > 0 else -self.rate


def make() -> SeedController:
    """The factory ``--controller examples/bang_bang.py:make`` calls."""
    return SeedController(follower=lambda ctx: BangBang())
