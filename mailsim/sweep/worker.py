"""What runs in a worker: episodes of a :class:`Job`, each turned into one row of the table.

A job carries everything an episode needs, so it can be shipped to another process or machine: the
map's YAML text (the very bytes that were hashed for the sweep's spec), the targets, the controller
spec, one :class:`~mailsim.config.Config` per cell, and the batch size. A worker builds the
:class:`~mailsim.sim.World` and resolves the controller once per job and keeps them for every chunk it
runs; a controller that says it is ``reusable`` is made once per slot of the batch and reset for each
episode, any other is made anew for each.

Where the camera gathers with numpy, a chunk's episodes run in lock-step, ``batch`` at a time
(:class:`~mailsim.sim.Lockstep`): one pymunk space and one camera gather for all of them, each controller
asked on its own reading; an episode that ends gives its slot to the next one. An episode with no other in
flight (batch 1, the last of a chunk, or any episode where the gather is compiled: see :func:`lockstep_pays`)
runs on its own, as :func:`~mailsim.episode.run_episode` runs it. Every episode's row is the row it would
have alone, to the bit, except ``wall_time_s``, which is the wall time it was in flight (shared with the
batch).

An exception from the controller or the simulation ends only its own episode: the row records it in
``error`` and the worker goes on with the next.

A job with ``record_failures`` records every episode (:class:`~mailsim.record.Recording`, each its own in a
batch) and writes the recordings of those that did not succeed, crashes included, as ROS 2 bags named by
cell and seed (``DIR/cell2-seed123/``); the others cost only the keeping. Bad input found only once an episode runs (a
:class:`~mailsim.errors.ControllerError` that is not a :class:`~mailsim.errors.ContractError`: a ROS
node importing something mailsim does not simulate, or subscribing to the camera in a type it does not
publish) is no crash of one episode but the sweep's input: it is raised, and ends the sweep, unless the job
says to ``keep_going`` (a grade, where one submission's node that cannot run is that submission's failure).

A job's cells may differ in more than their config: a grade's cells are its targets (controllers) times its
tests, each test with a map and targets of its own (:class:`CellJob`). A worker keeps the worlds of the maps
it has met and one controller spec at a time; a controller file's modules are forgotten when the worker moves
on to another controller, so that two submissions' files of the same name never meet in one process.
"""

from __future__ import annotations

import atexit
import contextlib
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mailsim.camera as camera
from mailsim.camera import single_threaded_blas
from mailsim.config import Config
from mailsim.control.base import Controller
from mailsim.control.registry import ControllerSpec, make_controller
from mailsim.episode import Episode, EpisodeResult, step_together
from mailsim.errors import ContractError, ControllerError
from mailsim.frozen import frozen
from mailsim.messages import Event
from mailsim.record import Recording, write_record
from mailsim.sim import Lockstep, World
from mailsim.task import RandomTargets

__all__ = [
    "Job",
    "Task",
    "episode_row",
    "error_row",
    "init_worker",
    "is_bad_input",
    "lockstep_pays",
    "recording_path",
    "run_chunk",
    "run_remote",
    "run_tasks",
]

Task = tuple[int, int, int]
"""(cell, episode, seed)"""

Row = dict[str, Any]


@frozen(eq=False)
class CellJob:
    """What one cell runs when a job's cells differ in more than their config (a grade: its targets by its tests)."""

    map_text: str
    map_name: str
    map_sha256: str
    targets: tuple[int, ...] | RandomTargets
    controller: str
    """a registered name, ``module:Class``, ``/absolute/path.py:Class`` or a scheme's (``ros:...``)"""


@frozen(eq=False)
class Job:
    """One sweep's fixed inputs, as a worker needs them."""

    map_text: str
    map_name: str
    """the map's path as the user gave it; only shapes error messages"""
    map_sha256: str
    targets: tuple[int, ...] | RandomTargets
    controller: str
    """a registered name, ``module:Class`` or ``/absolute/path.py:Class``"""
    configs: tuple[Config, ...]
    """one per cell"""
    batch: int = 1
    """episodes a worker advances in lock-step"""
    cells: tuple[CellJob, ...] = ()
    """each cell's own map, targets and controller (one per cell), where they differ; empty: every cell runs
    the job's"""
    keep_going: bool = False
    """bad input an episode finds (a node mailsim cannot run) is that episode's ``error`` row, as a crash is,
    and the others go on"""
    targets_column: bool = False
    """every row has a ``targets`` column, drawn or not (a grade's tests mix both)"""
    bare_folder: bool = False
    """a pool's worker processes work in an empty folder of their own, not in the command's: a node reading its
    parent's working directory finds nothing there (a grade's seed file and rubric may lie in the command's)"""
    record_failures: str | None = None
    """the folder where the episodes that do not succeed are recorded (None: none is)"""
    log_line: Callable[[Event], str | None] | None = None
    """the text of an event's line in a recording's ``/rosout`` (see :class:`~mailsim.record.Recording`)"""

    def cell(self, cell: int) -> CellJob:
        """What ``cell`` runs."""
        if self.cells:
            return self.cells[cell]
        return CellJob(self.map_text, self.map_name, self.map_sha256, self.targets, self.controller)


