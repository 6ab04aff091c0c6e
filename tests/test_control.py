"""The seed controller's parts and its state machine, driven by synthetic camera readings."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import pytest

from mailsim.camera import CameraReading
from mailsim.config import Config, ControllerConfig
from mailsim.control.base import Action, ControllerContext
from mailsim.control.follow import PIDFollower
from mailsim.control.perception import is_office, nearest_colour
from mailsim.control.seed import Phase, SeedController
from mailsim.errors import ContractError
from mailsim.localize import likelihood, predict, update
from mailsim.messages import Decision, DecisionKind, Direction
from mailsim.plan import LoopPlanner, Situation

CODES = ((72, 255, 72), (255, 174, 0), (145, 145, 255), (255, 255, 0))
NAMES = ("green", "orange", "purple", "yellow")
COLOR_MAPS = (3, 1, 0, 3, 1, 2, 0, 2, 1, 0, 3)
LINE = CameraReading((223.0, 223.0, 223.0), 320)
DT = 0.02


def office(colour: int) -> CameraReading:
    r, g, b = CODES[colour]
    return CameraReading((float(r), float(g), float(b)), 0)


@dataclass
class Log:
    detected: list[float] = field(default_factory=list)
    measured: list[tuple[float, str]] = field(default_factory=list)
    states: list[tuple[float, str]] = field(default_factory=list)
    turns: list[tuple[float, Direction]] = field(default_factory=list)

    def on_detected(self, t: float) -> None:
        self.detected.append(t)

    def on_measured(self, t: float, colour: str, rgb: Sequence[float], belief: np.ndarray) -> None:
        assert belief.sum() == pytest.approx(1.0)
        self.measured.append((t, colour))

    def on_state(self, t: float, name: str) -> None:
        self.states.append((t, name))


class Recorder:
    def __init__(self, log: Log) -> None:
        self.log = log

    def detected(self, t: float) -> None:
        self.log.on_detected(t)

    def measured(self, t: float, colour: str, rgb: Sequence[float], belief: np.ndarray) -> None:
        self.log.on_measured(t, colour, rgb, belief)

    def turned(self, t: float, direction: Direction) -> None:
        self.log.turns.append((t, direction))

    def state(self, t: float, name: str) -> None:
        self.log.on_state(t, name)


def context(targets: tuple[int, ...], log: Log, config: Config | None = None) -> ControllerContext:
    return ControllerContext(
        colour_names=NAMES,
        colour_codes=CODES,
        office_colours=COLOR_MAPS,
        inward=1.0,
        targets=targets,
        config=config or Config(),
        rng=np.random.default_rng(0),
        recorder=Recorder(log),
    )


class Driver:
    """Feeds a controller readings step by step on simulated time."""

    def __init__(self, controller: SeedController) -> None:
        self.controller, self.k = controller, 0
        self.actions: list[tuple[float, Action]] = []

    @property
    def t(self) -> float:
        return self.k * DT

    def feed(self, reading: CameraReading, seconds: float) -> list[Action]:
        out = []
        for _ in range(round(seconds / DT)):
            action = self.controller.act(reading, self.t)
            self.actions.append((self.t, action))
            out.append(action)
            self.k += 1
        return out


# --- parts -------------------------------------------------------------------------------------------


def test_pid_is_the_seeds_formula() -> None:
    cfg = ControllerConfig()
    pid = PIDFollower(cfg)
    w1 = pid.update(300)  # error 20, integral 20 * 0.15, derivative 20 - 0
    assert w1 == pytest.approx(0.0055 * 20 + 0.001 * 3.0 + 0.017 * 20)
    w2 = pid.update(310)  # error 10, integral 4.5, derivative -10
    assert w2 == pytest.approx(0.0055 * 10 + 0.001 * 4.5 + 0.017 * -10)


def test_pid_with_no_line_steers_hard_left_without_integrating() -> None:
    pid = PIDFollower(ControllerConfig())
    w = pid.update(0)
    assert pid.integral == 0.0
    assert w == pytest.approx(0.0055 * 320 + 0.017 * 320)


def test_positive_error_turns_left_towards_a_line_on_the_left() -> None:
    pid = PIDFollower(ControllerConfig(kd=0.0, ki=0.0))
    assert pid.update(250) > 0 > PIDFollower(ControllerConfig(kd=0.0, ki=0.0)).update(400)


@pytest.mark.parametrize(
    ("rgb", "expected"),
    [((223, 223, 223), False), ((211, 250, 250), False), ((210, 250, 250), True), ((255, 255, 0), True)],
)
def test_office_when_any_channel_is_at_or_below_the_threshold(rgb: tuple[int, int, int], expected: bool) -> None:
    assert is_office(rgb, 210.0) is expected


@pytest.mark.parametrize(
    ("rgb", "expected"),
    [((72, 255, 72), 0), ((250, 180, 10), 1), ((150, 140, 250), 2), ((250, 250, 20), 3), ((255, 214.5, 0), 3)],
)
def test_nearest_colour_by_euclidean_distance(rgb: tuple[float, float, float], expected: int) -> None:
    assert nearest_colour(rgb, CODES) == expected


# --- the state machine ---------------------------------------------------------------------------------


def test_office_sequence_follows_the_seeds_timing() -> None:
    log = Log()
    controller = SeedController()
    controller.reset(context((7,), log))
    drive = Driver(controller)
    following = drive.feed(LINE, 1.0)
    assert all(a.v == 0.10 for a in following)
    t_detect = drive.t
    crossing = drive.feed(office(1), 3.0)  # rolls on 3 s at speed, no steering
    assert log.detected == [pytest.approx(t_detect)]
    assert all(a.v == 0.10 and a.w == 0.0 for a in crossing)
    stopped = drive.feed(office(1), 3.0)
    assert all(a.v == 0.0 and a.w == 0.0 for a in stopped)
    assert log.measured == []
    after = drive.feed(office(1), 1.0)  # measured at exactly 6 s, then drives on straight
    assert log.measured == [(pytest.approx(t_detect + 6.0), "orange")]
    assert all(a.v == 0.10 and a.w == 0.0 for a in after)
    assert [name for _, name in log.states] == ["following", "crossing", "measuring", "crossing"]


def test_no_second_detection_within_the_interval_and_straight_until_9_s() -> None:
    log = Log()
    controller = SeedController()
    controller.reset(context((7,), log))
    drive = Driver(controller)
    drive.feed(office(1), 7.0)
    off_line = CameraReading((223.0, 223.0, 223.0), 100)  # line far left: PID would turn hard
    straight = drive.feed(off_line, 1.9)  # up to 8.9 s after detection
    assert all(a.w == 0.0 for a in straight)
    steer = drive.feed(off_line, 0.2)
    assert steer[-1].w > 0.5
    drive.feed(office(0), 3.8)  # up to 12.9 s: a colour, but too soon to count
    assert len(log.detected) == 1
    drive.feed(office(0), 0.2)
    assert len(log.detected) == 2


def test_delivery_turns_inwards_90_degrees_and_back_then_ends() -> None:
    log = Log()
    controller = SeedController(planner=lambda ctx: LoopPlanner(0.0))  # deliver at the first office
    controller.reset(context((10,), log))  # after one yellow, offices 0, 3, 10 tie; ties go to 10
    drive = Driver(controller)
    drive.feed(office(3), 6.0)
    first = drive.feed(office(3), DT)[0]
    assert first.deliver is not None
    assert first.deliver.target == 10
    turn_in = [first, *drive.feed(office(3), 6.0 - DT)]
    turn_back = drive.feed(office(3), 6.0)
    assert sum(a.w for a in turn_in) * DT == pytest.approx(math.pi / 2)
    assert sum(a.w for a in turn_back) * DT == pytest.approx(-math.pi / 2)
    assert all(a.v == 0.0 for a in turn_in + turn_back)
    end = drive.feed(office(3), DT)[0]
    assert end.done
    assert [name for _, name in log.states][-2:] == ["delivering", "done"]


def test_delivery_turn_goes_to_the_doors_side() -> None:
    log = Log()
    controller = SeedController(planner=lambda ctx: LoopPlanner(0.0))
    ctx = context((10,), log)
    controller.reset(ControllerContext(**{**ctx.__dict__, "inward": -1.0}))
    drive = Driver(controller)
    drive.feed(office(3), 6.0)
    assert drive.feed(office(3), DT)[0].w == pytest.approx(-math.pi / 12)


def test_delivery_shifts_the_detection_windows_by_the_manoeuvre() -> None:
    log = Log()
    controller = SeedController(planner=lambda ctx: LoopPlanner(0.0))
    controller.reset(context((10, 9), log))
    drive = Driver(controller)
    drive.feed(office(3), 18.0)  # detect at 0, measure at 6, turn 6 + 6
    assert len(log.detected) == 1
    drive.feed(office(3), 6.9)  # colour until 24.9 s: within 13 + 12 s
    assert len(log.detected) == 1
    drive.feed(office(3), 0.2)
    assert len(log.detected) == 2


def test_parts_can_be_replaced_by_subclassing() -> None:
    class Eager(SeedController):
        def make_planner(self, ctx: ControllerContext) -> LoopPlanner:
            return LoopPlanner(0.25)

    log = Log()
    controller = Eager()
    controller.reset(context((8,), log))
    drive = Driver(controller)
    drive.feed(office(1), 6.0 + DT)  # orange: offices 1, 4, 8 tie at 0.297 >= 0.25; ties go to 8
    assert any(a.deliver is not None and a.deliver.target == 8 for _, a in drive.actions)


def test_a_delivery_pause_holds_still_between_the_turns() -> None:
    log = Log()
    controller = SeedController(planner=lambda ctx: LoopPlanner(0.0))
    controller.reset(context((10,), log, Config(controller=ControllerConfig(deliver_pause=2.0))))
    drive = Driver(controller)
    drive.feed(office(3), 6.0 + 6.0)  # detect, measure at 6 s, turn in until 12 s
    pause = drive.feed(office(3), 2.0)
    assert all(a.v == 0.0 and a.w == 0.0 for a in pause)
    back = drive.feed(office(3), 6.0)
    assert sum(a.w for a in back) * DT == pytest.approx(-math.pi / 2)
    assert drive.feed(office(3), DT)[0].done


# --- the widened contracts: directions, decisions, phases ---------------------------------------------


def test_the_doors_side_flips_with_the_direction_of_travel() -> None:
    ctx = context((1,), Log())
    assert (ctx.inward_for(Direction.FORWARD), ctx.inward_for(Direction.BACK)) == (1.0, -1.0)
    right = ControllerContext(**{**ctx.__dict__, "inward": -1.0})
    assert (right.inward_for(Direction.FORWARD), right.inward_for(Direction.BACK)) == (-1.0, 1.0)


class _Answer:
    def __init__(self, answer: object) -> None:
        self.answer = answer

    def decide(self, situation: Situation) -> object:
        return self.answer


@pytest.mark.parametrize(
    ("answer", "error", "message"),
    [
        (
            7,
            ContractError,
            r"planner _Answer: decide\(situation at t=6.0\d\) returned 7; "
            r"expected a Decision: Decision.deliver\(target\)",
        ),
        (None, ContractError, r"planner _Answer: decide\(.*\) returned None; expected a Decision"),
        (Decision(DecisionKind.DELIVER), ContractError, "expected a Decision"),
        (  # a target delivered already, or never one: it would be delivered at every office again
            Decision.deliver(3),
            ContractError,
            r"planner _Answer: .* returned .*target=3\); "
            r"expected a delivery for a pending target \(situation\.pending: 10\)",
        ),
    ],
)
def test_a_planner_answer_the_seed_cannot_carry_out_is_refused(
    answer: object, error: type[Exception], message: str
) -> None:
    controller = SeedController(planner=lambda ctx: _Answer(answer))  # type: ignore[arg-type,return-value]
    controller.reset(context((10,), Log()))
    drive = Driver(controller)
    drive.feed(office(3), 6.0)
    with pytest.raises(error, match=message):
        drive.feed(office(3), DT)


def test_the_planner_is_told_the_situation_at_each_measured_office() -> None:
    seen: list[Situation] = []

    class Watch:
        def decide(self, situation: Situation) -> Decision:
            seen.append(situation)
            return Decision.drive_on()

    controller = SeedController(planner=lambda ctx: Watch())
    controller.reset(context((10, 9), Log()))
    drive = Driver(controller)
    drive.feed(office(3), 6.0 + DT)
    (situation,) = seen
    assert situation.direction is Direction.FORWARD
    assert situation.pending == {10, 9}
    assert situation.colour == 3
    assert situation.t == pytest.approx(6.0)
    assert situation.belief.sum() == pytest.approx(1.0)


def test_phases_share_the_state_names_the_log_has_always_shown() -> None:
    assert [p.state for p in Phase] == [
        "following", "crossing", "crossing", "measuring", "measuring",
        "delivering", "delivering", "delivering", "turning", "done",
    ]  # fmt: skip


class _Script:
    """A planner that answers from a list, then drives on."""

    def __init__(self, *answers: Decision) -> None:
        self.answers, self.seen = list(answers), []

    def decide(self, situation: Situation) -> Decision:
        self.seen.append(situation)
        return self.answers.pop(0) if self.answers else Decision.drive_on()


def test_a_u_turn_rotates_pi_in_place_and_flips_the_direction() -> None:
    log = Log()
    script = _Script(Decision.turn_around())
    controller = SeedController(planner=lambda ctx: script)
    controller.reset(context((10,), log))
    drive = Driver(controller)
    drive.feed(office(3), 6.0)
    turn = drive.feed(office(3), 4.0)  # from the measurement at 6 s: pi at pi/4 rad/s
    assert all(a.v == 0.0 for a in turn)
    assert sum(a.w for a in turn) * DT == pytest.approx(math.pi)
    assert controller.direction is Direction.FORWARD
    drive.feed(office(3), DT)
    assert controller.direction is Direction.BACK
    assert log.turns == [(pytest.approx(10.0), Direction.BACK)]
    leaving = drive.feed(office(3), 2.9)  # still on the patch: straight on, not detected again
    assert all(a.v == 0.10 and a.w == 0.0 for a in leaving)
    assert len(log.detected) == 1  # the office turned on is not counted again as it is left
    assert [name for _, name in log.states][-2:] == ["turning", "crossing"]


def test_after_a_u_turn_the_next_office_is_measured_with_the_back_model_and_delivered_towards_the_doors() -> None:
    log = Log()
    script = _Script(Decision.turn_around(), Decision.deliver(10))
    controller = SeedController(planner=lambda ctx: script)
    controller.reset(context((10,), log))
    drive = Driver(controller)
    drive.feed(office(3), 6.0 + DT)  # measured yellow; turn
    drive.feed(office(3), 4.0)
    drive.feed(LINE, 12.0)  # off the patch, following, detection allowed again
    drive.feed(office(2), 6.0)  # the office behind: detected, rolled into, measured purple
    first = drive.feed(office(2), DT)[0]
    assert first.deliver is not None
    assert first.w == pytest.approx(-math.pi / 12)  # doors on the left going forward: on the right going back
    second = script.seen[1]
    assert second.direction is Direction.BACK
    by_hand = np.full(11, 1 / 11)
    for move, colour in (("forward", 3), ("back", 2)):
        by_hand = update(
            predict(by_hand, getattr(Config().localizer, move)), likelihood(np.asarray(COLOR_MAPS), colour, 0.88, 4)
        )
    assert second.belief == pytest.approx(by_hand)
