"""A node's process: ``python -m _mailsim_ros IN_FD OUT_FD WARM NODE.py``.

The process imports the ``WARM`` modules (comma-separated, or ``-``), if it can, then waits for
mailsim's ``start`` (the node's arguments, the wall-clock guard, the busy poller's step and the seed of
its random numbers), so that it can be started before its episode begins. The node file then runs as
``__main__`` in this process's main thread, with ``sys.argv`` as rosrun gives it. Before it starts, the
process is made the node's world: its ``time`` functions follow simulated time, its random numbers
(Python's ``random``, numpy's global random state) follow the episode's seed, ``select`` on stdin (a
terminal) waits in simulated time, SIGINT handlers are kept rather than installed (mailsim delivers the
signal itself, at a simulated moment), and what it prints is sent to mailsim stamped with simulated
time. A runtime thread talks to mailsim over two pipes, one JSON object a line: mailsim says what time
it is, what messages arrive and how far the node may run; the runtime lets the node's threads run to
that point and answers with what they did.
"""

from __future__ import annotations

import json
import os
import runpy
import select
import signal
import sys
import threading
import time

from .node import NODE, NODE_FILES
from .sched import EPS, POLL_STEP, SCHED
from .unsupported import Unsupported, install

_real_select = select.select
_real_monotonic = time.monotonic
_real_sleep = time.sleep


# --- the node's world ---------------------------------------------------------------------------


def _now():
    SCHED.poll()
    return SCHED.now


def _sleep(seconds):
    if seconds < 0:
        raise ValueError("sleep length must be non-negative")
    deadline = SCHED.now + float(seconds)
    if SCHED.task() is None:
        return
    while SCHED.now < deadline - EPS:
        SCHED.wait(deadline)


def _patch_time():
    from .node import EPOCH

    time.time = lambda: EPOCH + _now()
    time.time_ns = lambda: round((EPOCH + _now()) * 1e9)
    time.monotonic = time.perf_counter = _now
    time.monotonic_ns = time.perf_counter_ns = lambda: round(_now() * 1e9)
    time.sleep = _sleep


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


def _warm(name):
    """Import ``name`` ahead of the node, while the process waits for its episode. Whatever goes wrong is
    left for the node's own import of it to show, in its place."""
    try:
        __import__(name)
    except Exception:
        for loaded in [m for m in sys.modules if m == name or m.startswith(name + ".")]:
            del sys.modules[loaded]


_handlers = {}


def _signal(signum, handler):
    if signum in (signal.SIGINT, signal.SIGTERM):
        previous = _handlers.get(signum, signal.default_int_handler if signum == signal.SIGINT else signal.SIG_DFL)
        _handlers[signum] = handler
        return previous
    return _real_signal(signum, handler)


def _getsignal(signum):
    if signum in (signal.SIGINT, signal.SIGTERM):
        return _handlers.get(signum, signal.default_int_handler if signum == signal.SIGINT else signal.SIG_DFL)
    return _real_getsignal(signum)


_real_signal, _real_getsignal = signal.signal, signal.getsignal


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
            NODE.print_text(self.stream, line)
        return len(text)

    def flush(self):
        pass

    def close_line(self):
        if self.buffer_text:
            NODE.print_text(self.stream, self.buffer_text)
            self.buffer_text = ""

    def isatty(self):
        return False

    def fileno(self):
        return 2

    def writable(self):
        return True


# --- talking to mailsim -------------------------------------------------------------------------


_encode = json.JSONEncoder(separators=(",", ":"), check_circular=False).encode
"""``json.dumps(obj, separators=(",", ":"))`` without making an encoder at every call."""
_decode = json.JSONDecoder().raw_decode
"""``json.loads`` of a line known to be one JSON value, without guessing its encoding."""


class Channel:
    def __init__(self, fd_in, fd_out):
        self.fd_in, self.fd_out, self.pending = fd_in, fd_out, b""

    def read(self):
        while b"\n" not in self.pending:
            chunk = os.read(self.fd_in, 1 << 16)
            if not chunk:
                os._exit(0)  # mailsim has gone: so does the node
            self.pending += chunk
        line, self.pending = self.pending.split(b"\n", 1)
        return _decode(line.decode())[0]

    def write(self, obj):
        data = (_encode(obj) + "\n").encode()
        while data:
            data = data[os.write(self.fd_out, data) :]


def _ctrl_c_is_input():
    """Whether a Ctrl-C typed at the node's terminal becomes something the node can read.

    In raw mode it does, a moment after it is typed. A terminal in canonical (line) mode holds it until a
    newline that never comes, and one with signals on (``ISIG``) turns it into a signal instead, so then
    there is nothing to wait for. The node's threads all wait meanwhile: the mode cannot change.
    """
    try:
        import termios

        attrs = termios.tcgetattr(0)
    except Exception:
        return True  # not a terminal mailsim can read the mode of: wait, as for raw mode
    lflag, intr = attrs[3], attrs[6][termios.VINTR]
    if lflag & termios.ICANON:
        return False
    return not (lflag & termios.ISIG and intr in (b"\x03", 3))


def _where(task):
    frame = sys._current_frames().get(task.thread.ident) if task.thread is not None else None
    inner = None
    while frame is not None:
        if frame.f_code.co_filename in NODE_FILES and inner is None:
            inner = frame
        frame = frame.f_back
    top = sys._current_frames().get(task.thread.ident)
    shown = inner or top
    if shown is None:
        return "an unknown place"
    return f"{shown.f_code.co_filename}:{shown.f_lineno} in {shown.f_code.co_name}"


