"""The steppable episode: actions from outside, the task's scoring, reward and ending, and close()."""

from __future__ import annotations

import pytest
from test_episode import comparable, configure

from mailsim.control.base import ControllerContext
from mailsim.control.seed import SeedController
from mailsim.episode import Episode, run_episode
from mailsim.messages import Action, CameraReading, Delivery, Outcome
from mailsim.sim import World

STAND = Action(0.0, 0.0)


def test_an_episode_stepped_from_outside_is_scored_without_a_controller(galbraith: World) -> None:
    episode = Episode(galbraith, configure(galbraith, "start.at=7"), [7, 9], seed=0)  # the axle on office 7
    assert episode.context.targets == (7, 9)
    assert episode.t == 0.0
    forward = episode.step(Action(0.05, 0.0))
    assert forward.reward == 0.0
    assert not forward.terminated
    assert not forward.truncated
    assert episode.sim.pose.x < galbraith.spec.loop.at(galbraith.spec.position_s(7))[0]  # top side runs -x
    delivered = episode.step(Action(0.0, 0.0, Delivery(7, 7, 1.0)))
    assert delivered.reward == 1.0
    wrong = episode.step(Action(0.0, 0.0, Delivery(9, 7, 1.0)))  # office 9's mail, at office 7
    assert wrong.reward == -1.0
    end = episode.step(Action(0.0, 0.0, done=True))
    assert end.terminated
    assert not end.truncated
    assert episode.done
    result = episode.result()
    assert result.outcome is Outcome.WRONG_DELIVERY
    assert [(d.target, d.office, d.correct) for d in result.deliveries] == [(7, 7, True), (9, 7, False)]
    assert result.steps == 3
    assert result.sim_time_s == pytest.approx(3 * 0.02)
    assert result.trajectory.shape == (4, 3)
    assert [e.kind for e in result.events] == ["delivered", "delivered", "end"]
    assert episode.result() is result  # scored once


def test_the_time_limit_truncates_and_times_out(galbraith: World) -> None:
    episode = Episode(galbraith, configure(galbraith, "sim.max_time=1"), [3], seed=0)
    steps = []
    while not episode.done:
        steps.append(episode.step(STAND))
    assert len(steps) == 50  # 1 s of 0.02 s steps
    assert steps[-1].truncated
    assert not steps[-1].terminated
    assert not any(s.truncated for s in steps[:-1])
    assert episode.result().outcome is Outcome.TIMEOUT


def test_driving_off_the_floor_terminates(galbraith: World) -> None:
    episode = Episode(galbraith, configure(galbraith, "start.at=0.5"), [3], seed=0)
    while not episode.done:
        last = episode.step(Action(0.0, 0.0) if episode.t < 0.1 else Action(-0.26, 0.0))
    assert last.terminated
    assert episode.sim.off_map
    assert episode.result().outcome is Outcome.LEFT_MAP


def test_a_finished_episode_refuses_more_steps_and_a_running_one_a_result(galbraith: World) -> None:
    episode = Episode(galbraith, galbraith.config(), [3], seed=0)
    with pytest.raises(RuntimeError, match="still running"):
        episode.result()
    episode.step(Action(0.0, 0.0, done=True))
    with pytest.raises(RuntimeError, match="is over"):
        episode.step(STAND)
    assert episode.result().outcome is Outcome.MISSED


def test_run_episode_is_the_controllers_loop_over_the_episode(galbraith: World) -> None:
    config = configure(galbraith, "start.at=random")
    controller = SeedController()
    with Episode(galbraith, config, [7, 9, 0], seed=5, controller=controller) as episode:
        while not episode.done:
            episode.step(controller.act(episode.reading, episode.t))
        by_hand = episode.result()
    assert comparable(by_hand) == comparable(run_episode(galbraith, config, [7, 9, 0], 5, SeedController()))


class Closing(SeedController):
    """The seed controller, counting its closes and optionally failing at a chosen time."""

    def __init__(self, fail_at: float | None = None, fail_in_reset: bool = False) -> None:
        super().__init__()
        self.fail_at, self.fail_in_reset, self.closed = fail_at, fail_in_reset, 0

    def reset(self, ctx: ControllerContext) -> None:
        if self.fail_in_reset:
            raise RuntimeError("reset failed")
        super().reset(ctx)

    def act(self, reading: CameraReading, t: float) -> Action:
        if self.fail_at is not None and t >= self.fail_at:
            raise RuntimeError("act failed")
        return super().act(reading, t)

    def close(self) -> None:
        self.closed += 1


@pytest.mark.parametrize(
    ("controller", "raises"),
    [(Closing(), None), (Closing(fail_at=5.0), "act failed"), (Closing(fail_in_reset=True), "reset failed")],
    ids=["finished", "act-raised", "reset-raised"],
)
def test_close_is_called_once_however_the_episode_ends(
    galbraith: World, controller: Closing, raises: str | None
) -> None:
    config = configure(galbraith, "sim.max_time=30")
    if raises is None:
        run_episode(galbraith, config, [7], 0, controller)
    else:
        with pytest.raises(RuntimeError, match=raises):
            run_episode(galbraith, config, [7], 0, controller)
    assert controller.closed == 1


def test_the_context_tells_where_offices_are_and_what_moves_cost(galbraith: World) -> None:
    ctx = Episode(galbraith, galbraith.config(), [7], seed=0).context
    spec = galbraith.spec
    assert [o.s for o in ctx.offices] == [o.s for o in spec.offices]
    assert [o.colour for o in ctx.offices] == list(spec.office_colours)
    assert ctx.loop_length == spec.loop.length
    assert (ctx.timings.speed, ctx.timings.stop, ctx.timings.deliver) == (0.10, 3.0, 12.0)
