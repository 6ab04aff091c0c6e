"""A finished episode read back at any simulated time: pose, belief, controller state, events so far.

Pictures of an episode ask these questions; the answers come from the :class:`EpisodeResult` alone.
The belief is the one reported by the latest ``measured`` event (uniform before the first), the state
the latest ``state`` event's, both as of (and including) time ``t``.
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from mailsim.episode import EpisodeResult, Event
from mailsim.errors import OutputError, UsageError
from mailsim.frozen import frozen
from mailsim.robot import Pose

__all__ = ["TargetStatus", "Timeline", "frame_times"]


def frame_times(duration: float, fps: float, speedup: float) -> list[float]:
    """Simulated times of a replay's frames: every ``speedup / fps`` seconds, then the end.

    Frame k shows time ``k * speedup / fps``; a last frame at ``duration`` is added when the step does
    not land on it, so there are ``ceil(duration * fps / speedup) + 1`` frames.

    >>> frame_times(5.0, fps=1, speedup=2)
    [0.0, 2.0, 4.0, 5.0]
    >>> frame_times(4.0, fps=1, speedup=2)
    [0.0, 2.0, 4.0]
    >>> frame_times(0.0, fps=10, speedup=20)
    [0.0]
    """
    if not (fps > 0 and math.isfinite(fps)):
        raise UsageError(f"fps: expected a number > 0; got {fps!r}")
    if not (speedup > 0 and math.isfinite(speedup)):
        raise UsageError(f"speedup: expected a number > 0; got {speedup!r}")
    step = speedup / fps
    n = math.ceil(duration / step - 1e-9)
    return [min(k * step, duration) for k in range(n + 1)]


@frozen
class TargetStatus:
    """Where one target stands at some time."""

    target: int
    delivered: bool
    """delivered at its own office by then"""
    wrong_at: tuple[int | None, ...]
    """true offices of wrong deliveries made for it by then (None: not on any office)"""

    @property
    def kind(self) -> str:
        """``delivered`` or ``target`` (still pending), as :func:`~mailsim.render.marks.badge` draws it."""
        return "delivered" if self.delivered else "target"


class Timeline:
    """Questions about ``result`` at simulated time ``t``."""

    def __init__(self, result: EpisodeResult, n_offices: int) -> None:
        if len(result.trajectory) == 0:
            raise OutputError("rendering needs the robot's trajectory; run the episode with record_trajectory=True")
        self.result = result
        self.n_offices = n_offices
        self.duration = result.sim_time_s
        self._measured = result.measurements
        self._measured_t = [e.t for e in self._measured]
        self._states = [e for e in result.events if e.kind == "state"]
        self._states_t = [e.t for e in self._states]
        self._log = [
            e for e in result.events if e.kind in ("measured", "delivered", "turned", "line_lost", "log", "end")
        ]
        self._log_t = [e.t for e in self._log]
        self._turns = [e for e in result.events if e.kind == "turned"]
        self._turns_t = [e.t for e in self._turns]

    @property
    def turns(self) -> bool:
        """The robot turned around at least once in the episode."""
        return bool(self._turns)

    def direction(self, t: float) -> str:
        """The direction of travel at ``t`` (``forward`` until the first U-turn)."""
        k = bisect.bisect_right(self._turns_t, t + 1e-9)
        return str(self._turns[k - 1].data["direction"]) if k else "forward"

    def index(self, t: float) -> int:
        """Index into the trajectory of the pose at time ``t`` (clipped to the episode)."""
        k = round(t / self.result.dt)
        return min(max(k, 0), len(self.result.trajectory) - 1)

    def pose(self, t: float) -> Pose:
        """The robot's axle pose at time ``t``."""
        x, y, th = self.result.trajectory[self.index(t)]
        return Pose(float(x), float(y), float(th))

    def measured(self, t: float) -> Event | None:
        """The latest ``measured`` event at or before ``t``."""
        k = bisect.bisect_right(self._measured_t, t + 1e-9)
        return self._measured[k - 1] if k else None

    def belief(self, t: float) -> np.ndarray:
        """The belief over offices at ``t``: the latest measurement's posterior, uniform before any."""
        event = self.measured(t)
        if event is None:
            return np.full(self.n_offices, 1.0 / self.n_offices)
        return np.asarray(event.data["belief"], dtype=float)

    def state(self, t: float) -> str | None:
        """The controller's state at ``t``, or None before it reported one."""
        k = bisect.bisect_right(self._states_t, t + 1e-9)
        return str(self._states[k - 1].data["state"]) if k else None

    def log(self, t: float) -> list[Event]:
        """The ``measured``, ``delivered`` and ``turned`` events up to ``t``, oldest first."""
        return self._log[: bisect.bisect_right(self._log_t, t + 1e-9)]

    def targets(self, t: float) -> list[TargetStatus]:
        """Each target's status at ``t``, in the order the targets were given."""
        done = [d for d in self.result.deliveries if d.t <= t + 1e-9]
        return [
            TargetStatus(
                target,
                any(d.correct and d.target == target for d in done),
                tuple(d.office for d in done if d.target == target and not d.correct),
            )
            for target in self.result.targets
        ]
