"""A node's process: ``python -m _mailsim_ros IN_FD OUT_FD WARM NODE.py``.

The process imports the ``WARM`` modules (comma-separated, or ``-``), if it can, then waits for mailsim's
``start`` (the node's arguments, the wall-clock guard, the busy poller's step and the seed of its random
numbers), so that it can be started before its episode begins. It then becomes the node's world
(:mod:`~_mailsim_ros.world`) and runs the node file as ``__main__`` in its main thread, with ``sys.argv`` as
rosrun or ros2 run gives it, while the runtime (:mod:`~_mailsim_ros.runtime`) answers mailsim whenever the
node's threads all wait.
"""

from __future__ import annotations

import os
import runpy
import sys
import threading

from . import faults, world
from .graph import GRAPH, NODE_FILES
from .protocol import Channel, Op, State
from .runtime import Runtime
from .sched import POLL_STEP, SCHED
from .unsupported import Unsupported, install


def _traceback(exc):
    """The node's traceback as Python prints it, without this runner's frames."""
    import traceback  # only once the node has failed: a run that goes well never loads it

    tb = exc.__traceback__
    while tb is not None and tb.tb_frame.f_code.co_filename not in NODE_FILES:
        tb = tb.tb_next
    return "".join(traceback.format_exception(type(exc), exc, tb or exc.__traceback__))


def _run(path):
    """Run the node file at ``path`` as ``__main__``; its exit status."""
    try:
        runpy.run_path(path, run_name="__main__")
    except SystemExit as exc:
        if exc.code is not None and not isinstance(exc.code, int):
            world.ERR.write(f"{exc.code}\n")
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    except Unsupported as exc:
        GRAPH.fail(State.UNSUPPORTED, str(exc), exc)
    except KeyboardInterrupt:
        return 0 if GRAPH.shut_down else 130
    except BaseException as exc:
        missing = faults.missing_module(exc)
        if missing is not None:  # bad input: an interpreter without a module the node imports
            GRAPH.fail(State.UNSUPPORTED, missing, exc)
        else:
            GRAPH.fail(State.CRASHED, faults.crash_text(exc, _traceback(exc)), exc)
    return 0


def main():
    fd_in, fd_out, warm, path = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3], os.path.abspath(sys.argv[4])
    channel = Channel(fd_in, fd_out)
    for name in warm.split(","):
        if name != "-":
            world.warm(name)
    try:
        start = channel.read()
    except EOFError:
        os._exit(0)
    if start.get("op") != Op.START:
        os._exit(0)
    POLL_STEP[0] = float(start["poll_step"])
    world.CLOCK.set(start["clock"])
    seed = int(start["seed"])
    GRAPH.pid = 1000 + seed % 4_000_000  # a process id for anonymous names, as Linux's go: the same run to run
    GRAPH.targets = [int(t) for t in start.get("targets", ())]
    NODE_FILES.add(path)
    runtime = Runtime(channel, float(start["guard"]))
    sys.argv = [path, *start["args"]]
    sys.path[0] = os.path.dirname(path)
    install()
    world.enter(seed)
    SCHED.on_idle = runtime.on_idle
    SCHED.stopped = lambda: GRAPH.over
    SCHED.adopt_main()
    guard = threading.Thread(target=runtime.watch, name="mailsim guard", daemon=True)
    guard._mailsim_internal = True  # outside the lock-step: it watches it
    guard.start()
    code = _run(path)
    world.leave()
    GRAPH.finish(code)
    while True:  # the process lives on, answering mailsim, until it is told to go
        SCHED.wait()


if __name__ == "__main__":
    main()
