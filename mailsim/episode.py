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
import numbers
import operator
import time
from collections import deque
from collections.abc import Callable, Sequence
from types import TracebackType
from typing import Any, NamedTuple, NoReturn, Protocol

import numpy as np

from mailsim._version import __version__
from mailsim.camera import single_threaded_blas
from mailsim.config import Config, to_dict
from mailsim.control.base import Controller, ControllerContext, MessageSink
from mailsim.errors import ContractError
from mailsim.frozen import frozen
from mailsim.localize import most_likely
from mailsim.messages import (
    Action,
    CameraReading,
    Delivery,
    Direction,
    EndReason,
    Event,
    EventKind,
    Odometry,
    OfficeSpot,
    Outcome,
)
from mailsim.rng import SeedLike, stream
from mailsim.robot import Pose
from mailsim.sim import Lockstep, Simulation, World
from mailsim.task import OUTCOMES, DeliveryRecord, DeliveryTask, RandomTargets, Targets
from mailsim.task import check_targets as _check_targets

__all__ = [
    "OUTCOMES",
    "DeliveryRecord",
    "Episode",
    "EpisodeResult",
    "Event",
    "Observer",
    "Step",
    "check_targets",
    "run_episode",
    "step_together",
]


@frozen(eq=False)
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
    ended: EndReason = EndReason.DONE
    """why the episode stopped: the controller said done, the time limit, or the robot left the map"""
    delivery_confidence: float | None = None
    """the belief at which the controller said it delivers (its ``delivery_confidence``), or None
    when it did not say; pictures draw this threshold and no other"""
    done_is_finish: bool = True
    """the controller's ``done`` marks when it finished its task; False for one whose ``done`` comes later
    (its ``done_is_finish = False``: the ROS bridge's, ``ros.settle_time`` after a node's last delivery)"""

    @property
    def finish_time_s(self) -> float | None:
        """When the task was finished, simulated seconds; None unless the episode succeeded.

        The time the controller said done; for a controller that never says done (the episode ran to
        ``sim.max_time``), or whose done is not when it finished (:attr:`done_is_finish`), the time of its
        last delivery.
        """
        if not self.success:
            return None
        if self.ended is EndReason.DONE and self.done_is_finish:
            return self.sim_time_s
        return max(d.t for d in self.deliveries if d.correct)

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
            "config": to_dict(self.config, _sections_read(self.controller)),
            "events": [e.to_json() for e in self.events],
            "end_reason": str(self.ended),
            "finish_time_s": None if (finish := self.finish_time_s) is None else round(finish, 6),
        }


def _sections_read(controller: str | None) -> tuple[str, ...] | None:
    """The config sections of its own (a scheme's) that the controller named ``controller`` reads; None for a
    result of no named controller, which lists them all."""
    if controller is None:
        return None
    from mailsim.control.registry import ControllerSpec
    from mailsim.errors import MailsimError

    try:
        return ControllerSpec.parse(controller).sections()
    except MailsimError:  # a name only its maker could read: it reads no scheme's sections
        return ()


def check_targets(world: World, targets: Targets) -> tuple[int, ...] | RandomTargets:
    """``targets`` as a tuple, or a :class:`~mailsim.errors.UsageError` naming an id ``world`` lacks;
    :class:`~mailsim.task.RandomTargets` as they are, once the map is known to have that many offices."""
    n = len(world.spec.offices)
    if isinstance(targets, RandomTargets):
        return targets.check(n)
    return _check_targets(targets, n, world.spec.shown)


def draw_targets(world: World, targets: Targets, seed: SeedLike) -> tuple[int, ...]:
    """The episode's targets: ``targets`` checked, or drawn from ``seed``'s ``targets`` stream."""
    checked = check_targets(world, targets)
    if isinstance(checked, RandomTargets):
        return checked.draw(stream(seed, "targets"), len(world.spec.offices))
    return checked


class Observer(Protocol):
    """What watches an episode as it runs (a recorder): it is shown each step, each event and each ROS message,
    and changes nothing. An :class:`Episode` given one calls it; given none, it pays nothing for it."""

    def stepped(self, t: float, pose: Pose, action: Action | None, reading: CameraReading) -> None:
        """At time ``t`` the robot stands at ``pose`` after driving ``action`` for a step (None: the start, before
        the first step), and the camera reads ``reading``."""

    def event(self, event: Event) -> None:
        """``event`` was recorded (with its ground truth), as it happened."""

    def message(self, t: float, topic: str, type_name: str, msg: dict[str, Any]) -> None:
        """The controller sent or received a ROS message at ``t`` (see :data:`~mailsim.control.base.MessageSink`)."""


