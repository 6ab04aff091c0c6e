"""The config tree: keys, kinds, layering and the messages for bad settings."""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any

import pytest

from mailsim.cli.common import cli_message
from mailsim.config import (
    Config,
    Setting,
    apply_settings,
    config_keys,
    flatten,
    get_value,
    parse_setting,
    to_dict,
)
from mailsim.errors import ConfigError


def test_defaults_are_the_seed_reports_constants() -> None:
    c = Config()
    assert (c.controller.speed, c.controller.kp, c.controller.ki, c.controller.kd) == (0.10, 0.0055, 0.001, 0.017)
    assert (c.controller.integral_weight, c.controller.office_threshold) == (0.15, 210.0)
    assert (c.controller.straight_time, c.controller.detect_interval) == (9.0, 13.0)
    assert (c.controller.roll_time, c.controller.measure_time, c.controller.turn_time) == (3.0, 3.0, 6.0)
    assert c.controller.turn_rate == math.pi / 12
    assert c.controller.confidence == 0.92
    assert c.localizer.p_correct == 0.88
    assert (c.localizer.forward, c.localizer.stay, c.localizer.back) == (
        (0.0, 0.05, 0.95),
        (0.05, 0.90, 0.05),
        (0.85, 0.10, 0.05),
    )
    assert (c.robot.max_speed, c.robot.max_turn) == (0.26, 1.82)
    assert c.sim.dt == 0.02


CANDIDATES: tuple[Any, ...] = (0.5, 0.25, 0.002, 1.0, 3.0, "random", (0.1, 0.2, 0.7), sys.executable, "gazebo")


def test_every_key_can_be_set_and_read_back_alone() -> None:
    keys = config_keys()
    assert len(keys) > 30
    for key, info in keys.items():
        assert info.doc, key
        # A valid value other than the default, found from the key's own kind.
        value = next(v for v in CANDIDATES if _valid(info.kind, v) and info.kind.parse(v) != info.default)
        config = apply_settings(Config(), [Setting(key, value, "test")])
        assert get_value(config, key) == info.kind.parse(value), key
        others = [k for k in keys if k != key]
        assert [get_value(config, k) for k in others] == [get_value(Config(), k) for k in others], key


def _valid(kind: Any, value: Any) -> bool:
    try:
        kind.parse(value)
    except (ValueError, TypeError):
        return False
    return True


@pytest.mark.parametrize(
    ("text", "key", "value"),
    [
        ("camera.rgb_noise=5", "camera.rgb_noise", 5.0),
        ("camera.rgb_noise=1e-3", "camera.rgb_noise", 0.001),
        ("start.at=random", "start.at", "random"),
        ("start.at=3.5", "start.at", 3.5),
        ("localizer.forward=0,0.1,0.9", "localizer.forward", (0.0, 0.1, 0.9)),
        ("localizer.forward=[0.05, 0.05, 0.9]", "localizer.forward", (0.05, 0.05, 0.9)),
        ("robot.max_accel=null", "robot.max_accel", None),
        ("robot.max_accel=0.5", "robot.max_accel", 0.5),
        (" controller.confidence = 0.8", "controller.confidence", 0.8),
    ],
)
def test_settings_are_read_and_typed(text: str, key: str, value: Any) -> None:
    config = apply_settings(Config(), [parse_setting(text)])
    assert get_value(config, key) == value


