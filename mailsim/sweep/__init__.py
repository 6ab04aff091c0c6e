"""Sweeps: many seeded episodes over a grid of settings, streamed to a table and summarised.

:func:`run_sweep` is what ``mailsim sweep`` calls. The data flow, one module each::

    --vary ──grid──▶ cells ──plan──▶ one Config per cell, spec ──seeds──▶ (cell, episode, seed) tasks
         ──backends──▶ worker: run_episode ─▶ row ──table──▶ OUT (streamed, flushed; sorted at the end)
         ──stats──▶ per-cell summary ──plot──▶ PNG

The result does not depend on the worker count, the backend or interruptions: every episode's seed
is derived from the root seed and its (cell, episode) alone, and the finished table is sorted.
The library never prints; it reports progress through a callback.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import AbstractContextManager
from pathlib import Path
from typing import Any

import numpy as np

from mailsim.errors import MailsimError, OutputError, param
from mailsim.frozen import frozen
from mailsim.messages import Event
from mailsim.rng import fresh_seed
from mailsim.sweep import backends, worker
from mailsim.sweep.backends import SweepError, WorkerDied
from mailsim.sweep.grid import Grid, json_value, parse_vary
from mailsim.sweep.plan import BATCH_DEFAULT, Plan, prepare
from mailsim.sweep.plot import plot_sweep
from mailsim.sweep.seeds import episode_seed
from mailsim.sweep.spec import check_same, read_sidecar, sidecar_path, write_sidecar
from mailsim.sweep.stats import CellStats, cell_stats, wilson
from mailsim.sweep.table import COLUMNS, TableFile
from mailsim.sweep.worker import Row, Task
from mailsim.task import Targets

__all__ = [
    "BATCH_DEFAULT",
    "COLUMNS",
    "CellStats",
    "CellSummary",
    "Grid",
    "PlanRun",
    "SweepError",
    "SweepInterrupted",
    "SweepProgress",
    "SweepResult",
    "WorkerDied",
    "cell_stats",
    "episode_seed",
    "parse_vary",
    "run_plan",
    "run_sweep",
    "wilson",
]


@frozen
class SweepProgress:
    """Where a sweep is: sent once before the first episode and after every finished one."""

    total: int
    """episodes in the whole sweep"""
    done: int
    """episodes in the table, including those found there when resuming"""
    resumed: int
    """episodes found in the table when the sweep started"""
    errors: int
    """episodes that crashed, in this run"""
    seed: int
    seed_drawn: bool
    """the root seed was drawn, not given"""


ProgressCallback = Callable[[SweepProgress], None]


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C during a sweep: every finished episode is in the table, which ``--resume`` continues."""

    def __init__(self, out: Path, done: int, total: int) -> None:
        super().__init__(f"{done} of {total} episodes are in {out}")
        self.out, self.done, self.total = out, done, total


@frozen
class CellSummary:
    """One cell of a sweep: its varied values, its episodes' statistics and how to replay one of them."""

    cell: int
    values: dict[str, Any]
    """the cell's value of each varied key"""
    stats: CellStats
    reproduce: str
    """``mailsim run`` command replaying an episode of this cell; put its ``seed`` for SEED"""

    def to_json(self) -> dict[str, Any]:
        values = {k: json_value(v) for k, v in self.values.items()}
        return {"cell": self.cell, "values": values, **self.stats.to_json(), "reproduce": self.reproduce}


@frozen
class SweepResult:
    """A finished sweep: what it ran, the table it wrote, its grid and each cell's summary."""

    spec: dict[str, Any]
    out: Path
    grid: Grid
    cells: tuple[CellSummary, ...]
    complete: bool
    """every (cell, episode) is in the table exactly once"""
    ran: int
    """episodes run by this call"""
    resumed: int
    """episodes that were already in the table"""
    wall_time_s: float
    plot: Path | None
    plot_panels: tuple[str, ...]

    @property
    def episodes(self) -> int:
        return sum(c.stats.episodes for c in self.cells)

    @property
    def errors(self) -> int:
        return sum(c.stats.errors for c in self.cells)

    def to_json(self) -> dict[str, Any]:
        """The ``mailsim sweep --json`` object."""
        return {
            "spec": self.spec,
            "out": str(self.out),
            "complete": self.complete,
            "episodes": self.episodes,
            "ran": self.ran,
            "resumed": self.resumed,
            "errors": self.errors,
            "wall_time_s": round(self.wall_time_s, 3),
            "plot": None if self.plot is None else str(self.plot),
            "columns": [*self.grid.keys, *COLUMNS],
            "cells": [c.to_json() for c in self.cells],
        }


