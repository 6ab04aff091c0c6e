"""One episode: a controller in the simulation's loop, scored against ground truth.

:func:`run_episode` steps the :class:`~mailsim.sim.Simulation` with a controller until it reports
done, the robot leaves the map, or ``sim.max_time`` runs out, and returns an :class:`EpisodeResult`:
the deliveries (each with the office truly under the robot at that moment), the events the controller
reported (with ground truth added), the trajectory and the outcome.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mailsim._version import __version__
from mailsim.config import Config, to_dict
from mailsim.control.base import Controller, ControllerContext
from mailsim.errors import UsageError
from mailsim.localize import most_likely
from mailsim.rng import SeedLike
from mailsim.robot import Pose
from mailsim.sim import Simulation, World

__all__ = ["DeliveryRecord", "EpisodeResult", "Event", "check_targets", "run_episode"]

OUTCOMES = ("success", "wrong_delivery", "missed", "timeout", "left_map")
"""How an episode can end: all delivered right; something delivered at the wrong office; the
controller finished with mail left; time ran out with mail left; the robot drove off the map."""


@dataclass(frozen=True)
class Event:
    """Something that happened at simulated time ``t``; ``data`` is JSON-ready."""

    t: float
    kind: str
    data: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {"t": round(self.t, 6), "kind": self.kind, **self.data}


@dataclass(frozen=True)
class DeliveryRecord:
    """A delivery as scored: what the controller claimed, and where the robot truly was."""

    target: int
    office: int | None
    """office truly under the robot's axle at that moment, or None"""
    believed: int
    confidence: float
    t: float
    correct: bool
    """at the target's office, and the first delivery of that target"""

    def fields(self) -> dict[str, Any]:
        """Everything but the time, as a ``delivered`` event carries it."""
        return {
            "target": self.target,
            "office": self.office,
            "believed": self.believed,
            "confidence": self.confidence,
            "correct": self.correct,
        }

    def to_json(self) -> dict[str, Any]:
        return {**self.fields(), "t": round(self.t, 6)}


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
    outcome: str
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
        return self.outcome == "success"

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
        return tuple(e for e in self.events if e.kind == "measured")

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
            "outcome": self.outcome,
            "deliveries": [d.to_json() for d in self.deliveries],
            "delivered_correct": self.correct,
            "delivered_wrong": self.wrong,
            "missed": self.missed,
            "measurements": len(self.measurements),
            "measurements_correct": self.measurements_correct,
            "sim_time_s": round(self.sim_time_s, 6),
            "wall_time_s": self.wall_time_s,
            "steps": self.steps,
            "config": to_dict(self.config),
            "events": [e.to_json() for e in self.events],
        }


def check_targets(world: World, targets: Sequence[int]) -> tuple[int, ...]:
    """``targets`` as a tuple, or a :class:`UsageError` naming an id the map does not have."""
    n = len(world.spec.offices)
    if not targets:
        raise UsageError("--deliver: expected at least one office id")
    seen: set[int] = set()
    for target in targets:
        if not 0 <= target < n:
            raise UsageError(
                f"--deliver {target}: office {target} is not in {world.spec.source} (its offices are 0-{n - 1})"
            )
        if target in seen:
            raise UsageError(f"--deliver: office {target} is listed twice")
        seen.add(target)
    return tuple(targets)


class _Log:
    """The episode's :class:`~mailsim.control.base.Recorder`: events with ground truth added."""

    def __init__(self, sim: Simulation) -> None:
        self.sim = sim
        self.events: list[Event] = []
        spec = sim.world.spec
        self._colour_of = [o.colour for o in spec.offices]

    def detected(self, t: float) -> None:
        self.events.append(Event(t, "detected", {"true_office": self.sim.camera_office()}))

    def measured(self, t: float, colour: str, rgb: Sequence[float], belief: np.ndarray) -> None:
        true = self.sim.camera_office()
        true_colour = self._colour_of[true] if true is not None else None
        office, confidence = most_likely(belief)
        self.events.append(
            Event(
                t,
                "measured",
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
        self.events.append(Event(t, "state", {"state": name}))


def run_episode(
    world: World,
    config: Config,
    targets: Sequence[int],
    seed: SeedLike,
    controller: Controller,
    *,
    controller_name: str = "seed",
    record_trajectory: bool = True,
) -> EpisodeResult:
    """Run one episode of ``controller`` delivering to ``targets`` on ``world``."""
    targets = check_targets(world, targets)
    wall0 = time.perf_counter()
    sim = Simulation(world, config)
    reading = sim.reset(seed)
    log = _Log(sim)
    spec = world.spec
    ctx = ControllerContext(
        colour_names=spec.colour_names,
        colour_codes=tuple(spec.palette.values()),
        office_colours=spec.office_colours,
        inward=spec.inward,
        targets=targets,
        config=config,
        rng=sim.controller_rng,
        recorder=log,
    )
    controller.reset(ctx)
    deliveries: list[DeliveryRecord] = []
    delivered: set[int] = set()
    poses: list[Pose] = [sim.pose] if record_trajectory else []
    max_steps = math.ceil(config.sim.max_time / config.sim.dt - 1e-9)
    act, step, dt = controller.act, sim.step, sim.dt
    finished = False
    for k in range(max_steps if not sim.off_map else 0):
        t = k * dt
        action = act(reading, t)
        claim = action.deliver
        if claim is not None:
            office = sim.true_office()
            correct = office == claim.target and claim.target in targets and claim.target not in delivered
            if correct:
                delivered.add(claim.target)
            deliveries.append(DeliveryRecord(claim.target, office, claim.believed, claim.confidence, t, correct))
            log.events.append(Event(t, "delivered", deliveries[-1].fields()))
        if action.done:
            finished = True
            break
        reading = step(action)
        if record_trajectory:
            poses.append(sim.pose)
        if sim.off_map:
            break
    outcome = _outcome(deliveries, delivered, targets, finished, sim.off_map)
    log.events.append(Event(sim.t, "end", {"outcome": outcome}))
    return EpisodeResult(
        seed=seed if isinstance(seed, int) else None,
        map_name=spec.name,
        targets=targets,
        start_at=sim.start_at,
        controller=controller_name,
        config=config,
        outcome=outcome,
        deliveries=tuple(deliveries),
        events=tuple(log.events),
        sim_time_s=sim.t,
        wall_time_s=time.perf_counter() - wall0,
        steps=sim.steps,
        trajectory=np.asarray(poses, dtype=float).reshape(-1, 3),
        dt=dt,
    )


def _outcome(
    deliveries: list[DeliveryRecord], delivered: set[int], targets: tuple[int, ...], finished: bool, off_map: bool
) -> str:
    if any(not d.correct for d in deliveries):
        return "wrong_delivery"
    if delivered == set(targets):
        return "success"
    if off_map:
        return "left_map"
    return "missed" if finished else "timeout"
