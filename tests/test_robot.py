"""The pymunk Waffle Pi against the exact unicycle arc, its limits, and its actuation noise."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mailsim import robot as robot_module
from mailsim.config import MotionConfig, RobotConfig
from mailsim.rng import Gaussian
from mailsim.robot import Command, Pose, Robot, RobotSpace, unicycle_step

DT = 0.02
START = Pose(1.0, -2.0, 0.3)


def exact_robot(limits: RobotConfig | None = None) -> Robot:
    """A robot without actuation noise."""
    return Robot(limits or RobotConfig(), MotionConfig(speed_noise=0.0, turn_noise=0.0))


def drive(robot: Robot, command: Command, steps: int, dt: float = DT) -> list[Pose]:
    poses = []
    for _ in range(steps):
        robot.step(command, dt)
        poses.append(robot.pose)
    return poses


def chord_pose(pose: Pose, v: float, w: float, t: float) -> Pose:
    """The arc's end by its chord: length v t sinc(w t / 2), at the mean heading. Stable for any w."""
    half = w * t / 2
    chord = v * t * (math.sin(half) / half if half else 1.0)
    return Pose(
        pose.x + chord * math.cos(pose.theta + half), pose.y + chord * math.sin(pose.theta + half), pose.theta + w * t
    )


def assert_pose(actual: Pose, expected: Pose, tol: float = 1e-9) -> None:
    assert actual.x == pytest.approx(expected.x, abs=tol)
    assert actual.y == pytest.approx(expected.y, abs=tol)
    assert actual.theta == pytest.approx(expected.theta, abs=tol)


# --- unicycle_step ------------------------------------------------------------------------------------


def test_unicycle_step_straight_and_spin() -> None:
    assert unicycle_step(Pose(1.0, 1.0, math.pi / 2), 0.5, 0.0, 2.0) == pytest.approx((1.0, 2.0, math.pi / 2))
    assert unicycle_step(Pose(1.0, 1.0, 0.0), 0.0, 1.0, 2.0) == pytest.approx((1.0, 1.0, 2.0))


def test_unicycle_step_quarter_circle() -> None:
    # v = 1, w = pi/2 for 1 s from the origin facing +x: a quarter of the circle of radius 2/pi about (0, 2/pi).
    r = 2 / math.pi
    assert unicycle_step(Pose(0.0, 0.0, 0.0), 1.0, math.pi / 2, 1.0) == pytest.approx((r, r, math.pi / 2))


@settings(max_examples=40, deadline=None)
@given(
    v=st.floats(-0.3, 0.3),
    w=st.floats(-2.0, 2.0).filter(lambda w: abs(w) > 1e-3),
    t1=st.floats(0.0, 5.0),
    t2=st.floats(0.0, 5.0),
)
def test_unicycle_steps_compose(v: float, w: float, t1: float, t2: float) -> None:
    once = unicycle_step(START, v, w, t1 + t2)
    twice = unicycle_step(unicycle_step(START, v, w, t1), v, w, t2)
    assert_pose(twice, once, 1e-9)


@pytest.mark.parametrize("w", [1e-11, 1e-10, 1e-8], ids=["1e-11", "1e-10", "1e-8"])
def test_unicycle_step_is_exact_for_tiny_turn_rates(w: float) -> None:
    pose = Pose(0.0, 0.0, 0.3)
    assert_pose(unicycle_step(pose, 0.05, w, DT), chord_pose(pose, 0.05, w, DT), 1e-15)


# --- the pymunk body follows the exact arc ------------------------------------------------------------


@pytest.mark.parametrize(
    ("v", "w"),
    [(0.1, 0.0), (0.2, 0.5), (0.26, -1.82), (-0.15, 0.3), (0.0, 1.0), (0.0, -1.82), (0.05, 1e-3)],
    ids=["straight", "left-arc", "hard-right", "reverse-arc", "spin-left", "spin-right", "gentle-arc"],
)
def test_body_matches_the_unicycle_over_1000_steps(v: float, w: float) -> None:
    robot = exact_robot()
    robot.reset(START)
    expected = START
    for pose in drive(robot, Command(v, w), 1000):
        expected = unicycle_step(expected, v, w, DT)
        assert_pose(pose, expected)
    assert_pose(robot.pose, unicycle_step(START, v, w, 1000 * DT))  # closed form over the whole 20 s