_worlds: dict[str, World] = {}
_controllers: dict[str, _Controllers] = {}
_job: Job | None = None


MAPS_KEPT = 8
"""Worlds a worker keeps at once (a grade's tests on every bundled map need four)."""


def _world(job: Job | CellJob) -> World:
    world = _worlds.get(job.map_sha256)
    if world is None:
        world = World.from_text(job.map_text, job.map_name)
        while len(_worlds) >= MAPS_KEPT:  # a long-lived Dask worker must not collect floors
            del _worlds[next(iter(_worlds))]
        _worlds[job.map_sha256] = world
    return world


class _Controllers:
    """Controllers of one spec: reusable ones kept between episodes (one per slot in flight), others new each time."""

    def __init__(self, text: str) -> None:
        spec = ControllerSpec.parse(text)
        self.text, self._load = spec.text, spec.load()
        first = make_controller(self._load, spec.text)
        self.reusable = spec.reusable(first)
        self._free: list[Controller] = [first] if self.reusable else []

    def take(self) -> Controller:
        if self._free:
            return self._free.pop()
        return make_controller(self._load, self.text)

    def give_back(self, controller: Controller) -> None:
        if self.reusable:
            self._free.append(controller)

    def forget(self) -> None:
        """Drop the kept controllers and, for a controller file, the modules imported from its folder: the next
        controller file of the same name (another submission's) imports its own."""
        self._free.clear()
        spec = ControllerSpec.parse(self.text)
        if spec.kind != "file":
            return
        folder = str(Path(spec.module).resolve().parent)
        for name, module in list(sys.modules.items()):
            file = getattr(module, "__file__", None)
            if isinstance(file, str) and os.path.dirname(os.path.abspath(file)).startswith(folder):
                del sys.modules[name]
        with contextlib.suppress(ValueError):
            sys.path.remove(folder)


_broken: dict[str, BaseException] = {}
"""Controller specs of the current job that could not be made here, with why: each of their episodes fails the
same way."""
_seen: list[Job | None] = [None]
"""the job whose controllers :data:`_broken` speaks of"""


def _controllers_of(job: Job | CellJob) -> _Controllers:
    controllers = _controllers.get(job.controller)
    if controllers is None:
        failed = _broken.get(job.controller)
        if failed is not None:
            raise failed
        for kept in _controllers.values():
            kept.forget()
        _controllers.clear()  # one controller at a time, like the world
        try:
            controllers = _Controllers(job.controller)
        except (Exception, SystemExit) as exc:
            _broken[job.controller] = exc
            raise
        _controllers[job.controller] = controllers
    return controllers


def prime(job: Job, world: World) -> None:
    """Use ``world`` (already loaded from the job's map) instead of building it again."""
    _worlds.clear()
    _worlds[job.map_sha256] = world


def episode_row(result: EpisodeResult, cell: int, episode: int, seed: int, drawn: bool = False) -> Row:
    """The table's row of a finished episode (without the varied values); ``drawn`` targets get a
    ``targets`` column."""
    measured = result.measurements
    extra = {"targets": " ".join(map(str, result.targets))} if drawn else {}
    return {
        "cell": cell,
        "episode": episode,
        "seed": seed,
        "success": result.success,
        "outcome": result.outcome,
        "correct": result.correct,
        "wrong": result.wrong,
        "missed": result.missed,
        # A success's time to finish: its last delivery, for a controller that never says done.
        "sim_time_s": round(result.sim_time_s if result.finish_time_s is None else result.finish_time_s, 6),
        "start_at": round(result.start_at, 9),
        "measurements": len(measured),
        "measurements_correct": result.measurements_correct,
        "wall_time_s": round(result.wall_time_s, 6),
        "error": "",
        **extra,
    }


