"""A node's child process, seen from mailsim: started with a terminal for stdin, talked to over pipes.

The child is ``python -m _mailsim_ros`` with :data:`mailsim.ros.sim.PATH` and the directory of the client
library the node imports first on its ``PYTHONPATH`` (so ``import rospy`` finds the simulated one, in that
process only), its working directory the one its :class:`~mailsim.ros.launch.NodeRun` names (a node file's
own directory), its stdin the slave side of a new pseudo-terminal, its stdout and stderr mailsim's
stderr (the simulated rospy sends what the node prints over the pipe instead), and a session of its own
(a Ctrl-C typed at mailsim's terminal does not reach it: mailsim ends it). Its hash seed is fixed
(unless ``PYTHONHASHSEED`` is set already); ``random`` and numpy's global random state are seeded from
the episode, with its start.
"""

from __future__ import annotations

import ast
import atexit
import contextlib
import json
import os
import shutil
import subprocess
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mailsim.errors import ControllerError
from mailsim.ros.launch import PACKAGES_ENV, NodeRun
from mailsim.ros.sim import CLIENTS
from mailsim.ros.sim import PATH as SIM_PATH
from mailsim.ros.sim._mailsim_ros.protocol import Channel, Failure, Op, Reply, State

__all__ = ["NodeProcess", "client_of", "started_ahead"]

WALL_EPOCH = 1_600_000_000.0
"""What a node's wall clock reads when it starts, seconds since 1970 (September 2020, the report's term)."""

WARM = ("numpy",)
"""What a process started ahead of its episode imports while it waits, if the node imports it: numpy is
most of a course node's start (about 0.2 s of 0.3 s), and imports nothing that depends on the time."""


class NodeProcess:
    """One node running in its own process.

    Args:
        run: what the process runs, with which arguments, where (already checked).
        python: the interpreter to run it with.
        guard: wall-clock seconds a node thread may run without waiting.
        poll_step: how far a busy poller of the clock waits, simulated seconds.
        seed: the seed of the node's random numbers, 0 to 2**32 - 1.
        clock: what its clocks read at its start (``wall``, ``gazebo``) and which of them is ROS time
            (``mode``): see ``_mailsim_ros.world.Clock``.
        ahead: take a process started ahead of time for the same launch, if one waits (see :class:`_Spares`).
        targets: the offices the episode delivers to, which the client library gives the node as a parameter
            (rospy's global ``/targets``).
    """

    def __init__(
        self,
        run: NodeRun,
        python: str,
        guard: float,
        poll_step: float,
        seed: int = 0,
        clock: dict[str, Any] | None = None,
        *,
        ahead: bool = True,
        targets: Sequence[int] = (),
    ) -> None:
        self.run, self.guard, self.python = run, guard, python
        self._answered = False
        launch = _Launch.of(run, python)
        self.client = launch.client
        """the client library the node imports: ``rospy`` or ``rclpy``"""
        started = (_SPARES.take(launch) if ahead else None) or launch.start(warm=False)
        self.proc, self._w, self._r, self._master = started
        self._ahead = launch if _SPARES.started(launch) and ahead else None
        """the launch to start the next process of once this one has answered (so that the two do not start at once)"""
        self.channel = Channel(self._r, self._w)
        self.alive = True
        clock = clock or {"wall": WALL_EPOCH, "gazebo": 0.0, "mode": "robot"}
        start = {"guard": guard, "poll_step": poll_step, "seed": seed, "args": list(run.argv), "clock": clock,
                 "targets": [int(t) for t in targets]}  # fmt: skip
        self.channel.write({"op": Op.START.value, **start})

    def send(self, op: Op, **fields: Any) -> Reply:
        """Send one command and wait for the answer (a :class:`Reply` with state ``busy`` if none comes)."""
        if not self.channel.write({"op": op.value, **fields}):
            return self._gone()
        return self.receive()

    def receive(self) -> Reply:
        # The child enforces the guard itself and names the busy thread; this backstop covers a child
        # that cannot answer at all (stuck in C code, killed).
        limit = self.guard * 1.5 + 5.0
        try:
            data = self.channel.read(timeout=limit)
        except TimeoutError:
            self.kill()
            return Reply(0.0, None, [], State.BUSY, Failure(f"the node's process did not answer for {limit:g} s"))
        except EOFError:
            return self._gone()
        if self._ahead is not None:
            _SPARES.prepare(self._ahead)
            self._ahead = None
        self._answered = True
        return Reply.read(data)

    def _gone(self) -> Reply:
        code = self.proc.wait()
        self.alive = False
        ours = os.path.realpath(shutil.which(self.python) or self.python) == os.path.realpath(sys.executable)
        if not self._answered and not ours:
            # another interpreter that never got as far as the node: not one that runs mailsim's rospy
            text = (
                f"the node's process ended before it began (exit status {code}); expected a Python 3.8 or newer "
                "interpreter, which imports mailsim's simulated rospy"
            )
            return Reply(0.0, None, [], State.UNSUPPORTED, Failure(text, f"ros.python {self.python}"))
        text = f"the node's process ended unexpectedly (exit status {code})"
        return Reply(0.0, None, [], State.CRASHED, Failure(text))

    def type_keys(self, keys: bytes) -> None:
        """Type ``keys`` at the node's terminal."""
        with contextlib.suppress(OSError):
            os.write(self._master, keys)

    def kill(self) -> None:
        """End the process now."""
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait()
        self.alive = False

    def close(self) -> None:
        """Tell the process to go, end it if it does not, and release its pipes and terminal."""
        if self.proc.poll() is None:
            with contextlib.suppress(OSError):
                self.channel.write({"op": Op.QUIT.value})
            try:
                self.proc.wait(timeout=2.0)
            except subprocess.TimeoutExpired:
                self.kill()
        self.alive = False
        for fd in (self._w, self._r, self._master):
            with contextlib.suppress(OSError):
                os.close(fd)