@pytest.mark.parametrize(("v", "w"), [(0.2, 0.5), (0.1, -1.2), (-0.2, 0.8)], ids=["left", "right", "reverse"])
def test_body_runs_round_the_hand_derived_circle(v: float, w: float) -> None:
    # Independent of unicycle_step: radius v/w about the point that far to the robot's left.
    x0, y0, th0 = START
    r = v / w
    cx, cy = x0 - r * math.sin(th0), y0 + r * math.cos(th0)
    robot = exact_robot()
    robot.reset(START)
    for k, pose in enumerate(drive(robot, Command(v, w), 1000), start=1):
        th = th0 + w * k * DT
        assert pose.theta == pytest.approx(th, abs=1e-9)
        assert pose.x == pytest.approx(cx + r * math.sin(th), abs=1e-9)
        assert pose.y == pytest.approx(cy - r * math.cos(th), abs=1e-9)
        assert math.hypot(pose.x - cx, pose.y - cy) == pytest.approx(abs(r), abs=1e-9)


@pytest.mark.parametrize("w", [1e-11, 1e-10, 1e-8, -1e-9], ids=["1e-11", "1e-10", "1e-8", "-1e-9"])
def test_body_is_exact_for_tiny_turn_rates(w: float) -> None:
    robot = exact_robot()
    robot.reset(START)
    drive(robot, Command(0.05, w), 1000)
    assert_pose(robot.pose, chord_pose(START, 0.05, w, 1000 * DT), 1e-12)


def test_long_steps_add_no_discretisation_error() -> None:
    robot = exact_robot()
    robot.reset(START)
    robot.step(Command(0.2, 1.5), 1.0)  # a 1 s step bends through 1.5 rad
    assert_pose(robot.pose, unicycle_step(START, 0.2, 1.5, 1.0), 1e-12)


def test_in_place_rotation_does_not_move_the_axle() -> None:
    robot = exact_robot()
    robot.reset(START)
    poses = drive(robot, Command(0.0, 1.5), 500)
    assert {(p.x, p.y) for p in poses} == {(START.x, START.y)}
    assert poses[-1].theta == pytest.approx(START.theta + 1.5 * 500 * DT, abs=1e-9)


def test_reset_places_the_robot_at_rest() -> None:
    robot = exact_robot()
    robot.reset(START)
    drive(robot, Command(0.2, 0.5), 10)
    robot.reset(Pose(0.0, 0.0, 0.0))
    assert robot.pose == Pose(0.0, 0.0, 0.0)
    assert (robot.v, robot.w) == (0.0, 0.0)
    assert tuple(robot.body.velocity) == (0.0, 0.0)
    robot.step(Command(0.0, 0.0), DT)
    assert robot.pose == Pose(0.0, 0.0, 0.0)


# --- limits -------------------------------------------------------------------------------------------


def test_default_speed_limits_are_the_waffle_pis() -> None:
    limits = RobotConfig()
    assert (limits.max_speed, limits.max_turn) == (0.26, 1.82)
    assert (limits.max_accel, limits.max_turn_accel) == (None, None)


@pytest.mark.parametrize(
    ("command", "clipped"),
    [
        (Command(1.0, 0.0), (0.26, 0.0)),
        (Command(-1.0, 0.0), (-0.26, 0.0)),
        (Command(0.0, 5.0), (0.0, 1.82)),
        (Command(0.0, -5.0), (0.0, -1.82)),
        (Command(0.3, -2.0), (0.26, -1.82)),
        (Command(0.25, 1.8), (0.25, 1.8)),
    ],
    ids=["fast", "fast-back", "spin", "spin-right", "both", "within"],
)
def test_speed_limits_clip(command: Command, clipped: tuple[float, float]) -> None:
    robot = exact_robot()
    assert robot.limit(command, DT) == clipped
    robot.reset(START)
    robot.step(command, 1.0)
    assert_pose(robot.pose, unicycle_step(START, *clipped, 1.0), 1e-12)
    assert (robot.v, robot.w) == clipped