class _Log:
    """The episode's :class:`~mailsim.control.base.Recorder`: events with ground truth added."""

    def __init__(
        self,
        sim: Simulation,
        controller_name: str = "",
        on_event: Callable[[Event], None] | None = None,
        observer: Observer | None = None,
    ) -> None:
        self.sim = sim
        self.events: list[Event] = []
        self.controller_name = controller_name
        self._on_event = on_event
        self._observer = observer
        self._colour_of = [o.colour for o in sim.world.spec.offices]
        self._names = sim.world.spec.colour_names

    def add(self, event: Event) -> None:
        """Record ``event`` and pass it on as it happens."""
        self.events.append(event)
        if self._on_event is not None:
            self._on_event(event)
        if self._observer is not None:
            self._observer.event(event)

    def detected(self, t: float) -> None:
        self.add(Event(t, EventKind.DETECTED, {"true_office": self.sim.camera_office()}))

    def _broken(self, call: str, what: str, expected: str) -> NoReturn:
        raise ContractError(f"controller {self.controller_name!r}: recorder.{call} {what}; expected {expected}")

    def measured(self, t: float, colour: str, rgb: Sequence[float], belief: np.ndarray) -> None:
        if not (isinstance(colour, str) and colour in self._names):
            index: Any = colour  # an int by mistake: say which colour it indexes
            hint = (
                f" (palette index {index} is {self._names[index]!r})" if _index_below(index, len(self._names)) else ""
            )
            self._broken(
                f"measured(t={t:.2f}, colour={colour!r}, ...)",
                f"got a colour that is not the map's{hint}",
                f"a colour name, one of {', '.join(self._names)}: ctx.colour_names[index]",
            )
        if len(belief) != len(self._colour_of):
            self._broken(
                f"measured(t={t:.2f}, ..., belief=...)",
                f"got {len(belief)} probabilities",
                f"one per office, {len(self._colour_of)}, in map order",
            )
        true = self.sim.camera_office()
        true_colour = self._colour_of[true] if true is not None else None
        office, confidence = most_likely(belief)
        self.add(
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
        self.add(Event(t, EventKind.STATE, {"state": name}))

    def turned(self, t: float, direction: Direction) -> None:
        self.add(Event(t, EventKind.TURNED, {"direction": str(direction)}))

    def log(self, t: float, node: str, level: str, text: str, process: str | None = None) -> None:
        data = {"node": node, "level": level, "text": text}
        if process is not None:
            data["process"] = process
        self.add(Event(t, EventKind.LOG, data))


def _probability(value: object) -> bool:
    """Whether ``value`` is a probability (a normalised belief's largest entry may round a hair past 1)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return False
    return 0.0 <= float(value) <= 1.0 + 1e-9


def _index_below(value: object, n: int) -> bool:
    """Whether ``value`` is an integer (Python's or numpy's) in ``[0, n)``."""
    try:
        return 0 <= operator.index(value) < n  # type: ignore[arg-type]
    except TypeError:
        return False


def controller_context(
    sim: Simulation, targets: tuple[int, ...], recorder: _Log, messages: MessageSink | None = None
) -> ControllerContext:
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
        odometry=_odometry(sim),
        messages=messages,
    )


def _odometry(sim: Simulation) -> Callable[[], Odometry]:
    """``sim``'s wheel odometry: the robot's pose in the frame of its start pose (taken now, at the reset), and
    the velocity it was last driven at."""
    x0, y0, theta0 = sim.pose
    cos0, sin0 = math.cos(theta0), math.sin(theta0)

    def now() -> Odometry:
        x, y, theta = sim.pose
        dx, dy = x - x0, y - y0
        heading = math.remainder(theta - theta0, math.tau)
        return Odometry(cos0 * dx + sin0 * dy, cos0 * dy - sin0 * dx, heading, sim.robot.v, sim.robot.w)

    return now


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


_step = Step._make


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
        lockstep: step this episode together with others on the same world (see :func:`step_together`).
        on_event: called with each event as it is recorded, from the controller's first report on (the CLI
            keeps the log lines so, and a crash leaves the log up to it).
        observer: shown the start and every step, every event and every ROS message the controller hands to
            :attr:`ControllerContext.messages <mailsim.control.base.ControllerContext.messages>` (a recorder:
            see :class:`Observer`).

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
        lockstep: Lockstep | None = None,
        on_event: Callable[[Event], None] | None = None,
        observer: Observer | None = None,
    ) -> None:
        self.task = task = DeliveryTask(draw_targets(world, targets, seed), config.sim.max_time, config.sim.dt)
        self._max_steps = task.max_steps
        self._wall0 = time.perf_counter()
        self.world, self.config, self.seed, self.controller_name = world, config, seed, controller_name
        self.sim = sim = Simulation(world, config) if lockstep is None else lockstep.simulation(config)
        self.reading = sim.reset(seed)
        self._observer = observer
        if observer is not None:
            observer.stepped(sim.t, sim.pose, None, self.reading)
        self._log = _Log(sim, controller_name, on_event, observer)
        self.context = controller_context(
            sim, self.task.targets, self._log, None if observer is None else observer.message
        )
        self._poses: list[Pose] | None = [sim.pose] if record_trajectory else None
        self._recent: deque[Pose] = deque([sim.pose], maxlen=RECENT_STEPS)
        self.terminated = sim.off_map  # a start past the floor's edge ends the episode before it begins
        self.truncated = False
        self.done = self.terminated
        """terminated or truncated: no more steps"""
        self._finished = False
        self._result: EpisodeResult | None = None
        # No office patch hides the line for longer than its length plus the footprint's.
        self._lost_after = max(o.length for o in world.spec.offices) + config.camera.length
        self._line_seen_t = 0.0
        self._dark_m = 0.0
        self._lost: Event | None = None
        self.controller = controller
        self._delivery_confidence: float | None = None
        scored = getattr(controller, "scored", None)
        self._scored: Callable[[DeliveryRecord], None] | None = scored if callable(scored) else None
        self._done_is_finish = getattr(controller, "done_is_finish", True) is not False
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

    def play(self) -> EpisodeResult:
        """Ask the controller for an action at every step until the episode is over; close it; the result.

        Raises:
            RuntimeError: the episode has no controller (its actions come from outside: :meth:`step` it).
        """
        controller = self.controller
        if controller is None:
            raise RuntimeError("this episode's actions come from outside: step() it")
        act, step, sim = controller.act, self.step, self.sim
        dt = sim.dt
        while not self.done:
            step(act(self.reading, sim.steps * dt))  # self.t, without its two property calls a step
        self.close()  # before scoring, so that what the controller reports as it closes is in the result
        return self.result()

    def step(self, action: Action) -> Step:
        """Apply ``action`` at time :attr:`t`: score its delivery, then drive one step unless it says done.

        Raises:
            RuntimeError: the episode is already over.
        """
        reward, ended = self._begin(action)
        if ended is not None:
            return ended
        return self._moved(self.sim.step(action), reward, action)

    def _begin(self, action: Action) -> tuple[float, Step | None]:
        """The first half of a step: the delivery's reward, and the step itself if the action ends the episode."""
        if self.done:
            raise RuntimeError("the episode is over; its result() is ready")
        if action.__class__ is not Action:
            self._check_type(action)
        try:
            finite = -math.inf < action.v < math.inf and -math.inf < action.w < math.inf
        except TypeError:
            finite = False
        if not finite:
            self._broken(f"returned v={action.v!r}, w={action.w!r}", "finite numbers (m/s, rad/s)")
        reward = 0.0 if action.deliver is None else self._score(action.deliver)
        if action.done:
            self._finished = self.terminated = self.done = True
            return reward, Step(self.reading, reward, True, False)
        return reward, None

    def _moved(self, reading: CameraReading, reward: float, action: Action) -> Step:
        """The second half of a step, once the simulation has moved and read ``reading``."""
        sim = self.sim
        pose = sim._pose  # sim.pose, without the property call a step
        self.reading = reading
        if self._observer is not None:
            self._observer.stepped(sim.t, pose, action, reading)
        self._recent.append(pose)
        if reading.line_idx == 0:
            self._dark(abs(sim.robot.v) * sim.dt)  # the speed driven: the command within the robot's limits
        elif self._dark_m:
            self._line_found()
        if self._poses is not None:
            self._poses.append(pose)
        if sim.off_map:
            self.terminated = self.done = True
            return Step(reading, reward, True, False)
        if sim.steps >= self._max_steps:
            self.truncated = self.done = True
            return Step(reading, reward, False, True)
        return _step((reading, reward, False, False))  # the common case, without the Python-level __new__

    def _dark(self, driven_m: float) -> None:
        """A step without the line: once driven farther than a patch hides it, the line is lost."""
        if not self._dark_m:
            self._line_seen_t = self.sim.t - self.sim.dt
        self._dark_m += driven_m
        if self._lost is None and self._dark_m > self._lost_after:
            self._lost = Event(
                self.sim.t,
                EventKind.LINE_LOST,
                {"since": round(self._line_seen_t, 6), "distance_m": round(self._dark_m, 3), "found_at": None},
            )
            self._log.add(self._lost)

    def _line_found(self) -> None:
        self._dark_m = 0.0
        if self._lost is not None:
            self._lost.data["found_at"] = round(self.sim.t, 6)
            self._lost = None

    def _who(self) -> str:
        """Who answered the step: the controller by name, or the caller of :meth:`step`."""
        if self.controller is None:
            return "Episode.step: the action"
        return f"controller {self.controller_name!r}: act"

    def _broken(self, what: str, expected: str) -> NoReturn:
        raise ContractError(f"{self._who()}(reading, t={self.sim.t:.2f}) {what}; expected {expected}")

    def _check_type(self, action: object) -> None:
        if not isinstance(action, Action):
            got = type(action).__name__
            self._broken(
                f"returned {got} {action!r}"[:200],
                "an Action(v, w, deliver=None, done=False) from mailsim.messages",
            )

    def _score(self, claim: object) -> float:
        """Score a delivery claimed now; its reward."""
        n = len(self.world.spec.offices)
        if not isinstance(claim, Delivery):
            self._broken(
                f"returned deliver={claim!r}"[:200],
                "deliver=Delivery(target, believed, confidence) from mailsim.messages, or None",
            )
        if not (claim.target is None or _index_below(claim.target, n)):  # None: the nearest pending target
            self._broken(
                f"delivered for office {claim.target!r}",
                f"an office id of {self.world.spec.name}, 0-{n - 1}, or None for the nearest pending target",
            )
        believed = claim.believed
        if not (believed is None or (not isinstance(believed, bool) and _index_below(believed, n))):
            self._broken(
                f"delivered believing office {believed!r}",
                f"the office id it believes it is at, 0-{n - 1}, or None",
            )
        confidence = claim.confidence
        if not (confidence is None or _probability(confidence)):
            self._broken(f"delivered with confidence {confidence!r}", "a probability, 0-1, or None")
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
        self._log.add(Event(t, EventKind.DELIVERED, record.fields()))
        if self._scored is not None:
            self._scored(record)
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
        self._log.add(Event(sim.t, EventKind.END, {"outcome": str(outcome)}))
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
            delivery_confidence=self._told_confidence(),
            done_is_finish=self._done_is_finish,
            ended=EndReason.LEFT_MAP if sim.off_map else EndReason.DONE if self._finished else EndReason.TIME_LIMIT,
        )
        return self._result

    def _told_confidence(self) -> float | None:
        """The controller's ``delivery_confidence``, if it has a number there (read before it is closed)."""
        if self.controller is not None:
            told = getattr(self.controller, "delivery_confidence", None)
            ok = isinstance(told, int | float) and not isinstance(told, bool) and 0 <= told <= 1
            self._delivery_confidence = float(told) if ok else None  # type: ignore[arg-type]
        return self._delivery_confidence

    def close(self) -> None:
        """Close the controller (its ``close()``, if it has one); once, however the episode ended."""
        self._told_confidence()
        self.sim.release()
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
    on_event: Callable[[Event], None] | None = None,
    observer: Observer | None = None,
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
        on_event: called with each event as it is recorded (see :class:`Episode`).
        observer: shown every step, event and ROS message (a recorder: see :class:`Episode`).

    With the numpy camera gather, BLAS runs on one thread during the episode (see
    :func:`~mailsim.camera.single_threaded_blas`).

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
    with (
        single_threaded_blas(),
        Episode(
            world,
            config,
            targets,
            seed,
            controller,
            controller_name=controller_name,
            record_trajectory=record_trajectory,
            on_event=on_event,
            observer=observer,
        ) as episode,
    ):
        return episode.play()


