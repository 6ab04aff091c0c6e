"""Where episodes run: in this process, in a pool of local processes, or on a Dask cluster.

Each backend is a context manager that starts its workers (or connects to them) and yields a
:data:`Runner`: a function that takes an iterator of chunks (lists of :data:`~mailsim.sweep.worker.Task`) and yields
each chunk's rows as soon as it is done, in completion order. At most twice as many chunks as workers are in
flight, so memory stays flat however many episodes a sweep has. The rows do not depend on the
backend: each task carries its own seed, and a worker's state (the world, the controller factory)
never leaks from one episode to the next.

Ctrl-C and SIGTERM are the parent's alone: the processes a backend starts ignore both (a signal sent
to the whole process group, as ``timeout`` and batch schedulers do, reaches only the parent's
handler), and leaving a backend early (an interrupt, an error) ends the processes it started.
"""

from __future__ import annotations

import importlib
import importlib.util
import itertools
import logging
import multiprocessing
import os
import signal
import threading
from collections.abc import Callable, Generator, Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, CancelledError, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import ExitStack, contextmanager, suppress
from pathlib import Path
from typing import Any

from mailsim.errors import MailsimError, UsageError, param
from mailsim.sweep import worker
from mailsim.sweep.worker import Job, Row, Task

__all__ = ["BACKENDS", "Runner", "SweepError", "WorkerDied", "check_dask", "check_runners", "dask", "inprocess", "pool"]

BACKENDS = ("local", "dask")

Chunk = Sequence[Task]
Runner = Callable[[Iterable[Chunk]], Generator[list[Row], None, None]]
"""Runs chunks and yields each one's rows as it finishes."""


class SweepError(MailsimError):
    """A sweep that cannot go on (a worker process died, a cluster cannot be reached)."""


class WorkerDied(SweepError):
    """A worker process died while it ran episodes (killed, out of memory, a crash in compiled code): not
    input a user can fix, but the table keeps every finished episode, and ``--resume`` continues it."""

    done = total = 0
    """how many of the sweep's episodes were in the table when it stopped (set by the sweep), of how many"""
    out: Path | None = None
    """the table"""


@contextmanager
def inprocess(job: Job) -> Iterator[Runner]:
    """Run every chunk here, one after another (``--workers 1``)."""

    def run(chunks: Iterable[Chunk]) -> Generator[list[Row], None, None]:
        # One stream over every task: a slot freed by an episode is refilled at once, and each row
        # comes back as soon as its episode ends.
        for row in worker.stream(job, itertools.chain.from_iterable(chunks)):
            yield [row]

    yield run


STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
"""The signals that stop a sweep: Ctrl-C, and what ``timeout``, CI runners and schedulers send."""


