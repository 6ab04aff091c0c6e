"""The node's world: its process made to follow simulated time, the episode's seed and mailsim's terminal.

Before the node's code runs, :func:`enter` makes the process the node's world, for any client library:

- ``time.time`` reads :data:`CLOCK`'s wall clock, ``time.monotonic`` and ``time.perf_counter`` simulated
  time, and ``time.sleep`` waits in simulated time;
- ``select`` on stdin (a terminal) waits in simulated time;
- Python's ``random`` and numpy's global random state follow the episode's seed;
- SIGINT and SIGTERM handlers are kept rather than installed: mailsim delivers the signal itself, at a
  simulated moment, and :func:`deliver_sigint` runs the handler the node's process has (a client library's,
  the node's own, or Python's, which raises ``KeyboardInterrupt``) in its main thread;
- what the node prints goes to mailsim, stamped with simulated time;
- the threads the node starts are scheduled as its callbacks' are, and its locks wait in simulated time
  (:mod:`~_mailsim_ros.threads`).

Plain Python (3.8 and later).
"""

from __future__ import annotations

import select
import signal
import sys
import time

from .graph import GRAPH
from .sched import EPS, SCHED

_real_select = select.select
_real_signal, _real_getsignal = signal.signal, signal.getsignal


class Clock:
    """What the node's clocks read, in terms of simulated time since the node started (:attr:`SCHED.now`).

    On the robot ROS time is its wall clock; under Gazebo it is Gazebo's clock, which had run a while when
    the node started (``mode`` is ``robot`` or ``gazebo``, mailsim's ``ros.clock``). The wall clock
    (``time.time``) reads :attr:`wall0` at the node's start either way.
    """

    def __init__(self):
        self.wall0 = 1_600_000_000.0
        """the wall clock at the node's start, seconds since 1970"""
        self.gazebo0 = 0.0
        """the simulated Gazebo's clock at the node's start (what a ``/clock`` topic carries)"""
        self.mode = "robot"

    def set(self, clock):
        """From the start's ``clock``: ``wall``, ``gazebo`` and ``mode``."""
        self.wall0, self.gazebo0, self.mode = float(clock["wall"]), float(clock["gazebo"]), str(clock["mode"])

    def wall(self):
        return self.wall0 + now()

    @property
    def ros0(self):
        """ROS 1's ROS time at the node's start, seconds."""
        return self.wall0 if self.mode == "robot" else self.gazebo0

    def ros_ns(self, t):
        """ROS 1's ROS time at simulated time ``t``, integer nanoseconds."""
        return round(self.ros0 * 1e9) + round(t * 1e9)


CLOCK = Clock()


def now():
    """Simulated time since the node started, read by the node: a thread that reads it again and again
    without waiting is a busy poller of the clock, and waits a step (see :meth:`Scheduler.poll`)."""
    SCHED.poll()
    return SCHED.now


def sleep(seconds):
    """``time.sleep`` in simulated time."""
    if seconds < 0:
        raise ValueError("sleep length must be non-negative")
    deadline = SCHED.now + float(seconds)
    if SCHED.task() is None:
        return
    while SCHED.now < deadline - EPS:
        SCHED.wait(deadline)


def _patch_time():
    time.time = CLOCK.wall
    time.time_ns = lambda: round(CLOCK.wall() * 1e9)
    time.monotonic = time.perf_counter = now
    time.monotonic_ns = time.perf_counter_ns = lambda: round(now() * 1e9)
    time.sleep = sleep


def _fileno(f):
    return f if isinstance(f, int) else f.fileno()


def _select(rlist, wlist, xlist, timeout=None):
    """``select`` that waits for the terminal in simulated time; other files as the real one."""
    if SCHED.task() is None or not any(_fileno(f) == 0 for f in rlist):
        return _real_select(rlist, wlist, xlist, timeout)
    ready = _real_select(rlist, wlist, xlist, 0)
    if any(ready) or timeout == 0:
        return ready
    deadline = None if timeout is None else SCHED.now + float(timeout)
    while True:
        SCHED.wait(deadline, register=lambda t: SCHED.input_waiters.append((t, t.version)))
        ready = _real_select(rlist, wlist, xlist, 0)
        if any(ready) or (deadline is not None and SCHED.now >= deadline - EPS):
            return ready


# --- random numbers ------------------------------------------------------------------------------


class _SeedNumpy:
    """Seeds numpy's global random state (``np.random.rand`` and the like) as the node first imports
    ``numpy.random``: numpy itself seeds it from the operating system's entropy. An import finder, so that
    a node that never uses numpy does not pay for importing it."""

    def __init__(self, seed):
        self.seed = seed

    def find_spec(self, fullname, path=None, target=None):
        if fullname != "numpy.random":
            return None
        sys.meta_path.remove(self)
        for finder in sys.meta_path:
            spec = finder.find_spec(fullname, path, target) if hasattr(finder, "find_spec") else None
            if spec is not None:
                if spec.loader is not None and hasattr(spec.loader, "exec_module"):
                    spec.loader = _SeedingLoader(spec.loader, self.seed % 2**32)
                return spec
        return None


class _SeedingLoader:
    """``loader``, which then seeds the module it made (numpy.random) with ``seed``."""

    def __init__(self, loader, seed):
        self.loader, self.seed = loader, seed

    def create_module(self, spec):
        return self.loader.create_module(spec)

    def exec_module(self, module):
        self.loader.exec_module(module)
        if callable(getattr(module, "seed", None)):
            module.seed(self.seed)

    def __getattr__(self, name):
        return getattr(self.loader, name)