@contextmanager
def started_ahead(nodes: Sequence[tuple[NodeRun, str]]) -> Iterator[None]:
    """Start a process for each node ``run`` under ``python`` of ``nodes`` now, for the block's first
    :class:`NodeProcess` of them to take; the block's end ends those that none took."""
    early = [(launch, _SPARES.prepare(launch)) for launch in (_Launch.of(run, python) for run, python in nodes)]
    try:
        yield
    finally:
        for launch, started in early:
            _SPARES.end(launch, started)


Started = tuple[subprocess.Popen[bytes], int, int, int]
"""A node's process with its ends of the pipes and its terminal: (process, to it, from it, terminal)."""


@dataclass(frozen=True)
class _Launch:
    """How a node's process is started: the same launch, the same process, whenever it was started."""

    python: str
    run: NodeRun
    client: str
    """the client library the node imports: ``rospy`` or ``rclpy``"""
    env: tuple[tuple[str, str], ...]
    err: tuple[int, int] | None
    """the device and inode the process's stdout and stderr go to (mailsim's stderr), or None for nowhere"""

    @classmethod
    def of(cls, run: NodeRun, python: str) -> _Launch:
        client = client_of(run.files)
        env = dict(os.environ)
        paths = [str(SIM_PATH), str(CLIENTS[client]), *filter(None, [env.get("PYTHONPATH")])]
        env["PYTHONPATH"] = os.pathsep.join(paths)
        env.pop("PYTHONSTARTUP", None)
        env["PYTHONDONTWRITEBYTECODE"] = "1"
        if run.workspace is not None:  # for the node's ament_index_python
            env[PACKAGES_ENV] = json.dumps({"root": str(run.workspace), "packages": dict(run.packages)})
        env.setdefault("PYTHONHASHSEED", "0")  # the order of a set of strings: the same run to run
        err = None
        if _has_fileno(sys.stderr):
            st = os.fstat(sys.stderr.fileno())
            err = (st.st_dev, st.st_ino)
        return cls(python, run, client, tuple(sorted(env.items())), err)

    def start(self, *, warm: bool) -> Started:
        """Start the process (``warm``: importing :data:`WARM` modules the node imports while it waits)."""
        to_child, w = os.pipe()
        r, from_child = os.pipe()
        master, slave = os.openpty()
        run = self.run
        modules = ",".join(sorted(_imported(run.files) & set(WARM))) if warm else ""
        out = sys.stderr.fileno() if self.err is not None else subprocess.DEVNULL
        try:
            proc = subprocess.Popen(
                [self.python, "-m", "_mailsim_ros", str(to_child), str(from_child), modules or "-", *_target(run)],
                stdin=slave,
                stdout=out,
                stderr=out,
                cwd=run.folder,
                env=dict(self.env),
                pass_fds=(to_child, from_child),
                start_new_session=True,
            )
        except BaseException as exc:
            for fd in (w, r, master):
                os.close(fd)
            if isinstance(exc, OSError):  # a file the system cannot run at all (no #! line, another machine's)
                raise ControllerError(
                    f"cannot run it: {exc.strerror or exc}; expected a Python interpreter",
                    param="ros.python",
                    value=self.python,
                ) from None
            raise
        finally:
            for fd in (to_child, from_child, slave):
                os.close(fd)
        return proc, w, r, master


