"""The seed report's controller, as a non-blocking state machine on simulated time.

The seed's ROS node blocked inside its callbacks (``rospy.sleep``); here every wait is a state that
ends when enough simulated time has passed, so one :meth:`SeedController.act` call is one control step.
The sequence at an office is the seed's, timed by the ``controller.*`` config keys::

    following --(any channel <= 210 and 13 s since the last office)--> crossing: drive on 3 s
      --> measuring: stand still 3 s, measure, predict + update the belief, ask the planner
      --> delivering (if the planner says so): turn inwards pi/12 rad/s for 6 s, pause, turn back,
          and ask the planner again (drive on or turn around)
      --> turning (if the planner says so): rotate pi in place at controller.uturn_rate; the office
          just measured is not detected again as it is left: no detection for controller.roll_time
      --> following again; the PID stays off until 9 s after the detection (+ the delivery time)

A planner's question is the last thing an ``act`` call does before it changes state for the answer: if
the planner raises, the same ``act(reading, t)`` called again asks it again, without measuring twice.
That is how a planner whose answers come from outside (a Gymnasium agent) pauses the controller.

The direction of travel flips with every U-turn; the localizer predicts with the move of the direction
driven (forward: 0.95 next; back: the report's back model), and deliveries turn towards the doors of
that direction.

Its three parts can be replaced on their own, by subclassing and overriding :meth:`make_follower`,
:meth:`make_localizer` or :meth:`make_planner`, or by passing factories to the constructor.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from enum import Enum

import numpy as np

from mailsim.control.base import ControllerContext
from mailsim.control.follow import LineFollower, PIDFollower
from mailsim.control.perception import is_office, nearest_colour
from mailsim.control.registry import load_planner
from mailsim.errors import ContractError
from mailsim.localize import BayesLocalizer, Localizer, Move, most_likely
from mailsim.messages import Action, CameraReading, Decision, DecisionKind, Delivery, Direction
from mailsim.plan import Planner, Situation

__all__ = ["Phase", "SeedController", "reads_planner"]

_EPS = 1e-9  # durations are compared with this slack: 300 steps of 0.02 s are 6 s, not 5.999...


class Phase(Enum):
    """The state machine's phases. Several share the state name the recorder sees (:attr:`state`)."""

    FOLLOWING = "following"
    CROSSING = "crossing"
    """driving straight through an office or just past one, no steering"""
    ROLLING = "rolling"
    """driving on into a detected office before stopping"""
    MEASURING = "measuring"
    DECIDING = "deciding"
    """measured: waiting for the planner's answer, within the same step unless the planner raises"""
    TURNING_IN = "turning_in"
    PAUSING = "pausing"
    TURNING_BACK = "turning_back"
    UTURNING = "uturning"
    DONE = "done"

    @property
    def state(self) -> str:
        """The name recorded in ``state`` events: following, crossing, measuring, delivering or done."""
        return _STATE_NAMES[self]


FOLLOWING, CROSSING, ROLLING, MEASURING, DECIDING, TURNING_IN, PAUSING, TURNING_BACK, UTURNING, DONE = Phase
_STATE_NAMES = {
    FOLLOWING: "following",
    CROSSING: "crossing",
    ROLLING: "crossing",
    MEASURING: "measuring",
    DECIDING: "measuring",
    TURNING_IN: "delivering",
    PAUSING: "delivering",
    TURNING_BACK: "delivering",
    UTURNING: "turning",
    DONE: "done",
}
_MOVES: dict[Direction, Move] = {Direction.FORWARD: "forward", Direction.BACK: "back"}