def test_acceleration_limits_ramp_the_speed() -> None:
    limits = dataclasses.replace(RobotConfig(), max_accel=0.5, max_turn_accel=2.0)
    robot = exact_robot(limits)
    robot.reset(START)
    vs, ws = [], []
    for _ in range(30):
        robot.step(Command(0.2, -1.0), DT)
        vs.append(robot.v)
        ws.append(robot.w)
    # 0.5 m/s^2 * 0.02 s = 0.01 m/s per step up to 0.2; 2 rad/s^2 -> 0.04 rad/s per step down to -1.
    assert vs[:3] == pytest.approx([0.01, 0.02, 0.03])
    assert ws[:3] == pytest.approx([-0.04, -0.08, -0.12])
    assert vs[19:] == pytest.approx([0.2] * 11)
    assert ws[24:] == pytest.approx([-1.0] * 6)
    # And it brakes at the same rate.
    robot.step(Command(0.0, 0.0), DT)
    assert (robot.v, robot.w) == pytest.approx((0.19, -0.96))


def test_without_acceleration_limits_speed_jumps() -> None:
    robot = exact_robot()
    robot.reset(START)
    robot.step(Command(0.2, -1.0), DT)
    assert (robot.v, robot.w) == (0.2, -1.0)


def test_acceleration_limit_moves_the_robot_less() -> None:
    limited = exact_robot(dataclasses.replace(RobotConfig(), max_accel=0.5))
    free = exact_robot()
    for robot in (limited, free):
        robot.reset(Pose(0.0, 0.0, 0.0))
        drive(robot, Command(0.2, 0.0), 10)
    assert free.pose.x == pytest.approx(10 * 0.2 * DT)
    assert limited.pose.x == pytest.approx(sum(0.01 * k for k in range(1, 11)) * DT)


# --- actuation noise ----------------------------------------------------------------------------------


def constant(value: float) -> Callable[[], float]:
    return lambda: value


def test_speed_and_turn_bias_scale_the_motion() -> None:
    robot = exact_robot()
    robot.reset_noise(1.1, 0.8, constant(0.0), constant(0.0))
    robot.reset(START)
    drive(robot, Command(0.2, 0.5), 100)
    assert_pose(robot.pose, unicycle_step(START, 0.22, 0.4, 100 * DT))
    assert (robot.v, robot.w) == (0.2, 0.5)  # the commanded (limited) speeds, before the wheels' error


def test_bias_does_not_turn_a_straight_command() -> None:
    robot = exact_robot()
    robot.reset_noise(1.1, 0.5, constant(0.0), constant(0.0))
    robot.reset(START)
    drive(robot, Command(0.2, 0.0), 100)
    assert_pose(robot.pose, unicycle_step(START, 0.22, 0.0, 100 * DT))


def test_per_step_noise_is_relative_sigma_times_the_draw() -> None:
    motion = MotionConfig(speed_noise=0.1, turn_noise=0.2)
    robot = Robot(RobotConfig(), motion)
    speed_draws = Gaussian(np.random.default_rng(1))
    turn_draws = Gaussian(np.random.default_rng(2))
    robot.reset_noise(1.0, 1.0, speed_draws, turn_draws)
    robot.reset(START)
    replay_speed, replay_turn = Gaussian(np.random.default_rng(1)), Gaussian(np.random.default_rng(2))
    expected = START
    for pose in drive(robot, Command(0.2, 0.5), 200):
        v = 0.2 * (1 + 0.1 * replay_speed())
        w = 0.5 * (1 + 0.2 * replay_turn())
        expected = unicycle_step(expected, v, w, DT)
        assert_pose(pose, expected)
    # And the noise really moved it: off the noise-free arc by more than rounding.
    exact = unicycle_step(START, 0.2, 0.5, 200 * DT)
    assert math.hypot(robot.pose.x - exact.x, robot.pose.y - exact.y) > 1e-3