def test_later_settings_win_and_others_are_kept() -> None:
    config = apply_settings(
        Config(),
        [
            parse_setting("camera.rgb_noise=5"),
            parse_setting("camera.line_noise=3"),
            parse_setting("camera.rgb_noise=7"),
        ],
    )
    assert (config.camera.rgb_noise, config.camera.line_noise) == (7.0, 3.0)
    assert config.camera.ahead == Config().camera.ahead
    assert Config().camera.rgb_noise == 2.0  # the defaults are untouched


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "camera.rgb_nois=3",
            "--set: camera.rgb_nois: unknown key 'camera.rgb_nois'. Did you mean 'camera.rgb_noise'?",
        ),
        (
            "camera.exposure=3",
            "--set: camera.exposure: unknown key 'camera.exposure'. Keys of 'camera': camera.ahead, camera.width, "
            "camera.length, camera.rgb_noise, camera.line_noise, camera.line_dropout, camera.gain_noise, "
            "camera.patch_noise.",
        ),
        (
            "lens.zoom=3",
            "--set: lens.zoom: unknown key 'lens.zoom'. "
            "Sections: camera, controller, localizer, motion, robot, ros, sim, start.",
        ),
        ("camera.rgb_noise=-1", "--set: camera.rgb_noise: expected a number >= 0; got -1"),
        ("camera.rgb_noise=true", "--set: camera.rgb_noise: expected a number >= 0; got True"),
        ("camera.rgb_noise=.inf", "--set: camera.rgb_noise: expected a number >= 0; got inf"),
        ("camera.line_dropout=1.5", "--set: camera.line_dropout: expected a number >= 0 and <= 1; got 1.5"),
        ("sim.dt=0", "--set: sim.dt: expected a number >= 0.001 and <= 0.1; got 0"),
        (
            "localizer.forward=0.5,0.5",
            "--set: localizer.forward: expected three probabilities (previous, same, next) "
            "that sum to 1, e.g. 0,0.05,0.95; got '0.5,0.5'",
        ),
        (
            "localizer.forward=0.5,0.5,0.5",
            "--set: localizer.forward: expected three probabilities (previous, same, next) "
            "that sum to 1, e.g. 0,0.05,0.95; got '0.5,0.5,0.5'",
        ),
        (
            "start.at=middle",
            "--set: start.at: expected a position >= 0 in office units, 'random' or 'between'; got 'middle'",
        ),
        ("robot.max_speed=null", "--set: robot.max_speed: expected a number > 0; got null"),
        ("camera.rgb_noise", "--set camera.rgb_noise: expected KEY=VALUE, e.g. camera.rgb_noise=5"),
    ],
)
def test_bad_settings_say_what_was_expected(text: str, message: str) -> None:
    with pytest.raises(ConfigError) as info:
        apply_settings(Config(), [parse_setting(text)])
    assert cli_message(info.value) == message


def test_errors_name_where_a_setting_was_written() -> None:
    setting = Setting("camera.rgb_noise", -1, "galbraith.yaml:52", "defaults.camera.rgb_noise")
    with pytest.raises(ConfigError, match=r"^galbraith\.yaml:52: defaults\.camera\.rgb_noise: expected"):
        apply_settings(Config(), [setting])


def test_flatten_and_to_dict() -> None:
    assert list(flatten({"camera": {"rgb_noise": 5, "line_noise": 1}, "sim": {"dt": 0.01}})) == [
        ("camera.rgb_noise", 5),
        ("camera.line_noise", 1),
        ("sim.dt", 0.01),
    ]
    tree = to_dict(Config())
    assert tree["localizer"]["forward"] == [0.0, 0.05, 0.95]
    assert set(tree) == {"sim", "robot", "camera", "motion", "start", "localizer", "controller", "ros"}


def test_an_interpreter_to_run_ros_nodes_is_checked_where_it_is_given(tmp_path: Path) -> None:
    script = tmp_path / "python"
    script.write_text("#!/bin/sh\n", encoding="utf-8")  # not executable
    expected = "expected 'current' or the path of an executable Python interpreter"
    for value, why in [
        (str(tmp_path / "missing"), "no such interpreter"),
        (str(tmp_path), "not an executable file"),
        (str(script), "not an executable file"),
        ("no-such-python-here", "no such interpreter on PATH"),
    ]:
        with pytest.raises(ConfigError) as caught:
            apply_settings(Config(), [Setting("ros.python", value, "test")])
        assert str(caught.value) == f"test: ros.python: {why}: {value!r}; {expected}"
    script.chmod(0o755)
    assert apply_settings(Config(), [Setting("ros.python", str(script), "test")]).ros.python == str(script)