def _target(run: NodeRun) -> list[str]:
    """What the child runs, on its command line: ``NODE.py``, or ``--entry MODULE:FUNCTION ROOT FILE...`` (the
    node's own files, its entry point's module first)."""
    if run.entry is None:
        return [str(run.program)]
    return ["--entry", run.entry, str(run.root or run.folder), *map(str, run.files)]


class _Spares:
    """Processes started ahead of their episodes, one per launch.

    A process that has run a node file twice is likely to run it again (a sweep, a benchmark): from the
    second start on, the next episode's process is started at once, and imports while this episode runs.
    It is the same process, given the same start, as one started when its episode begins: only the time
    its episode waits for it differs. At most :attr:`LIMIT` wait at a time, the oldest ended first, so that
    a process that runs many node files in turn does not gather them.
    """

    LIMIT = 4

    def __init__(self) -> None:
        self.waiting: dict[_Launch, Started] = {}
        self.starts: dict[_Launch, int] = {}
        self.at_exit = False

    def started(self, launch: _Launch) -> bool:
        """Count a start of ``launch``; whether it has started a node in this process before."""
        count = self.starts.get(launch, 0)
        self.starts[launch] = count + 1
        return count > 0

    def take(self, launch: _Launch) -> Started | None:
        started = self.waiting.pop(launch, None)
        if started is None:
            return None
        code = started[0].poll()
        if code is not None and code <= 0:  # ended from outside meanwhile: start another
            _discard(started)
            return None
        return started  # waiting, or failed to start by itself (an interpreter that cannot run it): said once

    def prepare(self, launch: _Launch) -> Started:
        """The process waiting for ``launch``'s next start: started now if none waits."""
        if launch not in self.waiting:
            if not self.at_exit:
                atexit.register(self.close)
                self.at_exit = True
            while len(self.waiting) >= self.LIMIT:
                _discard(self.waiting.pop(next(iter(self.waiting))))
            self.waiting[launch] = launch.start(warm=True)
        return self.waiting[launch]

    def end(self, launch: _Launch, started: Started) -> None:
        """End ``started`` if it still waits for ``launch`` (no episode took it)."""
        if self.waiting.get(launch) is started:
            _discard(self.waiting.pop(launch))

    def close(self) -> None:
        """End every process still waiting (at exit)."""
        waiting, self.waiting = self.waiting, {}
        for started in waiting.values():
            _discard(started)

    def forget(self) -> None:
        """In a forked child of this process: its parent's spares are not its own. Close its copies of their
        pipes (so that they still see their end when the parent goes) and forget them."""
        for _proc, w, r, master in self.waiting.values():
            for fd in (w, r, master):
                with contextlib.suppress(OSError):
                    os.close(fd)
        self.waiting, self.starts = {}, {}


def _discard(started: Started) -> None:
    """End a process that waits for its start: it has run nothing of a node's, so nothing is lost."""
    proc, w, r, master = started
    if proc.poll() is None:
        proc.kill()
    proc.wait()
    for fd in (w, r, master):
        with contextlib.suppress(OSError):
            os.close(fd)


_SPARES = _Spares()
os.register_at_fork(after_in_child=_SPARES.forget)


def client_of(files: Sequence[Path]) -> str:
    """The simulated client library a node whose own Python files are ``files`` (a node file, a package's
    modules) runs against: the one they import (rospy by default)."""
    imported = _imported(files)
    return next((client for client in CLIENTS if client in imported), "rospy")


def _imported(files: Sequence[Path]) -> set[str]:
    """The top-level names of the modules ``files`` import (absolute imports, anywhere in them)."""
    names: set[str] = set()
    for path in files:
        try:
            tree = ast.parse(path.read_bytes())
        except (OSError, SyntaxError, ValueError):
            continue
        names |= _imports_of(tree)
    return names


def _imports_of(tree: ast.AST) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name.partition(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.partition(".")[0])
    return names


def _has_fileno(stream: Any) -> bool:
    try:
        stream.fileno()
    except (AttributeError, OSError, ValueError):
        return False
    return True
