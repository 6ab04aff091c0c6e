"""Named noise presets, and noise files, for ``--noise NAME|FILE``.

A preset is a list of settings of the noise keys, applied after a map's defaults and before ``--set``:

- ``none``: a perfect robot: every noise source off.
- ``default``: mailsim's defaults (small frame noise on both camera topics and on the wheels).
- ``seed``: the default noise plus visit-to-visit light on the office patches, tuned so the robot
  measures about 90% of colours right, as the seed report found ("around 90% of the time").
- ``harsh``: every source on, at levels where the seed's controller fails most episodes (5 of 20
  succeeded from random starts on Galbraith).
- ``course2020``: the default noise with the course's 2020 Gazebo camera node's N(0, 3) on each channel of
  the mean colour, every frame, and ROS time as Gazebo's clock (``ros.clock: gazebo``): the conditions the
  report's node was written under.

A FILE is a YAML config fragment (``camera: {rgb_noise: 5}``) applied the same way; it may set any key.
"""

from __future__ import annotations

from pathlib import Path

from mailsim.config import Config, Setting, apply_settings, config_keys, flatten
from mailsim.errors import ConfigError, did_you_mean, param
from mailsim.source import KeyPath, format_path, load_yaml

__all__ = ["NOISE_KEYS", "PRESETS", "noise_settings"]

NOISE_KEYS = (
    "camera.rgb_noise",
    "camera.line_noise",
    "camera.line_dropout",
    "camera.gain_noise",
    "camera.patch_noise",
    "motion.speed_noise",
    "motion.turn_noise",
    "motion.speed_bias",
    "motion.turn_bias",
    "start.offset_noise",
    "start.heading_noise",
)

_DEFAULTS = {key: config_keys()[key].default for key in NOISE_KEYS}

PRESETS: dict[str, dict[str, float | str]] = {
    "none": dict.fromkeys(NOISE_KEYS, 0.0),
    "default": dict(_DEFAULTS),
    "seed": {**_DEFAULTS, "camera.patch_noise": 30.0},
    # The 2020 camera node added numpy's normal(0, 3) to each channel of the mean colour of every frame; the
    # course ran in Gazebo, whose clock is ROS time.
    "course2020": {**_DEFAULTS, "camera.rgb_noise": 3.0, "ros.clock": "gazebo"},
    "harsh": {
        "camera.rgb_noise": 3.0,
        "camera.line_noise": 4.0,
        "camera.line_dropout": 0.05,
        "camera.gain_noise": 0.02,
        "camera.patch_noise": 45.0,
        "motion.speed_noise": 0.05,
        "motion.turn_noise": 0.05,
        "motion.speed_bias": 0.05,
        "motion.turn_bias": 0.05,
        "start.offset_noise": 0.02,
        "start.heading_noise": 0.05,
    },
}


def noise_settings(spec: str) -> list[Setting]:
    """The settings of preset ``spec``, or of the YAML config fragment at path ``spec``."""
    if spec in PRESETS:
        return [Setting(key, value, f"{param('noise')} {spec}") for key, value in PRESETS[spec].items()]
    path = Path(spec)
    if path.suffix.lower() not in (".yaml", ".yml"):
        hint = did_you_mean(spec, PRESETS) or ""
        raise ConfigError(
            f"unknown preset {spec!r}; expected one of {', '.join(PRESETS)} or a YAML file.{hint}",
            param="noise",
            value=spec,
        )
    doc = load_yaml(path)
    if not isinstance(doc.data, dict):
        raise ConfigError(f"{doc.where(())}: expected a mapping of config sections, e.g. camera: {{rgb_noise: 5}}")
    settings = []
    for key, value in flatten(doc.data):
        key_path: KeyPath = tuple(key.split("."))
        settings.append(Setting(key, value, doc.where(key_path), format_path(key_path)))
    apply_settings(Config(), settings)  # check every key and value now, with its line
    return settings
