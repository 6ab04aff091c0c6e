"""The TurtleBot3 Waffle Pi as a pymunk body driven like a unicycle.

The body is kinematic: each step it is given the velocity that carries it along the exact unicycle arc
for the commanded (v, w) over one step, so the discretisation adds no error however long the step.
Commands are clipped to the robot's speed (and optional acceleration) limits and may be perturbed by
actuation noise before they reach the wheels.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import partial
from typing import Any, Protocol

import pymunk

from mailsim.config import MotionConfig, RobotConfig
from mailsim.messages import Command, Pose

try:  # chipmunk's functions themselves, as pymunk's own properties and Space.step call them
    from pymunk._chipmunk_cffi import lib as _chipmunk
except ImportError:  # pragma: no cover - a pymunk laid out otherwise: its public API, a little slower
    _chipmunk = None

_pose = Pose._make
"""A Pose from its three fields, without the Python-level ``__new__``."""

__all__ = [
    "AXLE_TO_CENTRE",
    "FOOTPRINT",
    "Command",
    "Pose",
    "Robot",
    "RobotSpace",
    "Velocity",
    "chord_length",
    "unicycle_step",
]

FOOTPRINT = (0.281, 0.306)
"""Waffle Pi length and width, metres (ROBOTIS e-Manual: 281 x 306 x 141 mm)."""

AXLE_TO_CENTRE = -0.064
"""The footprint's centre lies this far ahead of the wheel axle, metres (turtlebot3 URDF: -0.064)."""


class Velocity(Protocol):
    """Anything with ``v`` and ``w``: a :class:`Command`, or a controller's action."""

    @property
    def v(self) -> float: ...

    @property
    def w(self) -> float: ...


def unicycle_step(pose: Pose, v: float, w: float, dt: float) -> Pose:
    """The exact pose after driving (v, w) for ``dt`` seconds from ``pose``.

    The displacement is the arc's chord, ``v dt sinc(w dt / 2)`` along the mean heading, which stays
    accurate as ``w`` goes to 0 (where ``v / w`` forms would cancel).

    >>> unicycle_step(Pose(0.0, 0.0, 0.0), 1.0, 0.0, 2.0)
    Pose(x=2.0, y=0.0, theta=0.0)
    """
    x, y, th = pose
    chord, mid = chord_length(v, w, dt), th + 0.5 * w * dt
    return Pose(x + chord * math.cos(mid), y + chord * math.sin(mid), th + w * dt)


def chord_length(v: float, w: float, dt: float) -> float:
    """Length of the chord of the arc driven at (v, w) for ``dt`` seconds: ``v dt sin(h) / h``, h = w dt / 2."""
    half = 0.5 * w * dt
    if abs(half) < 1e-4:  # sin(h)/h by its series: exact to double precision here
        return v * dt * (1.0 - half * half / 6.0)
    return v * dt * math.sin(half) / half


class RobotSpace:
    """A pymunk space for kinematic robots, stepped for one robot or for many together.

    pymunk's ``Space.step`` wraps chipmunk's step in Python-level bookkeeping: bodies just added to check,
    shapes just removed to let go of, objects added or removed from callbacks, post-step callbacks. Only
    adding and removing apply here (no callbacks are registered), so the first step after either is
    pymunk's own and the others call chipmunk's step directly: the same integration, to the bit, without
    two microseconds of Python around it. pymunk moves each kinematic body by its own velocity and
    kinematic bodies do not touch each other, so a robot ends up where it would alone.
    """

    def __init__(self) -> None:
        self.space = pymunk.Space()
        self.steps = 0
        """steps taken: a robot whose heading was read at another count reads it again before driving"""
        self._tidy = False  # pymunk has no bookkeeping to do around the next step
        self._direct = None if _chipmunk is None else partial(_chipmunk.cpSpaceStep, self.space._space)

    def add(self, *objs: Any) -> None:
        self.space.add(*objs)
        self._tidy = False

    def remove(self, *objs: Any) -> None:
        self.space.remove(*objs)
        self._tidy = False

    def step(self, dt: float) -> None:
        """Move every body in the space by its velocity for ``dt`` seconds."""
        if self._tidy and self._direct is not None:
            self._direct(dt)
        else:
            self.space.step(dt)
            self._tidy = True
        self.steps += 1


