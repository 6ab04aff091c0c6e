"""One episode: the simulation, the delivery task and a controller, stepped together.

An :class:`Episode` pairs a :class:`~mailsim.sim.Simulation` (the physics and the camera) with a
:class:`~mailsim.task.DeliveryTask` (what the episode is for) and, optionally, a controller. It is
stepped one :class:`~mailsim.messages.Action` at a time, from a controller or from outside (a
Gymnasium environment, a test), and scored at the end as an :class:`EpisodeResult`: the deliveries
(each with the office truly under the robot at that moment), the events the controller reported (with
ground truth added), the trajectory and the outcome. :func:`run_episode` is the loop of a controller
over it.
"""

from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from types import TracebackType
from typing import Any, NamedTuple

import numpy as np

from mailsim._version import __version__
from mailsim.config import Config, to_dict
from mailsim.control.base import Controller, ControllerContext
from mailsim.localize import most_likely
from mailsim.messages import Action, CameraReading, Delivery, Direction, Event, EventKind, OfficeSpot, Outcome
from mailsim.rng import SeedLike, stream
from mailsim.robot import Pose
from mailsim.sim import Simulation, World
from mailsim.task import OUTCOMES, DeliveryRecord, DeliveryTask, RandomTargets, Targets
from mailsim.task import check_targets as _check_targets

__all__ = ["OUTCOMES", "DeliveryRecord", "Episode", "EpisodeResult", "Event", "Step", "check_targets", "run_episode"]


@dataclass(frozen=True, eq=False)
class EpisodeResult:
    """Everything about one finished episode."""

    seed: int | None
    map_name: str
    targets: tuple[int, ...]
    start_at: float
    """start position in office units"""
    controller: str
    config: Config
    outcome: Outcome
    deliveries: tuple[DeliveryRecord, ...]
    events: tuple[Event, ...]
    sim_time_s: float
    wall_time_s: float
    steps: int
    trajectory: np.ndarray
    """(steps + 1, 3) poses x, y, theta at every step, or empty when not recorded"""
    dt: float

    @property
    def success(self) -> bool:
        return self.outcome == Outcome.SUCCESS

    @property
    def correct(self) -> int:
        return sum(d.correct for d in self.deliveries)

    @property
    def wrong(self) -> int:
        return sum(not d.correct for d in self.deliveries)

    @property
    def missed(self) -> int:
        delivered = {d.target for d in self.deliveries if d.correct}
        return sum(t not in delivered for t in self.targets)

    @property
    def measurements(self) -> tuple[Event, ...]:
        """The ``measured`` events: every colour the controller measured."""
        return tuple(e for e in self.events if e.kind is EventKind.MEASURED)

    @property
    def measurements_correct(self) -> int:
        """How many measured colours were the colour of the office truly under the camera."""
        return sum(bool(e.data["correct"]) for e in self.measurements)

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second (infinite for an episode too quick to time)."""
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0 else math.inf

    def to_json(self) -> dict[str, Any]:
        """The ``mailsim run --json`` object."""
        return {
            "version": __version__,
            "map": self.map_name,
            "seed": self.seed,
            "targets": list(self.targets),
            "start": self.start_at,
            "controller": self.controller,
            "success": self.success,
            "outcome": str(self.outcome),
            "deliveries": [d.to_json() for d in self.deliveries],
            "delivered_correct": self.correct,
            "delivered_wrong": self.wrong,
            "missed": self.missed,
            "measurements": len(self.measurements),
            "measurements_correct": self.measurements_correct,
            "sim_time_s": round(self.sim_time_s, 6),
            "wall_time_s": self.wall_time_s,
            "steps": self.steps,
            "config": to_dict(self.config, self.controller),
            "events": [e.to_json() for e in self.events],
        }


def check_targets(world: World, targets: Targets) -> tuple[int, ...] | RandomTargets:
    """``targets`` as a tuple, or a :class:`~mailsim.errors.UsageError` naming an id ``world`` lacks;
    :class:`~mailsim.task.RandomTargets` as they are, once the map is known to have that many offices."""
    n = len(world.spec.offices)
    if isinstance(targets, RandomTargets):
        return targets.check(n)
    return _check_targets(targets, n, world.spec.source)


def draw_targets(world: World, targets: Targets, seed: SeedLike) -> tuple[int, ...]:
    """The episode's targets: ``targets`` checked, or drawn from ``seed``'s ``targets`` stream."""
    checked = check_targets(world, targets)
    if isinstance(checked, RandomTargets):
        return checked.draw(stream(seed, "targets"), len(world.spec.offices))
    return checked


class _Log:
    """The episode's :class:`~mailsim.control.base.Recorder`: events with ground truth added."""

    def __init__(self, sim: Simulation) -> None:
        self.sim = sim
        self.events: list[Event] = []
        self._colour_of = [o.colour for o in sim.world.spec.offices]

    def detected(self, t: float) -> None:
        self.events.append(Event(t, EventKind.DETECTED, {"true_office": self.sim.camera_office()}))

    def measured(self, t: float, colour: str, rgb: Sequence[float], belief: np.ndarray) -> None:
        true = self.sim.camera_office()
        true_colour = self._colour_of[true] if true is not None else None
        office, confidence = most_likely(belief)
        self.events.append(
            Event(
                t,
                EventKind.MEASURED,
                {
                    "colour": colour,
                    "rgb": [round(float(c), 3) for c in rgb],
                    "office": office,
                    "confidence": confidence,
                    "belief": [float(p) for p in belief],
                    "true_office": true,
                    "true_colour": true_colour,
                    "correct": colour == true_colour,
                },
            )
        )

    def state(self, t: float, name: str) -> None:
        self.events.append(Event(t, EventKind.STATE, {"state": name}))

    def turned(self, t: float, direction: Direction) -> None:
        self.events.append(Event(t, EventKind.TURNED, {"direction": str(direction)}))

    def log(self, t: float, node: str, level: str, text: str) -> None:
        self.events.append(Event(t, EventKind.LOG, {"node": node, "level": level, "text": text}))


