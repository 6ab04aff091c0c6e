"""Noise presets and noise files."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from mailsim.cli.common import cli_message
from mailsim.config import Config, apply_settings, config_keys, get_value, parse_setting
from mailsim.control.seed import SeedController
from mailsim.episode import run_episode
from mailsim.errors import ConfigError
from mailsim.presets import NOISE_KEYS, PRESETS, noise_settings
from mailsim.sim import World


def test_every_preset_sets_every_noise_key() -> None:
    for name in PRESETS:
        keys = [s.key for s in noise_settings(name)]
        assert [key for key in keys if key in NOISE_KEYS] == list(NOISE_KEYS)
        # the course's Gazebo clock comes with its noise; no other preset sets anything else
        assert [key for key in keys if key not in NOISE_KEYS] == (["ros.clock"] if name == "course2020" else [])
    none = apply_settings(Config(), noise_settings("none"))
    assert all(get_value(none, key) == 0.0 for key in NOISE_KEYS)
    default = apply_settings(apply_settings(Config(), noise_settings("harsh")), noise_settings("default"))
    assert all(get_value(default, key) == config_keys()[key].default for key in NOISE_KEYS)


def test_a_noise_file_is_a_config_fragment(write_map: Callable[..., Path]) -> None:
    path = write_map("camera:\n  rgb_noise: 7\ncontroller: {confidence: 0.8}\n", "noise.yaml")
    config = apply_settings(Config(), noise_settings(str(path)))
    assert config.camera.rgb_noise == 7.0
    assert config.controller.confidence == 0.8


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "camera:\n  rgb_nois: 7\n",
            "{p}:2: camera.rgb_nois: unknown key 'camera.rgb_nois'. Did you mean 'camera.rgb_noise'?",
        ),
        ("camera:\n  rgb_noise: -1\n", "{p}:2: camera.rgb_noise: expected a number >= 0; got -1"),
        ("- 1\n", "{p}:1: expected a mapping of config sections, e.g. camera: {{rgb_noise: 5}}"),
    ],
)
def test_bad_noise_files(write_map: Callable[..., Path], text: str, message: str) -> None:
    path = write_map(text, "noise.yaml")
    with pytest.raises(ConfigError) as info:
        noise_settings(str(path))
    assert cli_message(info.value) == message.format(p=path)


def _measured_right(world: World, preset: str, episodes: int) -> tuple[float, float]:
    # 500 s is two laps: enough to deliver from any start unless something has gone wrong.
    config = apply_settings(
        world.config(), [*noise_settings(preset), parse_setting("start.at=random"), parse_setting("sim.max_time=500")]
    )
    results = [
        run_episode(world, config, [7, 9, 0], s, SeedController(), record_trajectory=False) for s in range(episodes)
    ]
    measured = [e for r in results for e in r.measurements]
    return sum(r.measurements_correct for r in results) / len(measured), sum(r.success for r in results) / episodes


def test_the_seed_preset_measures_about_90_percent_right(galbraith: World) -> None:
    # 12 episodes measure about 300 colours: at 90% right, 0.85-0.95 is three standard errors either side.
    right, _ = _measured_right(galbraith, "seed", 12)
    assert 0.85 <= right <= 0.95


def test_the_harsh_preset_makes_the_seed_controller_fail_often(galbraith: World) -> None:
    _, harsh = _measured_right(galbraith, "harsh", 10)
    _, default = _measured_right(galbraith, "default", 5)
    assert harsh <= 0.75 < default