def _seed_random(seed):
    """The node's own random numbers follow the episode's seed, as mailsim's do: a node that draws them
    runs the same for the same seed (its hash seed is fixed by mailsim, in its environment)."""
    import random

    random.seed(seed)
    imported = sys.modules.get("numpy.random")
    if imported is not None:  # imported ahead (an older numpy imports it with numpy)
        imported.seed(seed % 2**32)
    else:
        sys.meta_path.insert(0, _SeedNumpy(seed))


def warm(name):
    """Import ``name`` ahead of the node, while the process waits for its episode. Whatever goes wrong is
    left for the node's own import of it to show, in its place."""
    try:
        __import__(name)
    except Exception:
        for loaded in [m for m in sys.modules if m == name or m.startswith(name + ".")]:
            del sys.modules[loaded]


# --- signals -------------------------------------------------------------------------------------

_handlers = {}


def _default(signum):
    return signal.default_int_handler if signum == signal.SIGINT else signal.SIG_DFL


def _signal(signum, handler):
    if signum in (signal.SIGINT, signal.SIGTERM):
        previous = _handlers.get(signum, _default(signum))
        _handlers[signum] = handler
        return previous
    return _real_signal(signum, handler)


def _getsignal(signum):
    if signum in (signal.SIGINT, signal.SIGTERM):
        return _handlers.get(signum, _default(signum))
    return _real_getsignal(signum)


def deliver_sigint():
    """SIGINT, as the node's process would get it from a terminal: its handler runs in the main thread (a
    client library's, the node's own, or Python's own, which raises ``KeyboardInterrupt``) when that thread
    next runs, as a signal's handler runs in Python."""
    main = SCHED.main
    if main is None or main not in SCHED.tasks.values():
        return
    handler = _handlers.get(signal.SIGINT, signal.default_int_handler)
    if handler == signal.SIG_IGN:
        return
    if callable(handler) and handler is not signal.default_int_handler:
        main.pending = lambda: handler(signal.SIGINT, None)
    else:

        def interrupt():
            raise KeyboardInterrupt

        main.pending = interrupt
    SCHED.wake_all("signal", [main])


# --- the keyboard --------------------------------------------------------------------------------

NOBODY_TYPES = (
    "which nobody will type: a node's stdin under mailsim is a terminal nobody types at, but for the Ctrl-C that "
    "ends the episode (read keys with select and a timeout, as the course's nodes do)"
)


class _Stdin:
    """The node's stdin, the terminal mailsim gives it: a read that would block waits in simulated time for keys
    to be typed, as ``select`` does, and says once where it waits (nobody types but mailsim's Ctrl-C at the end);
    everything else is the terminal's own."""

    def __init__(self, stream):
        self._stream = stream
        self._said = set()

    def __getattr__(self, name):
        return getattr(self._stream, name)

    def __iter__(self):
        return self

    def __next__(self):
        line = self.readline()
        if not line:
            raise StopIteration
        return line

    def _wait(self, what):
        if SCHED.task() is None or _real_select([0], [], [], 0)[0]:
            return
        from .graph import caller

        where = caller(2) or "an unknown place"
        if where not in self._said:
            self._said.add(where)
            thread = SCHED.task().name
            GRAPH.note(f"thread {thread!r} waits for keyboard input at {where} ({what}), {NOBODY_TYPES}")
        while not _real_select([0], [], [], 0)[0]:
            SCHED.wait(None, register=lambda t: SCHED.input_waiters.append((t, t.version)))

    def read(self, size=-1):
        self._wait("sys.stdin.read()")
        return self._stream.read(size)

    def readline(self, size=-1):
        self._wait("sys.stdin.readline()")
        return self._stream.readline(size)

    def readlines(self, hint=-1):
        self._wait("sys.stdin.readlines()")
        return self._stream.readlines(hint)

    def fileno(self):
        return self._stream.fileno()

    def isatty(self):
        return self._stream.isatty()


def _input(prompt=""):
    """``input()`` on the terminal mailsim gives the node: the prompt is printed, and the read waits as
    :class:`_Stdin`'s do."""
    if prompt:
        OUT.write(str(prompt))
        OUT.close_line()
    stdin = sys.stdin
    if isinstance(stdin, _Stdin):
        stdin._wait("input()")
    line = stdin.readline()
    if not line:
        raise EOFError("EOF when reading a line")
    return line[:-1] if line.endswith("\n") else line


# --- output --------------------------------------------------------------------------------------


class _Lines:
    """A text stream whose complete lines go to mailsim, stamped with simulated time."""

    encoding = "utf-8"
    errors = "replace"

    def __init__(self, stream):
        self.stream, self.buffer_text = stream, ""

    def write(self, text):
        self.buffer_text += str(text)
        while "\n" in self.buffer_text:
            line, self.buffer_text = self.buffer_text.split("\n", 1)
            GRAPH.print_text(self.stream, line)
        return len(text)

    def flush(self):
        pass

    def close_line(self):
        if self.buffer_text:
            GRAPH.print_text(self.stream, self.buffer_text)
            self.buffer_text = ""

    def isatty(self):
        return False

    def fileno(self):
        return 2

    def writable(self):
        return True


OUT, ERR = _Lines("stdout"), _Lines("stderr")


def enter(seed):
    """Make this process the node's world (see the module's description); the node's random numbers from
    ``seed``."""
    from . import threads

    _seed_random(seed)
    _patch_time()
    threads.install(now)
    select.select = _select
    signal.signal, signal.getsignal = _signal, _getsignal
    sys.stdout, sys.stderr = OUT, ERR
    if sys.stdin is not None:
        import builtins

        sys.stdin = _Stdin(sys.stdin)
        builtins.input = _input


def leave():
    """The node's main has ended: the rest of a line it printed goes out."""
    OUT.close_line()
    ERR.close_line()