def run_sweep(
    *,
    map_path: str | Path,
    targets: Targets,
    episodes: int,
    out: str | Path,
    vary: Sequence[str] = (),
    sets: Sequence[str] = (),
    noise: str | None = None,
    max_time: float | None = None,
    controller: str = "seed",
    planner: str | None = None,
    seed: int | None = None,
    resume: bool = False,
    backend: str = "local",
    workers: int | None = None,
    address: str | None = None,
    plot: str | Path | None = None,
    progress: ProgressCallback | None = None,
    chunk_size: int | None = None,
    batch: int = BATCH_DEFAULT,
    record_failures: str | Path | None = None,
    log_line: Callable[[Event], str | None] | None = None,
) -> SweepResult:
    """Run ``episodes`` seeded episodes in every cell of the ``vary`` grid and summarise them.

    Every input is checked before the first episode runs; rows stream to ``out`` as episodes finish.

    Args:
        map_path: the map file.
        targets: office ids to deliver to in every episode, or ``RandomTargets(k)``: k drawn from each
            episode's seed (the table then has a ``targets`` column).
        episodes: episodes per cell; each one's seed derives from ``seed`` and its (cell, episode).
        out: the table, ``.csv``, ``.jsonl`` or ``.parquet`` (with pyarrow); its spec is kept beside it.
        vary: ``KEY=V1,V2,...`` texts; the grid is their product.
        sets: ``KEY=VALUE`` texts applied to every cell.
        noise: a noise preset or YAML file.
        max_time: ``sim.max_time`` of every episode, seconds.
        controller: a controller spec (see :class:`~mailsim.control.registry.ControllerSpec`).
        planner: the seed controller's planner (``controller.planner``): a name or ``module:Class``.
        seed: the root seed; drawn (and reported through ``progress``) when None.
        resume: continue an existing table made by the same spec; without it an existing ``out`` is
            refused.
        backend: ``"local"`` (this process for ``workers=1``, else a process pool) or ``"dask"`` (the
            cluster at ``address``, or a new local one).
        workers: worker processes; default one per core.
        address: a Dask scheduler's address.
        plot: a PNG of success against each varied key (needs matplotlib).
        progress: called once before the first episode and after every finished one.
        chunk_size: episodes per task; by default it adapts so that a task takes about 0.25 s, and
            holds two batches' worth once ``batch`` > 1.
        batch: episodes a worker advances in lock-step (one physics space and one camera gather for
            all of them); the rows are the same for every batch size.
        record_failures: a folder (made if missing) where each episode run now that does not succeed (a
            crash included) is recorded, as the ROS 2 bag ``cellC-seedS/`` (see :mod:`mailsim.record`); the
            rows are the same with or without it.
        log_line: the text of an event's line in a recording's ``/rosout`` (the run's log).

    Returns:
        The per-cell summary; the table on disk is sorted and complete.

    Raises:
        MailsimError: bad input (naming the parameter), before any episode runs.
        SweepInterrupted: Ctrl-C; every finished episode is in the table, which ``resume`` continues.
        WorkerDied: a worker process died; every finished episode is in the table, which ``resume`` continues.
        SweepError: the cluster could not be reached.
    """
    wall0 = time.perf_counter()
    plan = prepare(
        map_path=map_path,
        targets=targets,
        episodes=episodes,
        out=out,
        vary=vary,
        sets=sets,
        noise=noise,
        max_time=max_time,
        controller=controller,
        planner=planner,
        resume=resume,
        backend=backend,
        workers=workers,
        address=address,
        plot=plot,
        batch=batch,
        record_failures=record_failures,
        log_line=log_line,
    )
    done = run_plan(plan, seed=seed, progress=progress, chunk_size=chunk_size)
    table, seed, complete = plan.table, done.seed, done.complete
    ran, resumed, spec = done.ran, done.resumed, done.spec
    summaries = _summaries(plan, table, seed)
    panels: tuple[str, ...] = ()
    if plan.plot is not None:
        panels = tuple(plot_sweep(plan.plot, plan.grid, [c.stats for c in summaries], title=plan.title()))
    return SweepResult(
        spec=spec,
        out=table.out,
        grid=plan.grid,
        cells=tuple(summaries),
        complete=complete,
        ran=ran,
        resumed=resumed,
        wall_time_s=time.perf_counter() - wall0,
        plot=plan.plot,
        plot_panels=panels,
    )