def controller_context(sim: Simulation, targets: tuple[int, ...], recorder: _Log) -> ControllerContext:
    """What a controller is told about ``sim``'s map and task at the start of an episode."""
    spec = sim.world.spec
    colours = spec.office_colours
    return ControllerContext(
        colour_names=spec.colour_names,
        colour_codes=tuple(spec.palette.values()),
        office_colours=colours,
        inward=spec.inward,
        targets=targets,
        config=sim.config,
        rng=sim.controller_rng,
        recorder=recorder,
        offices=tuple(OfficeSpot(o.s, o.length, c) for o, c in zip(spec.offices, colours, strict=True)),
        loop_length=spec.loop.length,
    )


RECENT_STEPS = 6000
"""Poses an episode keeps for claims recognised after the fact (two minutes at 0.02 s)."""


def _loop_gap(s: float, other: float, length: float) -> float:
    """Distance along a closed loop of ``length`` between arc lengths ``s`` and ``other``, metres."""
    d = abs(s - other) % length
    return min(d, length - d)


class Step(NamedTuple):
    """What one :meth:`Episode.step` gives back, as a Gymnasium step does."""

    reading: CameraReading
    """the camera's reading after the step (the last one, unchanged, when the episode ended before moving)"""
    reward: float
    """the task's reward for this step: +1 a right delivery, -1 a wrong one"""
    terminated: bool
    """the episode ended: the controller finished or the robot left the map"""
    truncated: bool
    """the episode was cut off by ``sim.max_time``"""


