"""mailsim: the ROB301 mail-delivery robot, simulated in 2D without ROS.

A TurtleBot3 Waffle Pi follows a black line around a loop of coloured office patches with a downward
camera, localizes itself with a discrete Bayes filter over the offices and delivers mail at its target
offices. The library's layers, bottom up: :mod:`mailsim.messages` (the values that cross the seams),
:mod:`mailsim.config`, :mod:`mailsim.world` (maps, geometry, raster), :mod:`mailsim.robot`,
:mod:`mailsim.camera`, :mod:`mailsim.sim`, :mod:`mailsim.localize`, :mod:`mailsim.plan`,
:mod:`mailsim.control`, :mod:`mailsim.task`, :mod:`mailsim.episode`; :mod:`mailsim.cli` is the command
line over them.

The names below are loaded on first use, so that ``import mailsim.messages`` (a light process's
vocabulary) does not pull in numpy, pymunk and Pillow.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from mailsim._version import __version__

if TYPE_CHECKING:
    from mailsim.config import Config, apply_settings, parse_setting
    from mailsim.control.base import Controller, ControllerContext
    from mailsim.control.registry import ControllerSpec, load_controller, register
    from mailsim.control.seed import SeedController
    from mailsim.episode import Episode, EpisodeResult, run_episode
    from mailsim.errors import ConfigError, ControllerError, MailsimError, MapError, OutputError, UsageError
    from mailsim.layers import layered_settings
    from mailsim.messages import (
        Action,
        CameraReading,
        Command,
        Decision,
        Delivery,
        Direction,
        Event,
        EventKind,
        Outcome,
        Pose,
    )
    from mailsim.sim import Simulation, World
    from mailsim.task import DeliveryTask
    from mailsim.world.mapspec import MapSpec, load_map

_EXPORTS = {
    "mailsim.config": ("Config", "apply_settings", "parse_setting"),
    "mailsim.control.base": ("Controller", "ControllerContext"),
    "mailsim.control.registry": ("ControllerSpec", "load_controller", "register"),
    "mailsim.control.seed": ("SeedController",),
    "mailsim.episode": ("Episode", "EpisodeResult", "run_episode"),
    "mailsim.errors": ("ConfigError", "ControllerError", "MailsimError", "MapError", "OutputError", "UsageError"),
    "mailsim.layers": ("layered_settings",),
    "mailsim.messages": (
        "Action",
        "CameraReading",
        "Command",
        "Decision",
        "Delivery",
        "Direction",
        "Event",
        "EventKind",
        "Outcome",
        "Pose",
    ),
    "mailsim.sim": ("Simulation", "World"),
    "mailsim.task": ("DeliveryTask",),
    "mailsim.world.mapspec": ("MapSpec", "load_map"),
}
_WHERE = {name: module for module, names in _EXPORTS.items() for name in names}

__all__ = [
    "Action",
    "CameraReading",
    "Command",
    "Config",
    "ConfigError",
    "Controller",
    "ControllerContext",
    "ControllerError",
    "ControllerSpec",
    "Decision",
    "Delivery",
    "DeliveryTask",
    "Direction",
    "Episode",
    "EpisodeResult",
    "Event",
    "EventKind",
    "MailsimError",
    "MapError",
    "MapSpec",
    "Outcome",
    "OutputError",
    "Pose",
    "SeedController",
    "Simulation",
    "UsageError",
    "World",
    "__version__",
    "apply_settings",
    "layered_settings",
    "load_controller",
    "load_map",
    "parse_setting",
    "register",
    "run_episode",
]


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'mailsim' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # the next lookup is an ordinary one
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_WHERE})
