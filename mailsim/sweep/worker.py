"""What runs in a worker: episodes of a :class:`Job`, each turned into one row of the table.

A job carries everything an episode needs, so it can be shipped to another process or machine: the
map's YAML text (the very bytes that were hashed for the sweep's spec), the targets, the controller
spec, one :class:`~mailsim.config.Config` per cell. A worker builds the :class:`~mailsim.sim.World`
and resolves the controller once per job and keeps them for every chunk it runs; a controller that says
it is ``reusable`` is made once and reset for each episode, any other is made anew for each.

An exception from the controller or the simulation ends only its own episode: the row records it in
``error`` and the worker goes on with the next.
"""

from __future__ import annotations

import os
import signal
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from mailsim.config import Config
from mailsim.control.base import Controller
from mailsim.control.registry import ControllerSpec, make_controller
from mailsim.episode import EpisodeResult, run_episode
from mailsim.sim import World
from mailsim.source import parse_yaml
from mailsim.task import RandomTargets
from mailsim.world.mapspec import map_from_document

__all__ = ["Job", "Task", "episode_row", "error_row", "init_worker", "run_chunk", "run_tasks"]

Task = tuple[int, int, int]
"""(cell, episode, seed)"""

Row = dict[str, Any]


@dataclass(frozen=True, eq=False)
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


_worlds: dict[str, World] = {}
_factories: dict[str, Callable[[], Controller]] = {}
_job: Job | None = None


def _world(job: Job) -> World:
    world = _worlds.get(job.map_sha256)
    if world is None:
        world = World.from_spec(map_from_document(parse_yaml(job.map_text, job.map_name)))
        _worlds.clear()  # one map at a time: a long-lived Dask worker must not collect floors
        _worlds[job.map_sha256] = world
    return world


def _factory(job: Job) -> Callable[[], Controller]:
    """A factory of controllers for ``job``: one kept instance if it is reusable, else a new one each call."""
    factory = _factories.get(job.controller)
    if factory is None:
        spec = ControllerSpec.parse(job.controller)
        load = spec.load()
        first = make_controller(load, spec.text)
        factory = (lambda: first) if spec.reusable(first) else load
        _factories.clear()  # one job's controller at a time, like the world
        _factories[job.controller] = factory
    return factory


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


def run_tasks(job: Job, tasks: Sequence[Task]) -> list[Row]:
    """Run ``tasks`` one after another; one row each, in order."""
    world, factory = _world(job), _factory(job)
    drawn = isinstance(job.targets, RandomTargets)
    rows = []
    for cell, episode, seed in tasks:
        wall0 = time.perf_counter()
        try:
            result = run_episode(
                world,
                job.configs[cell],
                job.targets,
                seed,
                factory(),
                controller_name=job.controller,
                record_trajectory=False,
            )
        except (Exception, SystemExit) as exc:  # user controllers may raise anything, even exit()
            rows.append(error_row(cell, episode, seed, exc, time.perf_counter() - wall0, drawn))
        else:
            rows.append(episode_row(result, cell, episode, seed, drawn))
    return rows


def init_worker(job: Job) -> None:
    """Initializer of a pool process: keep ``job``, build its world, leave Ctrl-C to the parent, and
    exit when the parent is gone (a pool worker would otherwise wait for work forever after the
    parent is killed with ``kill -9``)."""
    global _job
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_exit_with_parent, args=(os.getppid(),), daemon=True).start()
    _job = job
    _world(job)
    _factory(job)


def _exit_with_parent(parent: int, period_s: float = 0.5) -> None:
    while os.getppid() == parent:
        time.sleep(period_s)
    os._exit(1)


def run_chunk(tasks: Sequence[Task]) -> list[Row]:
    """Run ``tasks`` of the job given to :func:`init_worker`."""
    if _job is None:
        raise RuntimeError("run_chunk called in a process that init_worker did not set up")
    return run_tasks(_job, tasks)