@frozen
class PlanRun:
    """What :func:`run_plan` did: the table on disk is sorted, and complete when :attr:`complete`."""

    seed: int
    seed_drawn: bool
    spec: dict[str, Any]
    complete: bool
    ran: int
    """episodes run by this call"""
    resumed: int
    """episodes that were already in the table"""


def run_plan(
    plan: Plan,
    *,
    seed: int | None = None,
    progress: ProgressCallback | None = None,
    chunk_size: int | None = None,
) -> PlanRun:
    """Run the episodes of a checked ``plan`` that its table does not hold yet, and finish the table.

    This is the engine under ``sweep`` and ``grade``: the table's spec is matched first when it exists (a
    ``resume``), every row found is checked to be this plan's (its seed included), and only the missing
    episodes run, on the plan's backend.
    """
    table = plan.table
    existing = table.exists()
    drawn = complete = False
    if existing:
        stored, complete = read_sidecar(table.out)
        if seed is None:
            seed = stored.get("seed")
            if not isinstance(seed, int):
                raise OutputError(f"{param('resume')}: {table.out}: its spec has no seed; pass {param('seed')}")
        check_same(stored, plan.spec(seed), table.out)
    elif seed is None:
        seed, drawn = fresh_seed(), True
    if isinstance(seed, bool) or seed < 0:
        raise MailsimError(f"{param('seed')} {seed}: expected a non-negative integer")
    spec = plan.spec(seed)

    most = max((plan.episodes_in(cell) for cell in range(plan.cells)), default=0)
    done = np.zeros((plan.cells, most), dtype=bool)
    if existing:
        for cell, episode, row_seed in table.scan():
            if not (0 <= cell < plan.cells and 0 <= episode < plan.episodes_in(cell)):
                raise OutputError(
                    f"{param('resume')}: {table.out}: row (cell {cell}, episode {episode}) is not in this sweep"
                )
            expected = episode_seed(seed, plan.seed_cell(cell), episode)
            if row_seed != expected:  # a row of another sweep, pasted in or edited
                raise OutputError(
                    f"{param('resume')}: {table.out}: row (cell {cell}, episode {episode}) has seed {row_seed}, "
                    f"not this sweep's {expected}"
                )
            done[cell, episode] = True
    resumed = int(done.sum())

    ran = 0
    if resumed < plan.total or not (existing and complete):
        if plan.job.record_failures is not None:
            Path(plan.job.record_failures).mkdir(exist_ok=True)
        ran = _run(plan, table, spec, seed, done, resumed, drawn, existing, progress, chunk_size)
        rows = table.finalize()
        complete = rows == plan.total
        write_sidecar(table.out, spec, complete=complete)
    return PlanRun(seed=seed, seed_drawn=drawn, spec=spec, complete=complete, ran=ran, resumed=resumed)