class Episode:
    """One episode, stepped one action at a time; a context manager that closes its controller.

    Args:
        world: the map and its floor.
        config: the whole config (``sim.max_time`` is the task's time limit).
        targets: office ids to deliver to, or :class:`~mailsim.task.RandomTargets` drawn from ``seed``.
        seed: the episode's seed (an int, a :class:`numpy.random.SeedSequence` or a Generator).
        controller: reset with this episode's :class:`~mailsim.control.base.ControllerContext` now,
            and closed when the episode is (its ``close()``, if it has one). None when the actions come
            from outside; :attr:`context` is then what a controller would have been told.
        controller_name: how the result names the controller.
        record_trajectory: keep every pose for pictures (off in sweeps).

    Raises:
        UsageError: a target the map lacks; ConfigError: a config the map cannot carry (a camera that
            sees past the drawn floor).

    :attr:`reading` is the latest camera reading and :attr:`t` the simulated time of the next step.
    :meth:`step` applies one action; once :attr:`done`, :meth:`result` scores the episode.
    """

    def __init__(
        self,
        world: World,
        config: Config,
        targets: Targets,
        seed: SeedLike,
        controller: Controller | None = None,
        *,
        controller_name: str = "seed",
        record_trajectory: bool = True,
    ) -> None:
        self.task = task = DeliveryTask(draw_targets(world, targets, seed), config.sim.max_time, config.sim.dt)
        self._max_steps = task.max_steps
        self._wall0 = time.perf_counter()
        self.world, self.config, self.seed, self.controller_name = world, config, seed, controller_name
        self.sim = sim = Simulation(world, config)
        self.reading = sim.reset(seed)
        self._log = _Log(sim)
        self.context = controller_context(sim, self.task.targets, self._log)
        self._poses: list[Pose] | None = [sim.pose] if record_trajectory else None
        self._recent: deque[Pose] = deque([sim.pose], maxlen=RECENT_STEPS)
        self.terminated = sim.off_map  # a start past the floor's edge ends the episode before it begins
        self.truncated = False
        self.done = self.terminated
        """terminated or truncated: no more steps"""
        self._finished = False
        self._result: EpisodeResult | None = None
        self.controller = controller
        if controller is not None:
            try:
                controller.reset(self.context)
            except BaseException:
                self.close()
                raise

    @property
    def t(self) -> float:
        """Simulated time of the next step, seconds."""
        return self.sim.t

    def step(self, action: Action) -> Step:
        """Apply ``action`` at time :attr:`t`: score its delivery, then drive one step unless it says done.

        Raises:
            RuntimeError: the episode is already over.
        """
        if self.done:
            raise RuntimeError("the episode is over; its result() is ready")
        reward = 0.0 if action.deliver is None else self._score(action.deliver)
        if action.done:
            self._finished = self.terminated = self.done = True
            return Step(self.reading, reward, True, False)
        sim = self.sim
        self.reading = reading = sim.step(action)
        self._recent.append(sim.pose)
        if self._poses is not None:
            self._poses.append(sim.pose)
        if sim.off_map:
            self.terminated = self.done = True
            return Step(reading, reward, True, False)
        if sim.steps >= self._max_steps:
            self.truncated = self.done = True
            return Step(reading, reward, False, True)
        return Step(reading, reward, False, False)

    def _score(self, claim: Delivery) -> float:
        """Score a delivery claimed now; its reward."""
        sim, task = self.sim, self.task
        t = sim.t
        if claim.at is None and claim.target is not None:
            record = task.score(claim, sim.true_office(), t)
        else:  # recognised after the fact: where the robot stood then, on the footprint rule
            back = min(len(self._recent) - 1, max(0, round((t - (t if claim.at is None else claim.at)) / sim.dt)))
            pose = self._recent[-1 - back]
            spec = self.world.spec
            s, _, _ = spec.loop.project(pose.x, pose.y)
            candidates = task.pending() or task.targets
            nearest = min(candidates, key=lambda i: (_loop_gap(s, spec.offices[i].s, spec.loop.length), i))
            record = task.score(claim, self.world.footprint_office(pose), t, target=nearest)
        self._log.events.append(Event(t, EventKind.DELIVERED, record.fields()))
        return task.reward(record)

    def result(self) -> EpisodeResult:
        """The scored episode.

        Raises:
            RuntimeError: the episode is not over yet.
        """
        if self._result is not None:
            return self._result
        if not self.done:
            raise RuntimeError("the episode is still running; step it until done")
        sim, task = self.sim, self.task
        outcome = task.outcome(finished=self._finished, off_map=sim.off_map)
        self._log.events.append(Event(sim.t, EventKind.END, {"outcome": str(outcome)}))
        poses = self._poses if self._poses is not None else []
        self._result = EpisodeResult(
            seed=self.seed if isinstance(self.seed, int) else None,
            map_name=self.world.spec.name,
            targets=task.targets,
            start_at=sim.start_at,
            controller=self.controller_name,
            config=self.config,
            outcome=outcome,
            deliveries=tuple(task.deliveries),
            events=tuple(self._log.events),
            sim_time_s=sim.t,
            wall_time_s=time.perf_counter() - self._wall0,
            steps=sim.steps,
            trajectory=np.asarray(poses, dtype=float).reshape(-1, 3),
            dt=sim.dt,
        )
        return self._result

    def close(self) -> None:
        """Close the controller (its ``close()``, if it has one); once, however the episode ended."""
        controller, self.controller = self.controller, None
        close = getattr(controller, "close", None)
        if callable(close):
            close()

    def __enter__(self) -> Episode:
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None) -> None:
        self.close()


def run_episode(
    world: World,
    config: Config,
    targets: Targets,
    seed: SeedLike,
    controller: Controller,
    *,
    controller_name: str = "seed",
    record_trajectory: bool = True,
) -> EpisodeResult:
    """Run one episode of ``controller`` delivering to ``targets`` on ``world``.

    Args:
        world: the map and its floor, shared by any number of episodes.
        config: the whole config, e.g. ``world.config()`` with settings applied.
        targets: office ids to deliver to, or ``RandomTargets(k)``: k drawn from the seed.
        seed: the episode's seed; the same seed gives the same result, to the bit.
        controller: reset at the start, asked to act at every step, closed at the end.
        controller_name: how the result names the controller.
        record_trajectory: keep every pose (for pictures).

    Returns:
        The scored :class:`EpisodeResult`.

    Raises:
        UsageError: a target the map lacks. Whatever the controller raises is passed on.

    >>> from mailsim import SeedController, World
    >>> world = World.load("maps/galbraith.yaml")
    >>> result = run_episode(world, world.config(), [7, 9, 0], seed=1, controller=SeedController())
    >>> result.outcome, [d.office for d in result.deliveries]
    (<Outcome.SUCCESS: 'success'>, [7, 9, 0])
    """
    with Episode(
        world, config, targets, seed, controller, controller_name=controller_name, record_trajectory=record_trajectory
    ) as episode:
        act, step = controller.act, episode.step
        while not episode.done:
            step(act(episode.reading, episode.t))
        episode.close()  # before scoring, so that what the controller reports as it closes is in the result
        return episode.result()
