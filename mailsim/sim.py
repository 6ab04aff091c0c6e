"""The simulation core every driver uses: clock, robot, camera, ground truth and noise streams.

``Simulation.reset(seed)`` places the robot and returns the first camera reading;
``Simulation.step(command)`` advances one step and returns the next. It never prints, plots or reads
files; :func:`mailsim.episode.run_episode` puts a controller in its loop.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from mailsim.camera import Camera, CameraNoise, CameraReading, read_together, stack_grids
from mailsim.config import Config, Setting
from mailsim.errors import ConfigError, UsageError
from mailsim.frozen import frozen
from mailsim.rng import Gaussian, SeedLike, Uniform, streams
from mailsim.robot import AXLE_TO_CENTRE, FOOTPRINT, Pose, Robot, RobotSpace, Velocity
from mailsim.source import parse_yaml, read_text
from mailsim.world.bundled import resolve_map
from mailsim.world.cache import cached_map
from mailsim.world.mapspec import MapSpec, map_from_document
from mailsim.world.raster import Floor, rasterise

__all__ = ["Lockstep", "Simulation", "World"]


def _start_position(at: float | str, spec: MapSpec, reach: float, u: float) -> float:
    """The start position in office units: ``at`` itself; ``u * n_offices`` for ``'random'``; for ``'between'``,
    the point ``u`` of the way through the places where the camera (within ``reach`` of the axle) sees no
    office patch, laid end to end.

    :meth:`MapSpec.config` has checked ``at`` where it was set; this guards configs built by hand.
    """
    n_offices = len(spec.offices)
    if at == "random":
        return u * n_offices
    if at == "between":
        gaps = spec.gaps(reach)
        if not gaps:
            raise UsageError(f"start.at: between: {spec.shown} has no place where the camera sees no office patch")
        left = u * sum(hi - lo for lo, hi in gaps)
        for lo, hi in gaps:
            if left < hi - lo:
                return spec.units_at(lo + left)
            left -= hi - lo
        return spec.units_at(gaps[-1][1])
    value = float(at)
    if not 0 <= value < n_offices:
        raise UsageError(
            f"start.at: expected a position in [0, {n_offices}) office units, 'random' or 'between'; got {value:g}"
        )
    return value


@frozen(eq=False)
class World:
    """A map and its rasterised floor: built once, shared by every episode on that map.

    >>> world = World.load("maps/galbraith.yaml")
    >>> len(world.spec.offices), round(world.spec.loop.length, 2), world.office_under(1.2, 0.0)
    (11, 17.54, 0)
    """

    spec: MapSpec
    floor: Floor

    @classmethod
    def load(cls, path: str | Path, *, cache: bool = True) -> World:
        """Load, validate and rasterise the map at ``path`` (a file, or a bundled map's name).

        With ``cache`` (and unless ``MAILSIM_NO_CACHE`` is set) the validated map and its floor come
        from the user's cache when this very text was loaded before (see :mod:`mailsim.world.cache`).

        Raises:
            MapError: a file that cannot be read, is not YAML, or is not a valid map (file, line, key).
        """
        source = resolve_map(path)
        return cls.from_text(read_text(source), str(source), cache=cache)

    @classmethod
    def from_text(cls, text: str, name: str, *, cache: bool = True) -> World:
        """The world of the map YAML ``text``; ``name`` (its file) is what error messages quote."""

        def build() -> tuple[MapSpec, Floor]:
            spec = map_from_document(parse_yaml(text, name))
            return spec, rasterise(spec)

        spec, floor = cached_map(name, text, build) if cache else build()
        return cls(spec, floor)

    @classmethod
    def from_spec(cls, spec: MapSpec) -> World:
        return cls(spec, rasterise(spec))

    def config(self, settings: Sequence[Setting] = ()) -> Config:
        """The defaults, the map's ``defaults:``, then ``settings`` (see :meth:`MapSpec.config`)."""
        return self.spec.config(settings)

    def phantom_offices(self, config: Config | None = None, step: float = 0.01) -> list[tuple[float, float, float]]:
        """Places on the line where a robot exactly on it would read an office that is not there.

        The noise-free camera of ``config`` (default: this map's) slides along the line, facing along it,
        every ``step`` metres. Wherever no office patch is near its view but some channel is at or below
        ``controller.office_threshold``, it has found a phantom; each stretch of them is reported once,
        as (x, y, darkest channel) at its darkest point. Sharp or tight corners do this: the view crosses
        the line obliquely and reads darker. An empty list does not promise that a real robot, which
        strays from the line, never sees one; a non-empty one says that it will.
        """
        config = config or self.config()
        camera, loop, spec = Camera(self.floor, config.camera), self.spec.loop, self.spec
        threshold, ahead, reach = config.controller.office_threshold, config.camera.ahead, config.camera.length
        stretches: list[list[tuple[float, float, float]]] = []
        last, first_starts_at_0 = -2, False
        n = math.ceil(loop.length / step)
        for k in range(n):
            s = k * step
            near = (abs((s - o.s + loop.length / 2) % loop.length - loop.length / 2) for o in spec.offices)
            if any(d < o.length / 2 + reach for d, o in zip(near, spec.offices, strict=True)):
                continue  # the view may touch a patch: reading an office there is right
            x, y, h = loop.at(s - ahead)  # the axle, so that the view is centred on the line at s
            r, g, b, _ = camera.sample(x, y, h)
            if min(r, g, b) <= threshold:
                if k != last + 1:
                    stretches.append([])
                    first_starts_at_0 = first_starts_at_0 or k == 0
                cx, cy, _ = loop.at(s)
                stretches[-1].append((cx, cy, min(r, g, b)))
                last = k
        if len(stretches) > 1 and first_starts_at_0 and last == n - 1:  # one stretch across s = 0
            stretches[0] += stretches.pop()
        return [min(stretch, key=lambda p: p[2]) for stretch in stretches]

    def footprint_office(self, pose: Pose, samples: int = 9) -> int | None:
        """Ground truth: the office whose patch the robot's footprint covers most at ``pose``, or None.

        The footprint (the Waffle Pi's rectangle) is sampled on a ``samples`` x ``samples`` grid; ties
        go to the lower office id.
        """
        x, y, th = pose
        c, s = math.cos(th), math.sin(th)
        length, width = FOOTPRINT
        counts: dict[int, int] = {}
        for i in range(samples):
            a = AXLE_TO_CENTRE + length * ((i + 0.5) / samples - 0.5)
            for j in range(samples):
                b = width * ((j + 0.5) / samples - 0.5)
                office = self.office_under(x + a * c - b * s, y + a * s + b * c)
                if office is not None:
                    counts[office] = counts.get(office, 0) + 1
        return min(counts, key=lambda o: (-counts[o], o)) if counts else None

    def office_under(self, x: float, y: float) -> int | None:
        """Ground truth: the id of the office whose patch holds point (x, y), or None."""
        s, lateral, _ = self.spec.loop.project(x, y)
        return self.spec.office_at(s, lateral)


class Simulation:
    """One robot on one world, stepped at ``config.sim.dt``: the physics and the camera, no task.

    Args:
        world: the map and its floor.
        config: the robot's limits, the camera, the noise, the start and the clock.

    Raises:
        ConfigError: a camera whose view would reach past the floor drawn around the line.

    >>> from mailsim.messages import Command
    >>> world = World.load("maps/galbraith.yaml")
    >>> sim = Simulation(world, world.config())
    >>> sim.reset(seed=1).line_idx > 0, sim.true_office()
    (True, None)
    >>> reading = sim.step(Command(0.1, 0.0))
    >>> sim.steps, round(sim.t, 2)
    (1, 0.02)
    """

    def __init__(self, world: World, config: Config, *, space: RobotSpace | None = None) -> None:
        self.world, self.config = world, config
        self.dt = config.sim.dt
        self.robot = Robot(config.robot, config.motion, space)
        self.camera = Camera(world.floor, config.camera)
        x0, x1, y0, y1 = world.floor.bounds
        m = self.camera.reach + world.floor.resolution
        self._box = (x0 + m, x1 - m, y0 + m, y1 - m)
        room = world.spec.room_within((x0, x1, y0, y1))  # MapSpec.config checks the same, naming the setting
        if room <= m:
            raise ConfigError(
                f"camera: the view reaches {self.camera.reach:.2f} m from the axle (camera.ahead, .width, .length), "
                f"more than the {room:.2f} m of floor drawn around the line of {world.spec.shown}"
            )
        self.steps = 0
        self.off_map = False
        self.start_at = 0.0
        self._pose = Pose(0.0, 0.0, 0.0)

    @property
    def t(self) -> float:
        """Simulated time since reset, seconds."""
        return self.steps * self.dt

    @property
    def pose(self) -> Pose:
        """The robot's pose now."""
        return self._pose

    def reset(self, seed: SeedLike) -> CameraReading:
        """Start a new episode from ``seed`` (an int, a SeedSequence or a Generator); returns the first reading.

        Raises:
            UsageError: ``start.at`` outside the map's offices (in a config built by hand).
        """
        rngs = streams(seed)
        cfg = self.config
        self.camera.reset(
            CameraNoise(
                gain=1.0 + cfg.camera.gain_noise * float(rngs["camera_gain"].standard_normal()),
                rgb=Gaussian(rngs["camera_rgb"]),
                line=Gaussian(rngs["camera_line"]),
                dropout=Uniform(rngs["camera_dropout"]),
                patch=Gaussian(rngs["camera_patch"], block=64),
            )
        )
        bias_v, bias_w = rngs["motion_bias"].standard_normal(2).tolist()
        self.robot.reset_noise(
            speed_scale=1.0 + cfg.motion.speed_bias * bias_v,
            turn_scale=1.0 + cfg.motion.turn_bias * bias_w,
            speed_noise=Gaussian(rngs["motion_speed"]),
            turn_noise=Gaussian(rngs["motion_turn"]),
        )
        self.controller_rng = rngs["controller"]
        self.steps = 0
        self.off_map = False
        offset_n, heading_n = rngs["start_noise"].standard_normal(2).tolist()
        self.start_at, pose = self._start_pose(
            float(rngs["start"].random()),
            cfg.start.offset + cfg.start.offset_noise * offset_n,
            cfg.start.heading + cfg.start.heading_noise * heading_n,
        )
        self.robot.reset(pose)
        self._pose = pose
        return self._read(pose)

    def _start_pose(self, u: float, offset: float, heading: float) -> tuple[float, Pose]:
        spec = self.world.spec
        at = _start_position(self.config.start.at, spec, self.config.camera.reach, u)
        x, y, h = spec.loop.at(spec.position_s(at))
        return at, Pose(x - offset * math.sin(h), y + offset * math.cos(h), h + heading)

    def step(self, command: Velocity) -> CameraReading:
        """Drive ``command`` for one step and return the camera's next reading."""
        self._pose = pose = self.robot.step(command, self.dt)
        self.steps += 1
        return self._read(pose)

    def _moved(self) -> Pose:
        """Count the step the robot has just made in a shared space; its pose now."""
        self.steps += 1
        self._pose = pose = self.robot.read_pose()
        return pose

    def _on_floor(self, pose: Pose) -> bool:
        """Whether the camera at ``pose`` sees the drawn floor; past its edge the episode ends."""
        x, y, _ = pose
        x0, x1, y0, y1 = self._box
        if x0 < x < x1 and y0 < y < y1:
            return True
        self.off_map = True
        return False

    def _bare_floor(self) -> CameraReading:
        r, g, b = self.world.spec.floor  # bare floor, no line
        return CameraReading((float(r), float(g), float(b)), 0)

    def _read(self, pose: Pose) -> CameraReading:
        if not self._on_floor(pose):
            return self._bare_floor()
        return self.camera.read(*pose)

    def release(self) -> None:
        """Take the robot out of a shared space once its episode is over (alone, nothing to do)."""
        if self.robot.shared:
            self.robot.detach()

    def true_office(self) -> int | None:
        """Ground truth: the office under the robot's wheel axle, or None."""
        x, y, _ = self._pose
        return self.world.office_under(x, y)

    def camera_office(self) -> int | None:
        """Ground truth: the office under the centre of the camera's footprint, or None."""
        x, y, th = self._pose
        d = self.config.camera.ahead
        return self.world.office_under(x + d * math.cos(th), y + d * math.sin(th))


class Lockstep:
    """Simulations on one world with one time step, advanced together.

    Their robots share one pymunk space, stepped once for all of them, and their cameras are read
    with one gather and one product (:func:`~mailsim.camera.read_together`); the noise, the limits
    and the clock stay each simulation's own. A simulation stepped here reads what it would alone,
    to the bit.

    >>> from mailsim.messages import Command
    >>> world = World.load("maps/galbraith.yaml")
    >>> lockstep = Lockstep(world, world.config().sim.dt)
    >>> sims = [lockstep.simulation(world.config()) for _ in range(3)]
    >>> first = [sim.reset(seed) for seed, sim in enumerate(sims)]
    >>> together = lockstep.step(sims, [Command(0.1, 0.0)] * 3)
    >>> alone = Simulation(world, world.config())
    >>> _ = alone.reset(2)
    >>> alone.step(Command(0.1, 0.0)) == together[2], sims[2].pose == alone.pose
    (True, True)
    """

    def __init__(self, world: World, dt: float) -> None:
        self.world, self.dt = world, dt
        self.space = RobotSpace()
        self._seeing: list[Camera] = []  # the cameras of the last step, and their stacked footprints
        self._grid: np.ndarray | None = None

    def simulation(self, config: Config) -> Simulation:
        """A new simulation whose robot is in this lockstep's space; :meth:`Simulation.release` it when done.

        Raises:
            ValueError: ``config.sim.dt`` is not this lockstep's time step.
        """
        if config.sim.dt != self.dt:
            raise ValueError(f"sim.dt {config.sim.dt} differs from the lockstep's {self.dt}")
        return Simulation(self.world, config, space=self.space)

    def step(self, sims: Sequence[Simulation], commands: Sequence[Velocity]) -> list[CameraReading]:
        """Drive each of ``sims`` (every simulation in the space) by its command for one step; their readings.

        Simulations in the space but not in ``sims`` would be moved by their last velocity: release them.
        """
        dt = self.dt
        for sim, command in zip(sims, commands, strict=True):
            sim.robot.drive(command, dt)
        self.space.step(dt)
        readings: list[CameraReading | None] = []
        seeing: list[Simulation] = []
        poses: list[Pose] = []
        for sim in sims:
            pose = sim._moved()
            if sim._on_floor(pose):
                readings.append(None)
                seeing.append(sim)
                poses.append(pose)
            else:
                readings.append(sim._bare_floor())
        cameras = [sim.camera for sim in seeing]
        if cameras != self._seeing:  # an episode ended or began: most steps see the same cameras
            self._seeing, self._grid = cameras, stack_grids(cameras) if cameras else None
        frames = iter(read_together(cameras, poses, self._grid))
        return [next(frames) if r is None else r for r in readings]
