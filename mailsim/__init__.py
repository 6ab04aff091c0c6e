"""mailsim: the ROB301 mail-delivery robot, simulated in 2D without ROS.

A TurtleBot3 Waffle Pi follows a black line around a loop of coloured office patches with a downward
camera, localizes itself with a discrete Bayes filter over the offices and delivers mail at its target
offices. The library's layers, bottom up: :mod:`mailsim.world` (maps, geometry, raster),
:mod:`mailsim.robot`, :mod:`mailsim.camera`, :mod:`mailsim.sim`, :mod:`mailsim.localize`,
:mod:`mailsim.plan`, :mod:`mailsim.control`, :mod:`mailsim.episode`; :mod:`mailsim.cli` is the command
line over them.
"""

from mailsim._version import __version__
from mailsim.camera import CameraReading
from mailsim.config import Config, apply_settings, parse_setting
from mailsim.control.base import Action, Controller, ControllerContext, Delivery
from mailsim.control.registry import load_controller, register
from mailsim.control.seed import SeedController
from mailsim.episode import EpisodeResult, run_episode
from mailsim.errors import ConfigError, ControllerError, MailsimError, MapError, OutputError, UsageError
from mailsim.robot import Command, Pose
from mailsim.sim import Simulation, World
from mailsim.world.mapspec import MapSpec, load_map

__all__ = [
    "Action",
    "CameraReading",
    "Command",
    "Config",
    "ConfigError",
    "Controller",
    "ControllerContext",
    "ControllerError",
    "Delivery",
    "EpisodeResult",
    "MailsimError",
    "MapError",
    "MapSpec",
    "OutputError",
    "Pose",
    "SeedController",
    "Simulation",
    "UsageError",
    "World",
    "__version__",
    "apply_settings",
    "load_controller",
    "load_map",
    "parse_setting",
    "register",
    "run_episode",
]