def error_row(cell: int, episode: int, seed: int, exc: BaseException, wall_time_s: float, drawn: bool = False) -> Row:
    """The row of an episode that crashed: the outcome is ``error``, the message on one line."""
    message = " ".join(f"{type(exc).__name__}: {exc}".split())
    extra = {"targets": None} if drawn else {}
    return {
        "cell": cell,
        "episode": episode,
        "seed": seed,
        "success": False,
        "outcome": "error",
        "correct": None,
        "wrong": None,
        "missed": None,
        "sim_time_s": None,
        "start_at": None,
        "measurements": None,
        "measurements_correct": None,
        "wall_time_s": round(wall_time_s, 6),
        "error": message,
        **extra,
    }


def is_bad_input(exc: BaseException) -> bool:
    """``exc``, raised while an episode ran, is bad input that ends the sweep rather than an ``error`` row."""
    return isinstance(exc, ControllerError) and not isinstance(exc, ContractError)


@dataclass
class _Slot:
    """An episode in flight."""

    task: Task
    episode: Episode
    controller: Controller
    recording: Recording | None = None
    map_sha256: str = ""
    """the map its lock-step batch is of"""


def recording_path(folder: str | Path, cell: int, seed: int) -> Path:
    """Where a sweep records its episode of ``cell`` and ``seed`` (a ROS 2 bag: the folder without ``.mcap``).

    >>> recording_path("failed", 2, 123)
    PosixPath('failed/cell2-seed123.mcap')
    """
    return Path(folder) / f"cell{cell}-seed{seed}.mcap"


def run_tasks(job: Job, tasks: Sequence[Task]) -> list[Row]:
    """Run ``tasks``, ``job.batch`` at a time in lock-step; one row each, in the order they finish."""
    return list(stream(job, tasks))


def run_remote(job: Job, tasks: Sequence[Task]) -> list[Row]:
    """:func:`run_tasks` in a process of a cluster's (a Dask worker): what a controller prints goes to that
    process's stderr, as from a pool's workers, not to its stdout."""
    with contextlib.redirect_stdout(sys.stderr):
        return run_tasks(job, tasks)


def lockstep_pays() -> bool:
    """Whether stepping episodes in lock-step is faster here than one by one: only where the camera gathers
    with numpy, whose per-call overhead a batch shares. The compiled gather reads a camera in one call,
    so a batch would share only one pymunk step and cost more in bookkeeping than it saves (about 13% more
    instructions an episode at batch 8: benchmarks/bench_sweep.py)."""
    return camera._footprint_sums is None


