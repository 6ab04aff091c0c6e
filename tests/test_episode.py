"""Episodes end to end: the demo, determinism, noise-stream independence and scoring."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from mailsim import camera as camera_module
from mailsim.camera import CameraReading
from mailsim.cli.common import cli_message
from mailsim.config import Config, apply_settings, parse_setting
from mailsim.control.base import Action, ControllerContext, Delivery
from mailsim.control.seed import SeedController
from mailsim.episode import EpisodeResult, check_targets, run_episode
from mailsim.errors import UsageError
from mailsim.robot import Command
from mailsim.sim import Simulation, World
from mailsim.sweep.worker import episode_row


def configure(world: World, *settings: str) -> Config:
    return apply_settings(world.config(), [parse_setting(s) for s in settings])


def comparable(result: EpisodeResult) -> dict[str, Any]:
    data = result.to_json()
    del data["wall_time_s"]
    return data


@pytest.fixture(scope="module")
def demo(galbraith: World) -> EpisodeResult:
    return run_episode(galbraith, galbraith.config(), [7, 9, 0], 1, SeedController())


def test_the_demo_delivers_at_7_9_and_0(demo: EpisodeResult) -> None:
    assert demo.success
    assert [(d.target, d.office, d.believed) for d in demo.deliveries] == [(7, 7, 7), (9, 9, 9), (0, 0, 0)]
    assert all(d.confidence >= 0.92 for d in demo.deliveries)
    # From the bottom middle it passes offices 1..10 and 0: eleven measurements, all right.
    measured = demo.measurements
    assert [e.data["true_office"] for e in measured] == [*range(1, 11), 0]
    assert all(e.data["correct"] for e in measured)
    assert 200 < demo.sim_time_s < 260
    assert demo.events[-1].kind == "end"
    assert demo.events[-1].data == {"outcome": "success"}


def test_the_demo_beliefs_are_the_seed_reports(demo: EpisodeResult) -> None:
    confidences = [round(e.data["confidence"], 3) for e in demo.measurements[:7]]
    assert confidences == [0.297, 0.473, 0.497, 0.948, 0.995, 0.995, 0.997]


def test_trajectory_has_one_pose_per_step(galbraith: World, demo: EpisodeResult) -> None:
    assert demo.trajectory.shape == (demo.steps + 1, 3)
    x, y, heading = galbraith.spec.loop.at(galbraith.spec.position_s(0.5))
    assert demo.trajectory[0].tolist() == pytest.approx([x, y, heading])
    assert demo.sim_time_s == pytest.approx(demo.steps * demo.dt)


def test_same_seed_same_result_to_the_bit(galbraith: World) -> None:
    config = configure(galbraith, "start.at=random", "camera.patch_noise=30")
    a = run_episode(galbraith, config, [3, 8], 42, SeedController())
    b = run_episode(galbraith, config, [3, 8], 42, SeedController())
    assert comparable(a) == comparable(b)
    assert (a.trajectory == b.trajectory).all()
    c = run_episode(galbraith, config, [3, 8], 43, SeedController())
    assert comparable(c) != comparable(a)


def _open_loop(world: World, config: Config, steps: int = 400) -> list[CameraReading]:
    sim = Simulation(world, config)
    readings = [sim.reset(7)]
    for k in range(steps):
        readings.append(sim.step(Command(0.1, 0.2 * math.sin(k / 50))))
    return readings


def test_switching_one_noise_source_leaves_the_others_draws_unchanged(galbraith: World) -> None:
    base = configure(galbraith, "motion.speed_noise=0", "motion.turn_noise=0")
    noisy_line = apply_settings(base, [parse_setting("camera.line_noise=5")])
    quiet_line = apply_settings(base, [parse_setting("camera.line_noise=0")])
    a, b = _open_loop(galbraith, noisy_line), _open_loop(galbraith, quiet_line)
    assert [r.rgb for r in a] == [r.rgb for r in b]
    assert [r.line_idx for r in a] != [r.line_idx for r in b]
    quiet_rgb = apply_settings(noisy_line, [parse_setting("camera.rgb_noise=0")])
    c = _open_loop(galbraith, quiet_rgb)
    assert [r.line_idx for r in c] == [r.line_idx for r in a]
    assert [r.rgb for r in c] != [r.rgb for r in a]


def test_random_start_is_drawn_from_the_seed(galbraith: World) -> None:
    config = configure(galbraith, "start.at=random", "sim.max_time=1")
    starts = {run_episode(galbraith, config, [0], s, SeedController()).start_at for s in range(20)}
    assert len(starts) == 20
    assert all(0 <= s < 11 for s in starts)


def test_start_position_in_office_units(galbraith: World) -> None:
    spec = galbraith.spec
    sim = Simulation(galbraith, configure(galbraith, "start.at=3.5"))
    sim.reset(0)
    x, y, _ = sim.pose
    (x3, y3, _), (x4, y4, _) = spec.loop.at(spec.offices[3].s), spec.loop.at(spec.offices[4].s)
    assert (x, y) == pytest.approx(((x3 + x4) / 2, (y3 + y4) / 2))


# --- scoring, with controllers rigged to fail in one way each ------------------------------------------


class Scripted:
    """Drives (v, w) and claims deliveries at given times; says done at ``done_at``."""

    def __init__(
        self, v: float = 0.0, w: float = 0.0, claims: dict[float, int] | None = None, done_at: float = math.inf
    ):
        self.v, self.w, self.claims, self.done_at = v, w, claims or {}, done_at

    def reset(self, ctx: ControllerContext) -> None:
        self.pending = dict(self.claims)

    def act(self, reading: CameraReading, t: float) -> Action:
        for when, target in list(self.pending.items()):
            if t >= when:
                del self.pending[when]
                return Action(0.0, 0.0, Delivery(target, target, 1.0))
        return Action(self.v, self.w, done=t >= self.done_at)


def test_a_delivery_away_from_any_office_is_wrong(galbraith: World) -> None:
    result = run_episode(galbraith, galbraith.config(), [7], 0, Scripted(claims={0.0: 7}, done_at=1.0))
    assert result.outcome == "wrong_delivery"
    assert result.deliveries[0].office is None
    assert (result.correct, result.wrong, result.missed) == (0, 1, 1)


def test_delivering_the_same_target_twice_counts_the_second_as_wrong(galbraith: World) -> None:
    config = configure(galbraith, "start.at=1")  # starts on office 1
    result = run_episode(galbraith, config, [1], 0, Scripted(claims={0.0: 1, 0.5: 1}, done_at=1.0))
    assert [d.correct for d in result.deliveries] == [True, False]
    assert result.outcome == "wrong_delivery"


def test_a_delivery_at_the_right_office_succeeds(galbraith: World) -> None:
    config = configure(galbraith, "start.at=1")
    result = run_episode(galbraith, config, [1], 0, Scripted(claims={0.0: 1}, done_at=1.0))
    assert result.success
    assert result.deliveries[0].office == 1


def test_time_running_out_with_mail_left_is_a_timeout(galbraith: World) -> None:
    result = run_episode(galbraith, configure(galbraith, "sim.max_time=2"), [7], 0, Scripted())
    assert result.outcome == "timeout"
    assert result.sim_time_s == pytest.approx(2.0)
    assert result.steps == 100


def test_finishing_with_mail_left_is_missed(galbraith: World) -> None:
    result = run_episode(galbraith, galbraith.config(), [7], 0, Scripted(done_at=0.5))
    assert result.outcome == "missed"
    assert result.sim_time_s == pytest.approx(0.5)


def test_driving_off_the_map_ends_the_episode(galbraith: World) -> None:
    # From the bottom middle, curving right takes the robot out of the loop and off the floor.
    result = run_episode(galbraith, galbraith.config(), [7], 0, Scripted(v=0.2, w=-0.3))
    assert result.outcome == "left_map"
    assert result.sim_time_s < 60


@pytest.mark.parametrize(
    ("targets", "message"),
    [
        ([], "--deliver: expected at least one office id"),
        ([11], "--deliver 11: office 11 is not in {src} (its offices are 0-10)"),
        ([-1], "--deliver -1: office -1 is not in {src} (its offices are 0-10)"),
        ([7, 7], "--deliver: office 7 is listed twice"),
    ],
)
def test_targets_must_be_offices_of_the_map(galbraith: World, targets: list[int], message: str) -> None:
    with pytest.raises(UsageError) as info:
        check_targets(galbraith, targets)
    assert cli_message(info.value) == message.format(src=galbraith.spec.shown)


def test_start_offset_and_heading(galbraith: World) -> None:
    spec = galbraith.spec
    sim = Simulation(galbraith, configure(galbraith, "start.at=0.5", "start.offset=0.02", "start.heading=0.1"))
    sim.reset(0)
    x, y, heading = sim.pose
    x0, y0, h0 = spec.loop.at(spec.position_s(0.5))  # on the bottom edge, heading +x: left is +y
    assert (x, y, heading) == pytest.approx((x0, y0 + 0.02, h0 + 0.1))


def test_start_noise_draws_a_different_offset_and_heading_per_seed(galbraith: World) -> None:
    config = configure(galbraith, "start.offset_noise=0.02", "start.heading_noise=0.05")
    poses = []
    for seed in range(30):
        sim = Simulation(galbraith, config)
        sim.reset(seed)
        poses.append(sim.pose)
    lateral = [p.y for p in poses]
    headings = [p.theta for p in poses]
    assert 0.01 < float(np.std(lateral)) < 0.03
    assert 0.025 < float(np.std(headings)) < 0.075
    # The start position itself is unchanged: only its offset and heading are drawn.
    assert {round(p.x, 9) for p in poses} == {round(poses[0].x, 9)}


def blas_threads() -> list[int]:
    from threadpoolctl import threadpool_info

    return [pool["num_threads"] for pool in threadpool_info() if pool["user_api"] == "blas"]


class _CountsBlasThreads(SeedController):
    def act(self, reading: CameraReading, t: float) -> Action:
        self.seen = blas_threads()
        return super().act(reading, t)


def test_blas_is_single_threaded_in_an_episode_and_given_back_after(
    galbraith: World, monkeypatch: pytest.MonkeyPatch
) -> None:
    from threadpoolctl import threadpool_limits

    monkeypatch.setattr(camera_module, "_footprint_sums", None)  # the numpy gather, whose products BLAS makes
    with threadpool_limits(limits=2, user_api="blas"):  # a library user's own setting
        before = blas_threads()
        controller = _CountsBlasThreads()
        run_episode(galbraith, configure(galbraith, "sim.max_time=1"), [7], 1, controller)
        assert controller.seen == [1] * len(before)
        assert blas_threads() == before
    assert before  # numpy's BLAS was found, so the checks above checked something


@pytest.mark.skipif(not camera_module.COMPILED, reason="the compiled gather is not built here (no C compiler)")
def test_with_the_compiled_gather_an_episode_leaves_blas_as_it_is(galbraith: World) -> None:
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=2, user_api="blas"):
        before = blas_threads()
        controller = _CountsBlasThreads()
        run_episode(galbraith, configure(galbraith, "sim.max_time=1"), [7], 1, controller)
        assert controller.seen == before  # no camera products to keep on one thread, nor a search for BLAS
    assert before


# --- why an episode ended, and when its task was finished ----------------------------------------------


def test_a_robot_that_leaves_the_line_gets_a_line_lost_event(galbraith: World) -> None:
    result = run_episode(galbraith, configure(galbraith, "sim.max_time=30"), [7], 0, Scripted(v=0.2, w=0.6))
    lost = [e for e in result.events if e.kind == "line_lost"]
    first = lost[0].to_json()
    # 0.6 m: the longest patch (0.5 m) and the footprint (0.1 m); found again when the circle crosses it
    assert (first["t"], first["since"], first["distance_m"], first["found_at"]) == (3.94, 0.94, 0.6, 8.34)
    assert (result.outcome, result.ended) == ("timeout", "time_limit")


def test_the_seed_controller_never_loses_the_line_on_the_demo(demo: EpisodeResult) -> None:
    assert not [e for e in demo.events if e.kind == "line_lost"]
    assert (demo.ended, demo.finish_time_s) == ("done", demo.sim_time_s)


def test_a_controller_that_never_says_done_finishes_at_its_last_delivery(galbraith: World) -> None:
    config = configure(galbraith, "start.at=1", "sim.max_time=5")
    result = run_episode(galbraith, config, [1], 0, Scripted(claims={0.5: 1}))
    assert (result.outcome, result.ended, result.sim_time_s) == ("success", "time_limit", pytest.approx(5.0))
    assert result.finish_time_s == pytest.approx(0.5)
    data = result.to_json()
    assert (data["end_reason"], data["finish_time_s"]) == ("time_limit", 0.5)
    assert episode_row(result, 0, 0, 0)["sim_time_s"] == 0.5  # what a sweep's time columns use


def test_an_episode_that_failed_has_no_finish_time(galbraith: World) -> None:
    result = run_episode(galbraith, configure(galbraith, "sim.max_time=2"), [7], 0, Scripted())
    assert (result.finish_time_s, result.to_json()["finish_time_s"]) == (None, None)
    assert episode_row(result, 0, 0, 0)["sim_time_s"] == pytest.approx(2.0)
