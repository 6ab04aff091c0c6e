"""Turning around on the real map, the shipped planners' decisions, and targets drawn from the seed."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from support import GALBRAITH, CliResult

from mailsim.config import apply_settings, parse_setting
from mailsim.control.seed import SeedController
from mailsim.episode import Episode, run_episode
from mailsim.layers import layered_settings
from mailsim.localize import BayesLocalizer, likelihood, predict, update
from mailsim.messages import Decision, Direction
from mailsim.plan import ExpectedPlanner, LikelyPlanner, Planner, PlanningContext, Situation
from mailsim.plan.expected import WaryExpectedPlanner
from mailsim.sim import World
from mailsim.task import RandomTargets

Cli = Callable[..., CliResult]


class TurnOnce:
    """Turn around at the first office measured, then drive on (deliver nothing)."""

    def __init__(self) -> None:
        self.turned = False

    def decide(self, situation: Situation) -> Decision:
        if not self.turned:
            self.turned = True
            return Decision.turn_around()
        return Decision.drive_on()


def test_after_turning_on_office_k_the_next_office_measured_is_k_minus_1(galbraith: World) -> None:
    config = apply_settings(galbraith.config(), [parse_setting("start.at=2.5"), parse_setting("sim.max_time=60")])
    result = run_episode(galbraith, config, [7], 0, SeedController(planner=lambda ctx: TurnOnce()))
    measured = result.measurements
    assert [e.data["true_office"] for e in measured[:3]] == [3, 2, 1]  # then on backwards: 1, not 3 again
    assert [e.data["direction"] for e in result.events if e.kind == "turned"] == ["back"]
    colours = np.asarray(galbraith.spec.office_colours)
    belief = np.full(11, 1 / 11)
    for move, event in zip(("forward", "back", "back"), measured[:3], strict=True):
        colour = galbraith.spec.colour_names.index(event.data["colour"])
        belief = update(predict(belief, getattr(config.localizer, move)), likelihood(colours, colour, 0.88, 4))
        assert event.data["belief"] == pytest.approx(belief.tolist(), abs=1e-15)


def _situation(office: int, p: float, pending: set[int], direction: Direction = Direction.FORWARD) -> Situation:
    belief = np.full(11, (1 - p) / 10)
    belief[office] = p
    return Situation(belief, pending, direction, t=0.0, colour=0)


@pytest.mark.parametrize("planner", [LikelyPlanner, ExpectedPlanner], ids=["likely", "expected"])
def test_a_confident_planner_turns_for_a_target_just_behind_and_drives_on_for_one_ahead(
    galbraith: World, planner: type
) -> None:
    ctx = Episode(galbraith, galbraith.config(), [1], seed=0).context
    assert planner(ctx).decide(_situation(2, 0.99, {1})) == Decision.turn_around()
    assert planner(ctx).decide(_situation(2, 0.99, {3})) == Decision.drive_on()
    assert planner(ctx).decide(_situation(2, 0.99, {3}, Direction.BACK)) == Decision.turn_around()
    assert planner(ctx).decide(_situation(2, 0.99, {2, 5})) == Decision.deliver(2)


def _ask(
    planner: Planner, ctx: PlanningContext, readings: list[tuple[Direction, str]], pending: set[int]
) -> list[Decision]:
    """The planner's decisions at offices measured in ``readings``, beliefs from the seed's localizer."""
    localizer = BayesLocalizer(ctx.config.localizer, ctx.office_colours, len(ctx.colour_names))
    decisions = []
    for t, (direction, name) in enumerate(readings):
        colour = ctx.colour_names.index(name)
        belief = localizer.step(direction.value, colour)
        decisions.append(planner.decide(Situation(belief, pending, direction, float(t), colour)))
    return decisions


def test_after_a_turn_offices_measured_again_do_not_confirm_a_belief_on_their_own(galbraith: World) -> None:
    # Offices 2, 3, 4 (green, yellow, orange) with orange misread as yellow: green, yellow, yellow is
    # offices 9, 10, 0 to the localizer (belief 0.86 in office 0), so for target 8 the planner turns.
    # Back over offices 3 and 2 the same colours raise that belief to 0.94 and office 1 (orange, as
    # office 8 is) keeps it there: none of them tells the two places apart.
    out, back = Direction.FORWARD, Direction.BACK
    misread = [(out, "green"), (out, "yellow"), (out, "yellow"), (back, "yellow"), (back, "green"), (back, "orange")]
    confirmed = [*misread, (back, "purple"), (out, "orange")]
    ahead = [(out, "green"), (out, "yellow"), (out, "yellow"), (out, "orange"), (out, "green")]
    # With mailsim's default noise the camera mistakes no colour: expected goes by the localizer alone.
    ctx = Episode(galbraith, galbraith.config(), [8], seed=0).context
    assert _ask(ExpectedPlanner(ctx), ctx, misread, {8})[-1] == Decision.deliver(8)
    seed = Episode(galbraith, galbraith.config(layered_settings(noise="seed")), [8], seed=0).context
    for planner, at in [(ExpectedPlanner, seed), (WaryExpectedPlanner, ctx), (WaryExpectedPlanner, seed)]:
        # The seed preset's patch light mistakes yellow for orange (expected's second opinion); the wary
        # planner allows an outlier of any colour, whatever the noise.
        decisions = _ask(planner(at), at, misread, {8})
        assert decisions[2] == Decision.turn_around()
        assert Decision.deliver(8) not in decisions[3:]
        # An office not measured before that agrees (office 7, purple, behind office 8) confirms it.
        assert _ask(planner(at), at, confirmed, {8})[-1] == Decision.deliver(8)
        # Without a turn the localizer's belief decides, as the loop rule's does.
        assert _ask(planner(at), at, ahead, {2})[-1] == Decision.deliver(2)


def test_the_likely_planner_drives_on_until_it_is_sure(galbraith: World) -> None:
    ctx = Episode(galbraith, galbraith.config(), [1], seed=0).context
    assert LikelyPlanner(ctx).decide(_situation(2, 0.9, {1})) == Decision.drive_on()
    assert LikelyPlanner(ctx).decide(_situation(1, 0.9, {1})) == Decision.drive_on()


def test_turning_around_for_the_target_behind_delivers_sooner(cli: Cli) -> None:
    args = ["--map", GALBRAITH, "--deliver", "1", "--start", "2.5", "--seed", "3", "--json", "-q"]
    loop = json.loads(cli("run", *args).out)
    expected = json.loads(cli("run", *args, "--planner", "expected").out)
    assert loop["success"]
    assert expected["success"]
    assert [d["office"] for d in expected["deliveries"]] == [1]
    assert any(e["kind"] == "turned" for e in expected["events"])
    assert not any(e["kind"] == "turned" for e in loop["events"])
    assert expected["sim_time_s"] < 0.75 * loop["sim_time_s"]
    assert expected["config"]["controller"]["planner"] == "expected"


def test_random_targets_are_drawn_from_the_episodes_seed(galbraith: World, cli: Cli) -> None:
    first = json.loads(cli("run", "--map", GALBRAITH, "--deliver", "random:3", "--seed", "5", "--json", "-q").out)
    again = json.loads(cli("run", "--map", GALBRAITH, "--deliver", "random:3", "--seed", "5", "--json", "-q").out)
    other = json.loads(cli("run", "--map", GALBRAITH, "--deliver", "random:3", "--seed", "6", "--json", "-q").out)
    assert first["targets"] == again["targets"] != other["targets"]
    assert len(set(first["targets"])) == 3
    assert all(0 <= t < 11 for t in first["targets"])
    # The draw has a stream of its own: the rest of the episode is the one with those targets given.
    given = run_episode(galbraith, galbraith.config(), first["targets"], 5, SeedController())
    drawn = run_episode(galbraith, galbraith.config(), RandomTargets(3), 5, SeedController())
    assert given.to_json()["events"] == drawn.to_json()["events"]


def test_a_sweep_over_random_targets_records_them(cli: Cli, tmp_path: Path) -> None:
    out = tmp_path / "t.jsonl"
    args = ["--deliver", "random:2", "--episodes", "3", "--seed", "2", "--vary", "controller.planner=loop,expected"]
    assert cli("sweep", "--map", GALBRAITH, *args, "--max-time", "300", "--workers", "1", "--out", out, "-q").code == 0
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert [r["controller.planner"] for r in rows] == ["loop"] * 3 + ["expected"] * 3
    assert all(len(r["targets"].split()) == 2 for r in rows)
    replay = json.loads(
        cli("run", "--map", GALBRAITH, "--deliver", "random:2", "--start", "random", "--max-time", "300",
            "--seed", str(rows[4]["seed"]), "--planner", "expected", "--json", "-q").out
    )  # fmt: skip
    assert " ".join(map(str, replay["targets"])) == rows[4]["targets"]
    assert replay["outcome"] == rows[4]["outcome"]
    assert replay["sim_time_s"] == rows[4]["sim_time_s"]