def stream(job: Job, tasks: Iterable[Task]) -> Iterator[Row]:
    """Run ``tasks``, ``job.batch`` at a time in lock-step, taking the next one as a slot frees up;
    yields each one's row as it finishes."""
    if _seen[0] is not job:  # a controller that could not be made is retried by the next job
        _broken.clear()
        _seen[0] = job
    drawn = job.targets_column or isinstance(job.targets, RandomTargets)
    rows: list[Row] = []  # finished since the last yield
    waiting = iter(tasks)
    running: list[_Slot] = []
    # cells may vary sim.dt (and a grade's cells the map); episodes step with their own
    locksteps: dict[tuple[str, float], Lockstep] = {}
    batch = max(1, job.batch) if lockstep_pays() else 1

    def fail(task: Task, exc: BaseException, wall0: float, recording: Recording | None = None) -> None:
        if is_bad_input(exc) and not job.keep_going:  # the same in every episode: the sweep's input
            raise exc
        rows.append(error_row(*task, exc, time.perf_counter() - wall0, drawn))
        if recording is not None:
            recording.crashed(exc)
            keep(task, recording)

    def keep(task: Task, recording: Recording) -> None:
        """Write the recording of ``task``, an episode that did not succeed."""
        assert job.record_failures is not None
        write_record(recording, recording_path(job.record_failures, task[0], task[2]))

    def start() -> bool:
        """Start the next task in a free slot; False when none is left."""
        task = next(waiting, None)
        if task is None:
            return False
        cell, _, seed = task
        wall0 = time.perf_counter()
        config, runs = job.configs[cell], job.cell(cell)
        try:
            world = _world(runs)
            controller = _controllers_of(runs).take()
        except (Exception, SystemExit) as exc:  # user controllers may raise anything, even exit()
            fail(task, exc, wall0)
            return True
        lockstep = locksteps.get((runs.map_sha256, config.sim.dt))
        if lockstep is None:
            lockstep = locksteps[(runs.map_sha256, config.sim.dt)] = Lockstep(world, config.sim.dt)
        recording = None if job.record_failures is None else Recording(world, config, log_line=job.log_line)
        try:
            episode = Episode(
                world, config, runs.targets, seed, controller, controller_name=runs.controller,
                record_trajectory=False, lockstep=lockstep, observer=recording,
            )  # fmt: skip
        except (Exception, SystemExit) as exc:
            fail(task, exc, wall0, recording)
            return True
        slot = _Slot(task, episode, controller, recording, runs.map_sha256)
        if episode.done:  # a start past the floor's edge
            finish(slot)
        else:
            running.append(slot)
        return True

    def finish(slot: _Slot) -> None:
        try:
            result = slot.episode.result()
            rows.append(episode_row(result, *slot.task, drawn))
        finally:
            end(slot)
        if slot.recording is not None and not result.success:
            keep(slot.task, slot.recording)

    def end(slot: _Slot) -> None:
        slot.episode.close()
        kept = _controllers.get(job.cell(slot.task[0]).controller)
        if kept is not None:  # (not when another controller was made meanwhile)
            kept.give_back(slot.controller)

    def run_alone(slot: _Slot) -> None:
        """Run ``slot``'s episode to its end on its own: what the lock-step loop would do for one
        episode, without gathering its one action into lists at every step."""
        episode, act = slot.episode, slot.controller.act
        step = episode.step
        try:
            while not episode.done:
                try:
                    step(act(episode.reading, episode.t))  # the step refuses an action that breaks the contract
                except (Exception, SystemExit) as exc:
                    fail(slot.task, exc, episode._wall0, slot.recording)
                    end(slot)
                    return
        except BaseException:  # as the lock-step loop's own ``finally`` would for a slot in it
            end(slot)
            raise
        finish(slot)

    with single_threaded_blas():
        try:
            while True:
                while len(running) < batch and start():
                    pass
                yield from rows
                rows.clear()
                if not running:
                    break
                if len(running) == 1:  # nothing to step together with (batch 1, or the last one left)
                    run_alone(running.pop())
                    continue
                acting: dict[tuple[str, float], tuple[list[_Slot], list[Any]]] = {}
                for slot in running:
                    episode = slot.episode
                    try:
                        action = slot.controller.act(episode.reading, episode.t)
                    except (Exception, SystemExit) as exc:
                        fail(slot.task, exc, episode._wall0, slot.recording)
                        end(slot)
                        continue
                    group = acting.setdefault((slot.map_sha256, episode.sim.dt), ([], []))
                    group[0].append(slot)
                    group[1].append(action)
                running = []
                for key, (slots, actions) in acting.items():
                    refused: dict[int, ContractError] = {}  # actions their episodes refused: error rows
                    step_together(locksteps[key], [s.episode for s in slots], actions, refused.__setitem__)
                    running += [s for k, s in enumerate(slots) if k not in refused and not s.episode.done]
                    for k in refused:
                        end(slots[k])
                    for k, slot in enumerate(slots):
                        if k in refused:
                            fail(slot.task, refused[k], slot.episode._wall0, slot.recording)
                        elif slot.episode.done:
                            finish(slot)
        finally:
            for slot in running:
                end(slot)


def init_worker(job: Job) -> None:
    """Initializer of a pool process: keep ``job``, build its world, leave Ctrl-C and SIGTERM to the
    parent, and exit when the parent is gone (a pool worker would otherwise wait for work forever after the
    parent is killed with ``kill -9``)."""
    global _job
    sys.stdout = sys.stderr  # what a controller prints is a log line, not the sweep's output (its table, its JSON)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    threading.Thread(target=_exit_with_parent, args=(os.getppid(),), daemon=True).start()
    _job = job
    if job.bare_folder:
        import shutil
        import tempfile

        folder = tempfile.mkdtemp(prefix="mailsim-worker-")
        os.chdir(folder)
        atexit.register(shutil.rmtree, folder, True)
    if not job.cells:  # a grade's cells build their worlds and controllers as their episodes come
        _world(job)
        _controllers_of(job)


def _exit_with_parent(parent: int, period_s: float = 0.5) -> None:
    while os.getppid() == parent:
        time.sleep(period_s)
    os._exit(1)


def run_chunk(tasks: Sequence[Task]) -> list[Row]:
    """Run ``tasks`` of the job given to :func:`init_worker`."""
    if _job is None:
        raise RuntimeError("run_chunk called in a process that init_worker did not set up")
    return run_tasks(_job, tasks)
