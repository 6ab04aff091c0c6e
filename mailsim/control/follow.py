"""Line following: the seed's PID on the line's position in the image (``follow_the_line``)."""

from __future__ import annotations

from typing import Protocol

from mailsim.camera import IMAGE_WIDTH
from mailsim.config import ControllerConfig

__all__ = ["LineFollower", "PIDFollower"]


class LineFollower(Protocol):
    """Turns ``line_idx`` readings into an angular speed."""

    def reset(self) -> None:
        """Forget the past (integral and last error)."""

    def update(self, line_idx: int) -> float:
        """Take one reading and return the angular speed to steer with, rad/s."""
        ...


class PIDFollower:
    """The seed's PID: error ``320 - line_idx``; the derivative is the per-reading change of the error
    and the integral sums ``h * error`` over readings that saw the line.

    With no line (``line_idx == 0``) the error is 320, as in the seed, so a lost robot turns left.
    """

    def __init__(self, cfg: ControllerConfig) -> None:
        self.kp, self.ki, self.kd, self.h = cfg.kp, cfg.ki, cfg.kd, cfg.integral_weight
        self.reset()

    def reset(self) -> None:
        self.error = 0.0
        self.integral = 0.0

    def update(self, line_idx: int) -> float:
        last = self.error
        self.error = error = IMAGE_WIDTH / 2 - line_idx
        if line_idx != 0:
            self.integral += error * self.h
        return self.kp * error + self.ki * self.integral + self.kd * (error - last)