def _run(
    plan: Plan,
    table: TableFile,
    spec: dict[str, Any],
    seed: int,
    done: np.ndarray,
    resumed: int,
    drawn: bool,
    existing: bool,
    progress: ProgressCallback | None,
    chunk_size: int | None,
) -> int:
    """Run the episodes not yet in the table; returns how many ran."""
    if resumed == plan.total:  # all there, only the finishing is missing: no workers needed
        return 0
    tasks = (
        (cell, episode, episode_seed(seed, plan.seed_cell(cell), episode))
        for cell in range(plan.cells)
        for episode in range(plan.episodes_in(cell))
        if not done[cell, episode]
    )
    chunker = _Chunker(tasks, chunk_size)
    if chunk_size is None and plan.job.batch > 1 and worker.lockstep_pays():
        # Rows' wall times are shared by the batch, so they cannot size chunks; a chunk holds two
        # batches (slots refill from it), fewer when that would leave workers idle.
        chunker.fixed = max(1, min(2 * plan.job.batch, -(-(plan.total - resumed) // (2 * plan.workers))))
    backend: AbstractContextManager[backends.Runner]
    if plan.workers == 1 and plan.backend == "local" and not plan.isolated:
        worker.prime(plan.job, plan.world)
        chunker.fixed = 1
        backend = backends.inprocess(plan.job)
    elif plan.backend == "local":
        backend = backends.pool(plan.job, plan.workers)
    else:
        backend = backends.dask(plan.job, plan.workers, plan.address)
    values = [plan.values(c) for c in range(plan.cells)]
    count, errors = resumed, 0

    def report() -> None:
        if progress is not None:
            progress(SweepProgress(plan.total, count, resumed, errors, seed, drawn))

    with backend as run:  # workers are up (or reachable) before the table is touched
        write_sidecar(table.out, spec, complete=False)
        if not existing:
            table.create()
        report()
        try:
            with table.writer() as writer:
                for rows in run(chunker):
                    for row in rows:
                        writer.write({**values[row["cell"]], **row})
                        count += 1
                        errors += bool(row["error"])
                        report()
                    chunker.observe(rows)
        except KeyboardInterrupt:
            raise SweepInterrupted(table.out, count, plan.total) from None
        except backends.WorkerDied as exc:
            exc.out, exc.done, exc.total = table.out, count, plan.total
            raise
        except MailsimError as exc:
            if worker.is_bad_input(exc) and not existing:  # refused as if before the first episode: no file left
                for path in (table.stream, table.out, sidecar_path(table.out)):
                    path.unlink(missing_ok=True)
            raise  # a resumed table keeps its rows, and its spec still says it is not complete
    return count - resumed


class _Chunker:
    """Groups tasks into chunks sized so that one takes about ``TARGET_S`` of a worker's time.

    The size only changes how often rows come back, never what they hold.
    """

    TARGET_S = 0.25
    MAX = 64

    def __init__(self, tasks: Iterator[Task], fixed: int | None) -> None:
        self.tasks, self.fixed = tasks, fixed
        self._time, self._n = 0.0, 0

    def observe(self, rows: Sequence[Row]) -> None:
        for row in rows:
            self._time += float(row["wall_time_s"])
            self._n += 1

    @property
    def size(self) -> int:
        if self.fixed is not None:
            return self.fixed
        if self._n == 0:
            return 1
        mean = max(self._time / self._n, 1e-6)
        return max(1, min(self.MAX, int(self.TARGET_S / mean)))

    def __iter__(self) -> Iterator[list[Task]]:
        while True:
            chunk = list(itertools.islice(self.tasks, self.size))
            if not chunk:
                return
            yield chunk


def _summaries(plan: Plan, table: TableFile, seed: int) -> list[CellSummary]:
    by_cell: dict[int, CellStats] = {}
    for cell, rows in itertools.groupby(table.rows(), key=lambda r: int(r["cell"])):
        by_cell[cell] = cell_stats(rows)
    empty = cell_stats([])
    return [
        CellSummary(
            cell=cell,
            values=dict(zip(plan.grid.keys, plan.grid.values(cell), strict=True)),
            stats=by_cell.get(cell, empty),
            reproduce=plan.reproduce(cell),
        )
        for cell in range(plan.cells)
    ]