@contextmanager
def _stop_signals_ignored() -> Iterator[None]:
    """Ignore the stop signals while child processes start, so that they inherit SIG_IGN from their birth."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = [signal.signal(signum, signal.SIG_IGN) for signum in STOP_SIGNALS]
    try:
        yield
    finally:
        for signum, handler in zip(STOP_SIGNALS, previous, strict=True):
            signal.signal(signum, handler)


@contextmanager
def pool(job: Job, workers: int) -> Iterator[Runner]:
    """Run chunks on ``workers`` local processes, each set up once with ``job``."""
    context = multiprocessing.get_context("spawn")
    executor = ProcessPoolExecutor(workers, mp_context=context, initializer=worker.init_worker, initargs=(job,))

    def run(chunks: Iterable[Chunk]) -> Generator[list[Row], None, None]:
        source = iter(chunks)
        pending: dict[Future[list[Row]], Chunk] = {}

        def fill() -> None:
            while len(pending) < 2 * workers:
                chunk = next(source, None)
                if chunk is None:
                    return
                try:
                    pending[executor.submit(worker.run_chunk, chunk)] = chunk
                except BrokenProcessPool:  # a worker died while the rows before were being written
                    in_flight = ", ".join(_describe(c) for c in pending.values()) or "in flight"
                    raise WorkerDied(f"a worker process died while running episodes {in_flight}") from None

        with _stop_signals_ignored():  # the first submissions start the processes
            fill()
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                chunk = pending.pop(future)
                try:
                    rows = future.result()
                except BrokenProcessPool:
                    raise WorkerDied(
                        f"a worker process died while running episodes {_describe(chunk)} (or others in flight)"
                    ) from None
                yield rows
            fill()

    try:
        yield run
    except BaseException:
        _terminate(executor)
        raise
    else:
        executor.shutdown(wait=True)


def _terminate(executor: ProcessPoolExecutor) -> None:
    processes = list((executor._processes or {}).values())
    executor.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        with suppress(Exception):
            process.kill()  # SIGKILL: the workers ignore SIGTERM
    for process in processes:
        with suppress(Exception):
            process.join(timeout=5)
    # The executor's manager thread sees the pool broken and closes its wake-up pipe. Waited for here, it does not
    # do so while the interpreter's exit wakes it (concurrent.futures' atexit hook), which then writes to a pipe
    # being closed and prints "Bad file descriptor" with a traceback after the sweep's last line.
    manager = getattr(executor, "_executor_manager_thread", None)
    if manager is not None:
        manager.join(timeout=5)


def _describe(chunk: Chunk) -> str:
    return ", ".join(f"(cell {cell}, episode {episode})" for cell, episode, _ in chunk)


def check_runners(backend: str, address: str | None, workers: int | None) -> int:
    """Refuse a backend, an address or a number of workers that cannot run; the number of workers (default: the
    CPU count)."""
    if backend not in BACKENDS:
        raise UsageError(f"{param('backend')} {backend}: expected one of {', '.join(BACKENDS)}")
    if address is not None and backend != "dask":
        raise UsageError(f"{param('address')} {address}: only used with {param('backend')} dask")
    n_workers = (os.cpu_count() or 1) if workers is None else workers
    if n_workers < 1:
        raise UsageError(f"{param('workers')} {workers}: expected at least 1")
    return n_workers


def check_dask() -> None:
    """Refuse ``--backend dask`` early when dask.distributed is not installed."""
    if importlib.util.find_spec("distributed") is None:
        raise UsageError(
            f"{param('backend')} dask: needs dask.distributed, which is not installed; pip install 'mailsim[dask]'"
        )


CONNECT_TIMEOUT_S = 10.0
"""How long to try to reach a Dask scheduler given by ``--address``."""


@contextmanager
def dask(job: Job, workers: int, address: str | None) -> Iterator[Runner]:
    """Run chunks on the Dask cluster at ``address``, or on a new local one of ``workers`` processes."""
    distributed: Any = importlib.import_module("distributed")  # untyped: an optional extra
    with ExitStack() as stack:
        if address is None:
            with _stop_signals_ignored():
                cluster = distributed.LocalCluster(
                    n_workers=workers,
                    threads_per_worker=1,
                    processes=True,
                    # The scheduler serves HTTP whatever this says: None takes Dask's 8787, and warns when another
                    # cluster on the machine holds it. A free port of the loopback takes none from anyone.
                    dashboard_address="127.0.0.1:0",
                    silence_logs=logging.CRITICAL,  # the nannies and the scheduler, in this process
                )
            stack.callback(cluster.close)
            client = distributed.Client(cluster)
            client.register_plugin(importlib.import_module("mailsim.sweep.daskquiet").QuietWorker())
        else:
            try:
                client = distributed.Client(address, timeout=CONNECT_TIMEOUT_S)
            except (OSError, TimeoutError) as exc:
                raise SweepError(f"{param('address')} {address}: cannot reach a Dask scheduler there: {exc}") from None
            except ValueError as exc:  # not an address at all, e.g. no port
                raise SweepError(
                    f"{param('address')} {address}: expected a Dask scheduler address such as tcp://host:8786 ({exc})"
                ) from None
        stack.callback(client.close)
        limit = 2 * (len(client.scheduler_info().get("workers", {})) or workers)
        shipped = client.scatter(job, broadcast=True)

        def run(chunks: Iterable[Chunk]) -> Generator[list[Row], None, None]:
            source = iter(chunks)
            running = distributed.as_completed()
            future_chunks: dict[str, Chunk] = {}

            def fill() -> None:
                while running.count() < limit:
                    chunk = next(source, None)
                    if chunk is None:
                        return
                    future = client.submit(worker.run_remote, shipped, list(chunk), pure=False)
                    future_chunks[future.key] = chunk
                    running.add(future)

            fill()
            for future in running:
                chunk = future_chunks.pop(future.key)
                try:
                    rows: list[Row] = future.result()
                except distributed.KilledWorker:  # a task whose workers kept dying
                    raise WorkerDied(
                        f"a Dask worker died while running episodes {_describe(chunk)} (or others in flight)"
                    ) from None
                except CancelledError as exc:  # nothing of the sweep's cancels its tasks while it runs
                    raise WorkerDied(
                        f"the Dask cluster dropped episodes {_describe(chunk)}: a worker that died took the "
                        f"sweep's job with it, or the scheduler was lost ({getattr(exc, 'reason', exc) or 'cancelled'})"
                    ) from None
                future.release()
                yield rows
                fill()

        yield run
