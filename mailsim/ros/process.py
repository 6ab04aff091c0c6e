"""A node's child process, seen from mailsim: started with a terminal for stdin, talked to over pipes.

The child is ``python -m _mailsim_ros`` with :data:`mailsim.ros.sim.PATH` first on its ``PYTHONPATH``
(so ``import rospy`` finds the simulated one, in that process only), its working directory the node
file's directory, its stdin the slave side of a new pseudo-terminal, its stdout and stderr mailsim's
stderr (the simulated rospy sends what the node prints over the pipe instead), and a session of its own
(a Ctrl-C typed at mailsim's terminal does not reach it: mailsim ends it). Its randomness is seeded
from the episode: Python's hash seed (unless ``PYTHONHASHSEED`` is set already), ``random`` and numpy's
global random state.
"""

from __future__ import annotations

import contextlib
import json
import os
import select
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mailsim.ros.sim import PATH as SIM_PATH

__all__ = ["NodeProcess", "Reply"]

_encode = json.JSONEncoder(separators=(",", ":"), check_circular=False).encode
"""``json.dumps(obj, separators=(",", ":"))`` without making an encoder at every call."""


@dataclass
class Reply:
    """What a node's process answered: its clock, its next wake-up, what it did, and how it is."""

    t: float
    next: float | None
    """the earliest simulated time a thread of it waits for, or None"""
    out: list[list[Any]] = field(default_factory=list)
    """records ``[kind, t, ...]`` in time order: pub, sub, unsub, adv, init, log, print"""
    state: str = "running"
    """running, exited, crashed, unsupported or busy"""
    failure: dict[str, Any] | None = None
    code: int | None = None


class NodeProcess:
    """One node file running in its own process.

    Args:
        path: the node file (already checked to be Python).
        args: its command-line arguments (rosrun's, remappings included).
        python: the interpreter to run it with.
        guard: wall-clock seconds a node thread may run without waiting.
        poll_step: how far a busy poller of the clock waits, simulated seconds.
        seed: the seed of the node's random numbers, 0 to 2**32 - 1.
    """

    def __init__(self, path: Path, args: list[str], python: str, guard: float, poll_step: float, seed: int = 0) -> None:
        self.path, self.guard = path, guard
        to_child, self._w = os.pipe()
        self._r, from_child = os.pipe()
        self._master, slave = os.openpty()
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([str(SIM_PATH), *filter(None, [env.get("PYTHONPATH")])])
        env.pop("PYTHONSTARTUP", None)
        env["PYTHONDONTWRITEBYTECODE"] = "1"
        env.setdefault("PYTHONHASHSEED", str(seed))  # the order of a set of strings, the same run to run
        command = [
            *(python, "-m", "_mailsim_ros", str(to_child), str(from_child)),
            *(repr(guard), repr(poll_step), str(seed)),
        ]
        try:
            self.proc = subprocess.Popen(
                [*command, str(path), *args],
                stdin=slave,
                stdout=sys.stderr.fileno() if _has_fileno(sys.stderr) else subprocess.DEVNULL,
                stderr=sys.stderr.fileno() if _has_fileno(sys.stderr) else subprocess.DEVNULL,
                cwd=path.parent,
                env=env,
                pass_fds=(to_child, from_child),
                start_new_session=True,
            )
        finally:
            os.close(to_child)
            os.close(from_child)
            os.close(slave)
        self._pending = b""
        self.alive = True

    def send(self, obj: dict[str, Any]) -> Reply:
        """Send one command and wait for the answer (a :class:`Reply` with state ``busy`` if none comes)."""
        data = (_encode(obj) + "\n").encode()
        try:
            while data:
                data = data[os.write(self._w, data) :]
        except BrokenPipeError:
            return self._gone()
        return self.receive()

    def receive(self) -> Reply:
        # The child enforces the guard itself and names the busy thread; this backstop covers a child
        # that cannot answer at all (stuck in C code, killed).
        deadline = time.monotonic() + self.guard * 1.5 + 5.0
        while b"\n" not in self._pending:
            left = deadline - time.monotonic()
            ready = select.select([self._r], [], [], max(0.0, left))[0] if left > 0 else []
            if not ready:
                self.kill()
                text = f"the node's process did not answer for {self.guard * 1.5 + 5.0:g} s"
                return Reply(0.0, None, [], "busy", {"kind": "busy", "text": text})
            chunk = os.read(self._r, 1 << 16)
            if not chunk:
                return self._gone()
            self._pending += chunk
        line, self._pending = self._pending.split(b"\n", 1)
        data = json.loads(line)
        return Reply(data["t"], data["next"], data["out"], data["state"], data["failure"], data["code"])

    def _gone(self) -> Reply:
        code = self.proc.wait()
        self.alive = False
        text = f"the node's process ended unexpectedly (exit status {code})"
        return Reply(0.0, None, [], "crashed", {"kind": "crashed", "text": text})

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
                os.write(self._w, b'{"op":"quit"}\n')
            try:
                self.proc.wait(timeout=2.0)
            except subprocess.TimeoutExpired:
                self.kill()
        self.alive = False
        for fd in (self._w, self._r, self._master):
            with contextlib.suppress(OSError):
                os.close(fd)


def _has_fileno(stream: Any) -> bool:
    try:
        stream.fileno()
    except (AttributeError, OSError, ValueError):
        return False
    return True