class Runtime:
    """Answers mailsim whenever the node's threads all wait, and takes its next command."""

    def __init__(self, channel, guard):
        self.channel, self.guard = channel, guard
        self.lock = threading.Lock()
        self.busy = False

    def reply(self):
        nd = SCHED.next_deadline()
        out, NODE.out = NODE.out, []
        state = "running"
        if NODE.failure is not None:
            state = NODE.failure["kind"]
        elif NODE.exited is not None:
            state = "exited"
        with self.lock:
            if not self.busy:
                self.channel.write({"t": SCHED.now, "next": nd, "out": out, "state": state,
                                    "failure": NODE.failure, "code": NODE.exited})  # fmt: skip

    def on_idle(self):
        self.reply()
        cmd = self.channel.read()
        op = cmd["op"]
        if op == "advance":
            with SCHED.cv:
                SCHED.now = max(SCHED.now, float(cmd["now"]))
                SCHED.until = float(cmd["until"])
            for topic, type_name, wire in cmd["msgs"]:
                NODE.deliver(topic, type_name, wire)
        elif op == "input":
            # the typed keys reach the terminal's buffer a moment later, if they ever will
            end = _real_monotonic() + (1.0 if _ctrl_c_is_input() else 0.0)
            while not _real_select([0], [], [], 0)[0] and _real_monotonic() < end:
                _real_select([], [], [], 0.001)
            SCHED.until = SCHED.now
            SCHED.type_input()
        elif op == "signal":
            SCHED.until = float(cmd["until"])
            if NODE.exited is None and NODE.failure is None:
                self.deliver_sigint()
        else:
            os._exit(0)

    def watch(self):
        """The wall-clock guard: a thread that holds the turn ``guard`` seconds is reported, with where it is."""
        last, held = -1, 0.0
        while True:
            _real_sleep(0.25)
            task, progress = SCHED.current, SCHED.progress
            if task is None or progress != last:
                last, held = progress, 0.0
                continue
            held += 0.25
            if held >= self.guard:
                text = f"thread {task.name!r} ran {self.guard:g} s without waiting, at {_where(task)}"
                out, NODE.out = NODE.out, []  # what it logged before it held on: the lines that explain it
                with self.lock:
                    self.busy = True
                    self.channel.write({"t": SCHED.now, "next": None, "out": out, "state": "busy",
                                        "failure": {"kind": "busy", "text": text}, "code": None})  # fmt: skip
                return

    def deliver_sigint(self):
        """SIGINT, as the node would get it from a terminal: rospy shuts down, or the node's handler
        or KeyboardInterrupt runs in the main thread."""
        main = SCHED.main
        handler = _handlers.get(signal.SIGINT)
        if NODE.initialized and not NODE.disable_signals:
            NODE.signal_shutdown("signal-2")
            return
        if main is None or main not in SCHED.tasks.values():
            return
        if handler == signal.SIG_IGN:
            return
        if callable(handler) and handler is not signal.default_int_handler:
            main.pending = lambda: handler(signal.SIGINT, None)
        else:

            def interrupt():
                raise KeyboardInterrupt

            main.pending = interrupt
        SCHED.wake_all("signal", [main])


def _traceback(exc):
    """The node's traceback as Python prints it, without this runner's frames."""
    import traceback  # only once the node has failed: a run that goes well never loads it

    tb = exc.__traceback__
    while tb is not None and tb.tb_frame.f_code.co_filename not in NODE_FILES:
        tb = tb.tb_next
    return "".join(traceback.format_exception(type(exc), exc, tb or exc.__traceback__))


def main():
    fd_in, fd_out, warm, path = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], os.path.abspath(sys.argv[4])
    channel = Channel(fd_in, fd_out)
    for name in warm.split(","):
        if name != "-":
            _warm(name)
    start = channel.read()
    if start.get("op") != "start":
        os._exit(0)
    POLL_STEP[0] = float(start["poll_step"])
    seed = int(start["seed"])
    NODE.pid = 1000 + seed % 4_000_000  # a process id for anonymous names, as Linux's go: the same run to run
    NODE_FILES.add(path)
    runtime = Runtime(channel, float(start["guard"]))
    sys.argv = [path, *start["args"]]
    sys.path[0] = os.path.dirname(path)
    install()
    _seed_random(seed)
    _patch_time()
    select.select = _select
    signal.signal, signal.getsignal = _signal, _getsignal
    out, err = _Lines("stdout"), _Lines("stderr")
    sys.stdout, sys.stderr = out, err
    SCHED.on_idle = runtime.on_idle
    SCHED.stopped = lambda: NODE.failure is not None or NODE.exited is not None
    SCHED.adopt_main()
    threading.Thread(target=runtime.watch, name="mailsim guard", daemon=True).start()
    code = 0
    try:
        runpy.run_path(path, run_name="__main__")
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        if exc.code is not None and not isinstance(exc.code, int):
            err.write(f"{exc.code}\n")
    except Unsupported as exc:
        NODE.fail("unsupported", str(exc), exc)
    except KeyboardInterrupt:
        code = 130 if not NODE.shutdown else 0
    except BaseException as exc:
        NODE.fail("crashed", _traceback(exc), exc)
    out.close_line()
    err.close_line()
    if NODE.failure is None:
        NODE.signal_shutdown("node exited")
        NODE.exited = code
    while True:  # the process lives on, answering mailsim, until it is told to go
        SCHED.wait()


if __name__ == "__main__":
    main()
