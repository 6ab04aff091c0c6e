"""A node's process: ``python -m _mailsim_ros IN_FD OUT_FD WARM TARGET``.

``TARGET`` is ``NODE.py``, a node file run as ``__main__``, or ``--entry MODULE:FUNCTION ROOT FILE...``, a
package's entry point called as ``ros2 run`` calls a console script (``sys.exit(FUNCTION())``), its module
imported from ``ROOT``; the ``FILE``s are the node's own (the module's package), where its errors are placed.
The process imports the ``WARM`` modules (comma-separated, or ``-``), if it can, then waits for mailsim's
``start`` (the node's arguments, the wall-clock guard, the busy poller's step and the seed of its random
numbers), so that it can be started before its episode begins. It then becomes the node's world
(:mod:`~_mailsim_ros.world`) and runs the node in its main thread, with ``sys.argv`` as rosrun or ros2 run
gives it, while the runtime (:mod:`~_mailsim_ros.runtime`) answers mailsim whenever the node's threads all
wait.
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
    return _status(lambda: runpy.run_path(path, run_name="__main__"))


def _call(entry):
    """Call the entry point ``module:function`` as a console script does, ``sys.exit(function())``; its exit
    status."""
    module_name, _, attrs = entry.partition(":")

    def console_script():
        import importlib

        target = importlib.import_module(module_name)
        for attr in attrs.split("."):
            target = getattr(target, attr)
        sys.exit(target())

    return _status(console_script)


def _status(node):
    """Run ``node()``, the node's main; its exit status (its failure is the graph's)."""
    try:
        node()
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
    fd_in, fd_out, warm = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
    entry = root = None
    if sys.argv[4] == "--entry":
        entry, root = sys.argv[5], os.path.abspath(sys.argv[6])
        files = [os.path.abspath(f) for f in sys.argv[7:]]
    else:
        files = [os.path.abspath(sys.argv[4])]
    path = files[0]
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
    NODE_FILES.update(files)
    runtime = Runtime(channel, float(start["guard"]))
    sys.argv = [path, *start["args"]]
    sys.path[0] = root if root is not None else os.path.dirname(path)
    install()
    world.enter(seed)
    SCHED.on_idle = runtime.on_idle
    SCHED.stopped = lambda: GRAPH.over
    SCHED.adopt_main()
    guard = threading.Thread(target=runtime.watch, name="mailsim guard", daemon=True)
    guard._mailsim_internal = True  # outside the lock-step: it watches it
    guard.start()
    code = _run(path) if entry is None else _call(entry)
    world.leave()
    GRAPH.finish(code)
    while True:  # the process lives on, answering mailsim, until it is told to go
        SCHED.wait()


if __name__ == "__main__":
    main()