def step_together(
    lockstep: Lockstep,
    episodes: Sequence[Episode],
    actions: Sequence[Action],
    failed: Callable[[int, ContractError], None] | None = None,
) -> list[Step | None]:
    """Apply each action to its episode, as :meth:`Episode.step` does, moving them all in one ``lockstep``.

    Every episode must have been made with ``lockstep`` and not be over; those that end in this step
    leave the lockstep's space. Each gets the step it would have got alone, to the bit.

    An action its episode refuses (a :class:`~mailsim.errors.ContractError`: not an Action, not finite, a
    delivery for no office) raises, unless ``failed`` is given: it is then told the episode's index and the
    exception, the episode leaves the space and its step is None, and the others move on.
    """
    steps: list[Step | None] = []  # None: moving this step (or refused, if in ``refused``)
    moving: list[tuple[Episode, Action, float]] = []
    refused: set[int] = set()
    for k, (episode, action) in enumerate(zip(episodes, actions, strict=True)):
        try:
            reward, ended = episode._begin(action)
        except ContractError as exc:
            if failed is None:
                raise
            failed(k, exc)
            episode.sim.release()
            refused.add(k)
            steps.append(None)
            continue
        steps.append(ended)
        if ended is None:
            moving.append((episode, action, reward))
        else:
            episode.sim.release()
    readings = lockstep.step([e.sim for e, _, _ in moving], [a for _, a, _ in moving])
    moved = iter(zip(moving, readings, strict=True))
    out: list[Step | None] = []
    for k, step in enumerate(steps):
        if step is None and k not in refused:
            (episode, action, reward), reading = next(moved)
            step = episode._moved(reading, reward, action)
            if episode.done:
                episode.sim.release()
        out.append(step)
    return out
