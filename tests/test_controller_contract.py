"""The controller contract, checked where it is crossed: each broken rule is a ContractError naming the
controller, the call and what was expected; the command line reports it in one line with exit status 3."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from support import GALBRAITH, CliResult

from mailsim.config import apply_settings, parse_setting
from mailsim.control.base import ControllerContext
from mailsim.episode import Episode, run_episode
from mailsim.errors import ContractError, ControllerError
from mailsim.messages import Action, CameraReading, Delivery
from mailsim.sim import World


class Answers:
    """Answers every step with ``answer`` (made from the context), after ``after`` steps of standing still."""

    def __init__(self, answer: Callable[[ControllerContext], object], after: int = 3) -> None:
        self.answer, self.after = answer, after

    def reset(self, ctx: ControllerContext) -> None:
        self.ctx, self.steps = ctx, 0

    def act(self, reading: CameraReading, t: float) -> Action:
        self.steps += 1
        return self.answer(self.ctx) if self.steps > self.after else Action(0.0, 0.0)  # type: ignore[return-value]


class Measures:
    """Reports a measurement with ``colour`` at its first step."""

    def __init__(self, colour: object, belief_len: int | None = None) -> None:
        self.colour, self.belief_len = colour, belief_len

    def reset(self, ctx: ControllerContext) -> None:
        self.ctx = ctx

    def act(self, reading: CameraReading, t: float) -> Action:
        n = self.belief_len or len(self.ctx.office_colours)
        self.ctx.recorder.measured(t, self.colour, reading.rgb, np.full(n, 1 / n))  # type: ignore[arg-type]
        return Action(0.0, 0.0, done=True)


@pytest.mark.parametrize(
    ("controller", "message"),
    [
        (
            Answers(lambda ctx: (0.1, 0.0)),
            r"controller 'mine': act\(reading, t=0.06\) returned tuple \(0.1, 0.0\); "
            r"expected an Action\(v, w, deliver=None, done=False\) from mailsim.messages",
        ),
        (Answers(lambda ctx: None), r"act\(reading, t=0.06\) returned NoneType None; expected an Action"),
        (
            Answers(lambda ctx: Action(float("nan"), 0.0)),
            r"act\(reading, t=0.06\) returned v=nan, w=0.0; expected finite numbers",
        ),
        (Answers(lambda ctx: Action("fast", 0.0)), r"returned v='fast', w=0.0; expected finite numbers"),  # type: ignore[arg-type]
        (
            Answers(lambda ctx: Action(0.0, 0.0, (7, 7, 1.0))),  # type: ignore[arg-type]
            r"returned deliver=\(7, 7, 1.0\); expected deliver=Delivery\(target, believed, confidence\)",
        ),
        (
            Answers(lambda ctx: Action(0.0, 0.0, Delivery(11, 11, 1.0))),
            r"act\(reading, t=0.06\) delivered for office 11; expected an office id of galbraith, 0-10",
        ),
        (
            Measures(1),
            r"controller 'mine': recorder.measured\(t=0.00, colour=1, ...\) got a colour that is not the map's "
            r"\(palette index 1 is 'orange'\); expected a colour name, one of green, orange, purple, yellow: "
            r"ctx.colour_names\[index\]",
        ),
        (Measures("pink"), r"colour='pink'.*expected a colour name"),
        (Measures("green", belief_len=3), r"got 3 probabilities; expected one per office, 11, in map order"),
    ],
    ids=["tuple", "none", "nan", "str-speed", "tuple-delivery", "no-such-office", "index", "unknown", "belief"],
)
def test_a_broken_contract_names_the_controller_the_call_and_what_was_expected(
    galbraith: World, controller: object, message: str
) -> None:
    with pytest.raises(ContractError, match=message) as caught:
        run_episode(galbraith, galbraith.config(), [7], 0, controller, controller_name="mine")  # type: ignore[arg-type]
    assert isinstance(caught.value, ControllerError)


def test_an_action_given_from_outside_is_checked_too(galbraith: World) -> None:
    with Episode(galbraith, galbraith.config(), [7], 0) as episode:
        episode.step(Action(0.1, 0.0))
        with pytest.raises(ContractError, match=r"Episode.step: the action\(reading, t=0.02\) returned tuple"):
            episode.step((0.1, 0.0))  # type: ignore[arg-type]


def test_numpy_numbers_keep_the_contract(galbraith: World) -> None:
    config = apply_settings(galbraith.config(), [parse_setting("start.at=1")])
    action = Action(np.float32(0.0), np.float64(0.0), Delivery(np.int64(1), 1, 1.0), done=False)  # type: ignore[arg-type]
    result = run_episode(galbraith, config, [1], 0, Answers(lambda ctx: action._replace(done=True), after=0))
    assert result.success


def test_a_delivery_that_leaves_its_target_to_the_scoring_keeps_the_contract(galbraith: World) -> None:
    config = apply_settings(galbraith.config(), [parse_setting("start.at=1")])
    action = Action(0.0, 0.0, Delivery(None, None, None), done=True)  # a ROS node's manoeuvre is scored so
    result = run_episode(galbraith, config, [1, 7], 0, Answers(lambda ctx: action, after=0))
    assert [(d.target, d.office, d.correct) for d in result.deliveries] == [(1, 1, True)]


def test_the_command_line_reports_a_broken_contract_in_one_line_with_status_3(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    mine = tmp_path / "tuple_controller.py"
    mine.write_text(
        "class Tuple:\n    def reset(self, ctx):\n        pass\n"
        "    def act(self, reading, t):\n        return (0.1, 0)\n"
    )
    result = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--controller", f"{mine}:Tuple", "-q")
    assert result.code == 3
    (line,) = result.err.strip().splitlines()
    assert line.startswith(f"mailsim: error: controller '{mine}:Tuple': act(reading, t=0.00) returned tuple (0.1, 0)")
    assert line.endswith("(exit status 3)")
    assert result.out == ""