class SeedController:
    """Line following, office detection, colour measurement, Bayes localization and delivery."""

    reusable = True
    """:meth:`reset` rebuilds every part, so one instance can run any number of episodes."""

    def __init__(
        self,
        follower: Callable[[ControllerContext], LineFollower] | None = None,
        localizer: Callable[[ControllerContext], Localizer] | None = None,
        planner: Callable[[ControllerContext], Planner] | None = None,
    ) -> None:
        self._factories = (follower, localizer, planner)

    # --- replaceable parts ---

    def make_follower(self, ctx: ControllerContext) -> LineFollower:
        """The line follower: the seed's PID by default."""
        return PIDFollower(ctx.config.controller)

    def make_localizer(self, ctx: ControllerContext) -> Localizer:
        """The localizer: the seed's discrete Bayes filter by default."""
        return BayesLocalizer(ctx.config.localizer, ctx.office_colours, len(ctx.colour_names))

    def make_planner(self, ctx: ControllerContext) -> Planner:
        """The planner ``controller.planner`` names: the seed's loop rule at ``controller.confidence``
        by default (see :mod:`mailsim.plan`)."""
        return load_planner(ctx.config.controller.planner)(ctx)

    @property
    def delivery_confidence(self) -> float | None:
        """The belief at which the planner delivers: its ``confidence``, if it has one (all the shipped
        planners do); pictures of the episode draw it."""
        told = getattr(getattr(self, "planner", None), "confidence", None)
        return float(told) if isinstance(told, int | float) and not isinstance(told, bool) else None

    # --- the Controller protocol ---

    def reset(self, ctx: ControllerContext) -> None:
        follower, localizer, planner = self._factories
        self.ctx = ctx
        self.cfg = ctx.config.controller
        self.follower = follower(ctx) if follower else self.make_follower(ctx)
        self.localizer = localizer(ctx) if localizer else self.make_localizer(ctx)
        self.planner = planner(ctx) if planner else self.make_planner(ctx)
        self.follower.reset()
        self.localizer.reset()
        self.pending = set(ctx.targets)
        self.direction = Direction.FORWARD
        self.last_detection = -math.inf  # the seed's coolDown: detection is possible at once
        self.w = 0.0
        self.uturn_time = math.pi / self.cfg.uturn_rate
        self._belief: np.ndarray | None = None
        self._colour = 0
        self._state_name = ""
        self._enter(FOLLOWING, 0.0)

    def act(self, reading: CameraReading, t: float) -> Action:
        cfg = self.cfg
        phase = self.phase
        if phase is FOLLOWING or phase is CROSSING:
            return self._follow(reading, t)
        elapsed = t - self.phase_start + _EPS
        if phase is ROLLING:
            if elapsed < cfg.roll_time:
                return Action(cfg.speed, 0.0)
            self._enter(MEASURING, t)
            phase, elapsed = MEASURING, _EPS
        if phase is MEASURING:
            if elapsed < cfg.measure_time:
                return Action(0.0, 0.0)
            return self._measure(reading, t)
        if phase is DECIDING:
            return self._decide(reading, t)
        turn = self.ctx.inward_for(self.direction) * cfg.turn_rate
        if phase is TURNING_IN:
            if elapsed < cfg.turn_time:
                return Action(0.0, turn)
            self._enter(PAUSING, t)
            phase, elapsed = PAUSING, _EPS
        if phase is PAUSING:
            if elapsed < cfg.deliver_pause:
                return Action(0.0, 0.0)
            self._enter(TURNING_BACK, t)
            phase, elapsed = TURNING_BACK, _EPS
        if phase is TURNING_BACK:
            if elapsed < cfg.turn_time:
                return Action(0.0, -turn)
            if not self.pending:
                self._enter(DONE, t)
                return Action(0.0, 0.0, done=True)
            return self._decide(reading, t)
        if phase is UTURNING:
            if elapsed < self.uturn_time:
                return Action(0.0, self.ctx.inward_for(self.direction) * cfg.uturn_rate)
            return self._turned(reading, t)
        return Action(0.0, 0.0, done=True)

    # --- states ---

    def _enter(self, phase: Phase, t: float) -> None:
        self.phase, self.phase_start = phase, t
        name = _STATE_NAMES[phase]
        if name != self._state_name:
            self._state_name = name
            self.ctx.recorder.state(t, name)

    def _follow(self, reading: CameraReading, t: float) -> Action:
        """The seed's follow_the_line: PID on the line, straight through offices."""
        cfg = self.cfg
        steer = self.follower.update(reading.line_idx)
        since = t - self.last_detection + _EPS
        if is_office(reading.rgb, cfg.office_threshold):
            self.w = 0.0
            if since >= cfg.detect_interval:
                self.last_detection = t
                self.ctx.recorder.detected(t)
                self._enter(ROLLING, t)
                return Action(cfg.speed, 0.0)
            phase = CROSSING
        elif since >= cfg.straight_time:
            self.w = steer
            phase = FOLLOWING
        else:  # just past an office: keep driving straight, as the seed's twist still says
            phase = CROSSING
        if phase != self.phase:
            self._enter(phase, t)
        return Action(cfg.speed, self.w)

    def _measure(self, reading: CameraReading, t: float) -> Action:
        """Classify the colour, update the belief and ask the planner whether to deliver here."""
        ctx = self.ctx
        colour = nearest_colour(reading.rgb, ctx.colour_codes)
        belief = self.localizer.step(_MOVES[self.direction], colour)
        ctx.recorder.measured(t, ctx.colour_names[colour], reading.rgb, belief)
        self._belief, self._colour = belief, colour
        self._enter(DECIDING, t)
        return self._decide(reading, t)

    def _decide(self, reading: CameraReading, t: float) -> Action:
        """Ask the planner what to do at this office, and start doing it."""
        ctx, cfg, belief = self.ctx, self.cfg, self._belief
        assert belief is not None  # a decision follows a measurement
        self._t = t
        decision = self._checked(self.planner.decide(Situation(belief, self.pending, self.direction, t, self._colour)))
        if decision.kind is DecisionKind.TURN_AROUND:
            self._enter(UTURNING, t)
            return Action(0.0, ctx.inward_for(self.direction) * cfg.uturn_rate)
        if decision.target is None:
            self._enter(CROSSING, t)
            return self._follow(reading, t)
        target = decision.target
        self.pending.discard(target)
        # The seed adds the manoeuvre to its cool-down, so the 9 s and 13 s windows start after it.
        self.last_detection += 2 * cfg.turn_time + cfg.deliver_pause
        self._enter(TURNING_IN, t)
        office, confidence = most_likely(belief)
        return Action(0.0, ctx.inward_for(self.direction) * cfg.turn_rate, Delivery(target, office, confidence))

    def _checked(self, decision: object) -> Decision:
        """The planner's answer, if it is one this controller can carry out."""
        planner = type(self.planner).__name__
        if not isinstance(decision, Decision) or (decision.kind is DecisionKind.DELIVER) != (
            decision.target is not None
        ):
            raise ContractError(
                f"planner {planner}: decide(situation at t={self._t:.2f}) returned {decision!r}; expected a Decision: "
                "Decision.deliver(target), Decision.drive_on() or Decision.turn_around() from mailsim.messages"
            )
        if decision.target is not None and decision.target not in self.pending:  # it would deliver again and again
            pending = ", ".join(map(str, sorted(self.pending)))
            raise ContractError(
                f"planner {planner}: decide(situation at t={self._t:.2f}) returned {decision!r}; expected a "
                f"delivery for a pending target (situation.pending: {pending})"
            )
        return decision

    def _turned(self, reading: CameraReading, t: float) -> Action:
        """The U-turn is over: travel the other way, leaving the office just measured uncounted."""
        self.direction = self.direction.reverse
        self.ctx.recorder.turned(t, self.direction)
        self.follower.reset()  # the line's offsets seen so far were in the other direction
        self.w = 0.0
        # Detection waits roll_time (the 13 s interval less that), so this office is not seen again.
        self.last_detection = t - self.cfg.detect_interval + self.cfg.roll_time
        self._enter(CROSSING, t)
        return self._follow(reading, t)


def reads_planner(controller: object) -> bool:
    """Whether ``controller`` takes its planner from ``controller.planner`` (``--planner``): the seed controller,
    and any subclass that keeps its :meth:`SeedController.make_planner`; or a controller of one's own that says
    so with ``reads_planner = True``."""
    if getattr(controller, "reads_planner", False) is True:
        return True
    return isinstance(controller, SeedController) and type(controller).make_planner is SeedController.make_planner