def test_noise_is_not_drawn_for_a_zero_command() -> None:
    robot = Robot(RobotConfig(), MotionConfig(speed_noise=0.5, turn_noise=0.5))
    calls = []

    def draw() -> float:
        calls.append(1)
        return 1.0

    robot.reset_noise(1.0, 1.0, draw, draw)
    robot.reset(START)
    drive(robot, Command(0.0, 0.0), 10)
    assert robot.pose == START
    assert calls == []


def test_zero_sigma_noise_leaves_the_motion_exact() -> None:
    robot = Robot(RobotConfig(), MotionConfig(speed_noise=0.0, turn_noise=0.0))
    robot.reset_noise(1.0, 1.0, constant(3.0), constant(-3.0))  # would be huge if used
    robot.reset(START)
    drive(robot, Command(0.2, 0.5), 1000)
    assert_pose(robot.pose, unicycle_step(START, 0.2, 0.5, 1000 * DT))


def test_a_fresh_robot_has_no_noise_until_given_some() -> None:
    robot = Robot(RobotConfig(), MotionConfig())  # default sigmas, default (zero) draws
    robot.reset(START)
    drive(robot, Command(0.2, 0.5), 100)
    assert_pose(robot.pose, unicycle_step(START, 0.2, 0.5, 100 * DT))


# --- the space: chipmunk's step directly, pymunk's own after an add or a remove --------------------------


def test_the_direct_step_moves_a_robot_as_pymunks_own_step_does(monkeypatch: pytest.MonkeyPatch) -> None:
    def poses_of(robot: Robot) -> list[Pose]:
        robot.reset(START)
        poses = [robot.step(Command(0.1 + 0.001 * k, 0.3 - 0.01 * k), DT) for k in range(200)]
        assert poses[-1] == robot.pose
        return poses

    direct = poses_of(exact_robot())
    monkeypatch.setattr(
        RobotSpace, "step", lambda self, dt: (self.space.step(dt), setattr(self, "steps", self.steps + 1))
    )
    assert poses_of(exact_robot()) == direct  # to the bit


def test_without_chipmunks_functions_the_robot_moves_the_same_through_pymunks_properties(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def poses_of(robot: Robot) -> list[Pose]:
        robot.reset(START)
        return [robot.step(Command(0.2, -0.4), DT) for _ in range(100)]

    direct = poses_of(exact_robot())
    monkeypatch.setattr(robot_module, "_chipmunk", None)
    assert poses_of(exact_robot()) == direct


def test_a_robot_driven_after_its_shared_space_stepped_unread_turns_from_where_it_is() -> None:
    # drive() takes the heading from the pose read after the last step; a space stepped since is read again.
    space = RobotSpace()
    a, b = (Robot(RobotConfig(), MotionConfig(speed_noise=0.0, turn_noise=0.0), space) for _ in range(2))
    alone = exact_robot()
    for robot in (a, b, alone):
        robot.reset(START)
    for _ in range(50):
        a.drive(Command(0.1, 0.8), DT)
        b.drive(Command(0.0, 0.0), DT)
        space.step(DT)  # nobody reads the poses
        alone.step(Command(0.1, 0.8), DT)
    assert a.pose == alone.pose
    assert b.pose == START


def test_a_step_after_a_robot_leaves_its_shared_space_is_pymunks_own() -> None:
    space = RobotSpace()
    robots = [Robot(RobotConfig(), MotionConfig(), space) for _ in range(2)]
    space.step(DT)
    assert space._tidy
    robots[0].detach()
    assert not space._tidy  # pymunk lets go of the removed shape in its own step
    space.step(DT)
    assert space._tidy
    assert not space.space._removed_shapes
