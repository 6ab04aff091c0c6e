"""Every registered controller on every shipped map: deterministic, beliefs that sum to one."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from support import ROOT, SMALL_MAP

from mailsim.config import apply_settings, parse_setting
from mailsim.control.registry import available, load_controller
from mailsim.episode import EpisodeResult, run_episode
from mailsim.sim import World

MAPS = sorted((ROOT / "maps").glob("*.yaml"))
CONTROLLERS = [
    *sorted(available()),
    f"{ROOT / 'examples' / 'eager_planner.py'}:EagerController",
    f"{ROOT / 'examples' / 'bang_bang.py'}:make",
]


@pytest.fixture(scope="module", params=[*MAPS, "small"], ids=[*(p.stem for p in MAPS), "small"])
def world(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> World:
    if request.param == "small":  # a second loop: another size, colours and number of offices
        path = tmp_path_factory.mktemp("maps") / "small.yaml"
        path.write_text(SMALL_MAP, encoding="utf-8")
        return World.load(path)
    source: Path = request.param
    return World.load(source)


def _run(world: World, name: str, seed: int) -> EpisodeResult:
    config = apply_settings(world.config(), [parse_setting("start.at=random"), parse_setting("sim.max_time=120")])
    targets = [len(world.spec.offices) - 1, 0]
    return run_episode(world, config, targets, seed, load_controller(name)(), controller_name=name)


def _comparable(result: EpisodeResult) -> dict[str, Any]:
    data = result.to_json()
    del data["wall_time_s"]
    return data


@pytest.mark.parametrize("name", CONTROLLERS, ids=lambda n: n.rsplit("/", 1)[-1])
def test_same_seed_same_episode(world: World, name: str) -> None:
    a, b = _run(world, name, 3), _run(world, name, 3)
    assert _comparable(a) == _comparable(b)
    assert (a.trajectory == b.trajectory).all()


@pytest.mark.parametrize("name", CONTROLLERS, ids=lambda n: n.rsplit("/", 1)[-1])
def test_beliefs_are_distributions_over_the_maps_offices(world: World, name: str) -> None:
    result = _run(world, name, 4)
    measured = result.measurements
    assert measured, "the controller measured no office in two minutes"
    for event in measured:
        belief = event.data["belief"]
        assert len(belief) == len(world.spec.offices)
        assert sum(belief) == pytest.approx(1.0)
        assert min(belief) >= 0.0