class Robot:
    """A pymunk kinematic body with the Waffle Pi's footprint, limits and actuation noise.

    The body lives in a space of its own, or in ``space`` shared with other robots that are stepped
    together (:class:`mailsim.sim.Lockstep`).
    """

    def __init__(self, limits: RobotConfig, motion: MotionConfig, space: RobotSpace | None = None) -> None:
        self.limits, self.motion = limits, motion
        self._speed_only = limits.max_accel is None and limits.max_turn_accel is None
        """no acceleration limit: a command within the speed limits is driven as it is"""
        self.shared = space is not None
        self.space = RobotSpace() if space is None else space
        self.body = body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        length, width = FOOTPRINT
        self._box = pymunk.Poly(
            body,
            [(AXLE_TO_CENTRE + dx * length / 2, dy * width / 2) for dx, dy in ((1, 1), (-1, 1), (-1, -1), (1, -1))],
        )
        self.space.add(body, self._box)
        # The body's state as chipmunk's getters and setters give and take it, called directly: pymunk's
        # properties wrap each in a Python-level call (and its Vec2d), and a step reads and sets four.
        self._position: Callable[[], Any]
        self._angle: Callable[[], float]
        self._set_velocity: Callable[[tuple[float, float]], None]
        self._set_angular_velocity: Callable[[float], None]
        if _chipmunk is not None:
            handle = body._body
            self._position = partial(_chipmunk.cpBodyGetPosition, handle)
            self._angle = partial(_chipmunk.cpBodyGetAngle, handle)
            self._set_velocity = partial(_chipmunk.cpBodySetVelocity, handle)
            self._set_angular_velocity = partial(_chipmunk.cpBodySetAngularVelocity, handle)
        else:  # pragma: no cover - see the import
            self._position = partial(getattr, body, "position")
            self._angle = partial(getattr, body, "angle")
            self._set_velocity = partial(setattr, body, "velocity")
            self._set_angular_velocity = partial(setattr, body, "angular_velocity")
        self.v = self.w = 0.0
        self._pose = Pose(0.0, 0.0, 0.0)
        self._read_at = -1  # the space's step count when the pose was last read
        self.reset_noise(1.0, 1.0, lambda: 0.0, lambda: 0.0)

    def reset_noise(
        self,
        speed_scale: float,
        turn_scale: float,
        speed_noise: Callable[[], float],
        turn_noise: Callable[[], float],
    ) -> None:
        """Set the episode's constant scale errors and the per-step standard normal draws."""
        self.speed_scale, self.turn_scale = speed_scale, turn_scale
        self._speed_noise, self._turn_noise = speed_noise, turn_noise

    def reset(self, pose: Pose) -> None:
        """Place the robot at ``pose``, at rest."""
        self.body.position = (pose.x, pose.y)
        self.body.angle = pose.theta
        self.body.velocity = (0.0, 0.0)
        self.body.angular_velocity = 0.0
        self.space.space.reindex_shapes_for_body(self.body)
        self.v = self.w = 0.0
        self.read_pose()

    @property
    def pose(self) -> Pose:
        """The body's pose now, as pymunk has it."""
        return self.read_pose()

    def read_pose(self) -> Pose:
        """Read the body's pose from pymunk (once a step: driving uses its heading)."""
        position = self._position()
        self._read_at = self.space.steps
        self._pose = pose = _pose((position.x, position.y, self._angle()))
        return pose

    def limit(self, command: Velocity, dt: float) -> tuple[float, float]:
        """``command`` clipped to the speed limits and, where set, the acceleration limits."""
        lim = self.limits
        v, w = command.v, command.w
        top, turn = lim.max_speed, lim.max_turn
        if -top <= v <= top and -turn <= w <= turn and self._speed_only:
            return v, w  # most commands, in most configs: nothing to clip (and no calls to make each step)
        v = min(max(v, -top), top)
        w = min(max(w, -turn), turn)
        if lim.max_accel is not None:
            dv = lim.max_accel * dt
            v = min(max(v, self.v - dv), self.v + dv)
        if lim.max_turn_accel is not None:
            dw = lim.max_turn_accel * dt
            w = min(max(w, self.w - dw), self.w + dw)
        return v, w

    def step(self, command: Velocity, dt: float) -> Pose:
        """Drive ``command`` for ``dt`` seconds, through the limits and the actuation noise; the pose then."""
        self.drive(command, dt)
        self.space.step(dt)
        return self.read_pose()

    def drive(self, command: Velocity, dt: float) -> None:
        """Give the body the velocity that carries it through ``command`` over the next ``dt`` seconds;
        stepping the space moves it."""
        v, w = self.limit(command, dt)
        self.v, self.w = v, w
        motion = self.motion
        if v:
            v *= self.speed_scale
            if motion.speed_noise:
                v *= 1.0 + motion.speed_noise * self._speed_noise()
        if w:
            w *= self.turn_scale
            if motion.turn_noise:
                w *= 1.0 + motion.turn_noise * self._turn_noise()
        if self._read_at != self.space.steps:  # the space moved since the pose was read
            self.read_pose()
        mid = self._pose.theta + 0.5 * w * dt
        # Velocity along the chord of the arc, so pymunk's position update lands exactly on the arc.
        speed = chord_length(v, w, dt) / dt
        self._set_velocity((speed * math.cos(mid), speed * math.sin(mid)))
        self._set_angular_velocity(w)

    def detach(self) -> None:
        """Take the body out of its space (a shared one goes on stepping the other robots)."""
        if self.body.space is not None:
            self.space.remove(self.body, self._box)
