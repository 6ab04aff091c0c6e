"""The simulation core every driver uses: clock, robot, camera, ground truth and noise streams.

``Simulation.reset(seed)`` places the robot and returns the first camera reading;
``Simulation.step(command)`` advances one step and returns the next. It never prints, plots or reads
files; :func:`mailsim.episode.run_episode` puts a controller in its loop.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from mailsim.camera import Camera, CameraReading
from mailsim.config import Config, apply_settings
from mailsim.errors import UsageError
from mailsim.rng import Gaussian, SeedLike, Uniform, streams
from mailsim.robot import Pose, Robot, Velocity
from mailsim.world.mapspec import MapSpec, load_map
from mailsim.world.raster import Floor, rasterise

__all__ = ["Simulation", "World"]


@dataclass(frozen=True, eq=False)
class World:
    """A map and its rasterised floor: built once, shared by every episode on that map."""

    spec: MapSpec
    floor: Floor

    @classmethod
    def load(cls, path: str | Path) -> World:
        """Load, validate and rasterise the map at ``path``."""
        spec = load_map(path)
        return cls(spec, rasterise(spec))

    @classmethod
    def from_spec(cls, spec: MapSpec) -> World:
        return cls(spec, rasterise(spec))

    def config(self, base: Config | None = None) -> Config:
        """``base`` (default: :class:`Config`) with the map's ``defaults:`` applied."""
        return apply_settings(base or Config(), self.spec.defaults)

    def office_under(self, x: float, y: float) -> int | None:
        """Ground truth: the id of the office whose patch holds point (x, y), or None."""
        s, lateral, _ = self.spec.loop.project(x, y)
        return self.spec.office_at(s, lateral)


class Simulation:
    """One robot on one world, stepped at ``config.sim.dt``."""

    def __init__(self, world: World, config: Config) -> None:
        self.world, self.config = world, config
        self.dt = config.sim.dt
        self.robot = Robot(config.robot, config.motion)
        self.camera = Camera(world.floor, config.camera)
        x0, x1, y0, y1 = world.floor.bounds
        m = self.camera.reach + world.floor.resolution
        self._box = (x0 + m, x1 - m, y0 + m, y1 - m)
        self.steps = 0
        self.off_map = False
        self.start_at = 0.0

    @property
    def t(self) -> float:
        """Simulated time since reset, seconds."""
        return self.steps * self.dt

    @property
    def pose(self) -> Pose:
        return self.robot.pose

    def reset(self, seed: SeedLike) -> CameraReading:
        """Start a new episode from ``seed``; returns the first reading."""
        rngs = streams(seed)
        self._speed = Gaussian(rngs["motion_speed"])
        self._turn = Gaussian(rngs["motion_turn"])
        self._rgb = Gaussian(rngs["camera_rgb"])
        self._line = Gaussian(rngs["camera_line"])
        self._dropout = Uniform(rngs["camera_dropout"])
        self.controller_rng = rngs["controller"]
        self.steps = 0
        self.off_map = False
        self.start_at, pose = self._start_pose(rngs["start"].random())
        self.robot.reset(pose)
        return self._read(pose)

    def _start_pose(self, u: float) -> tuple[float, Pose]:
        start, spec = self.config.start, self.world.spec
        n = len(spec.offices)
        if start.at == "random":
            at = u * n
        else:
            at = float(start.at)
            if not 0 <= at < n:
                raise UsageError(f"start.at: expected a position in [0, {n}) office units or 'random'; got {at:g}")
        x, y, h = spec.loop.at(spec.position_s(at))
        return at, Pose(x - start.offset * math.sin(h), y + start.offset * math.cos(h), h + start.heading)

    def step(self, command: Velocity) -> CameraReading:
        """Drive ``command`` for one step and return the camera's next reading."""
        self.robot.step(command, self.dt, self._speed, self._turn)
        self.steps += 1
        return self._read(self.robot.pose)

    def _read(self, pose: Pose) -> CameraReading:
        x, y, th = pose
        x0, x1, y0, y1 = self._box
        if not (x0 < x < x1 and y0 < y < y1):
            self.off_map = True
            return CameraReading(tuple(map(float, self.world.spec.floor)), 0)  # type: ignore[arg-type]
        return self.camera.read(x, y, th, self._rgb, self._line, self._dropout)

    def true_office(self) -> int | None:
        """Ground truth: the office under the robot's wheel axle, or None."""
        x, y, _ = self.robot.pose
        return self.world.office_under(x, y)

    def camera_office(self) -> int | None:
        """Ground truth: the office under the centre of the camera's footprint, or None."""
        x, y, th = self.robot.pose
        d = self.config.camera.ahead
        return self.world.office_under(x + d * math.cos(th), y + d * math.sin(th))
