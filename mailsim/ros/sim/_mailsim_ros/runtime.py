"""The runtime of a node's process: it answers mailsim whenever the node's threads all wait, and guards the clock.

mailsim's commands (:class:`~_mailsim_ros.protocol.Op`) come one at a time, each answered by one reply.
:class:`Runtime` is the scheduler's idle work (:attr:`~_mailsim_ros.sched.Scheduler.on_idle`): when no thread
of the node can run before the time mailsim allowed, it sends the reply (the records of the graph's outbox,
the process's state) and takes the next command. A watch thread outside the lock-step reports a thread that
holds the turn for the wall-clock guard without waiting. Plain Python (3.8 and later).
"""

from __future__ import annotations

import _thread
import sys
import time

from . import world
from .graph import GRAPH, NODE_FILES
from .protocol import Failure, Op, Reply, State
from .sched import SCHED

_real_sleep = time.sleep
_real_monotonic = time.monotonic


def ctrl_c_is_input():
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


def where(task):
    """Where ``task``'s thread is: the innermost frame of the node's own files, else its innermost frame."""
    frame = sys._current_frames().get(task.thread.ident) if task.thread is not None else None
    inner = None
    while frame is not None:
        if frame.f_code.co_filename in NODE_FILES and inner is None:
            inner = frame
        frame = frame.f_back
    top = sys._current_frames().get(task.thread.ident) if task.thread is not None else None
    shown = inner or top
    if shown is None:
        return "an unknown place"
    return f"{shown.f_code.co_filename}:{shown.f_lineno} in {shown.f_code.co_name}"


def _cpu(task):
    """The CPU time ``task``'s thread has used, seconds, or None where it cannot be read."""
    try:
        return time.clock_gettime(time.pthread_getcpuclockid(task.thread.ident))
    except (AttributeError, OSError, TypeError, ValueError):
        return None


class Runtime:
    """Answers mailsim over ``channel`` whenever the node's threads all wait, and takes its next command."""

    def __init__(self, channel, guard):
        self.channel, self.guard = channel, guard
        self.lock = _thread.allocate_lock()
        self.busy = False
        self.replies = 0

    def reply(self):
        self.replies += 1
        out, GRAPH.out = GRAPH.out, []
        reply = Reply(SCHED.now, SCHED.next_deadline(), out, GRAPH.state, GRAPH.failure, GRAPH.exited)
        with self.lock:
            if not self.busy:
                self.channel.write(reply.wire())

    def command(self):
        """The next command from mailsim; the process ends when mailsim has gone."""
        try:
            return self.channel.read()
        except EOFError:
            import os

            os._exit(0)  # mailsim has gone: so does the node

    def on_idle(self):
        self.reply()
        cmd = self.command()
        op = cmd["op"]
        if op == Op.ADVANCE:
            with SCHED.cv:
                SCHED.now = max(SCHED.now, float(cmd["now"]))
                SCHED.until = float(cmd["until"])
            for topic, type_name, wire in cmd["msgs"]:
                GRAPH.deliver(topic, type_name, wire)
            for notice in cmd.get("notices", ()):
                for listener in GRAPH.listeners:
                    listener(*notice)
        elif op == Op.INPUT:
            # the typed keys reach the terminal's buffer a moment later, if they ever will
            end = _real_monotonic() + (1.0 if ctrl_c_is_input() else 0.0)
            while not world._real_select([0], [], [], 0)[0] and _real_monotonic() < end:
                world._real_select([], [], [], 0.001)
            SCHED.until = SCHED.now
            SCHED.type_input()
        elif op == Op.REPLACED:
            SCHED.until = SCHED.now
            if GRAPH.on_replaced is not None and not GRAPH.over:
                GRAPH.on_replaced(int(cmd["node"]))
        elif op == Op.SIGNAL:
            SCHED.until = float(cmd["until"])
            if not GRAPH.over:
                world.deliver_sigint()
        else:
            import os

            os._exit(0)

    def watch(self):
        """The wall-clock guard: a thread that holds the turn ``guard`` seconds is reported, with where it is; so are
        threads that hand the turn to each other for as long without the clock moving (answering each other's
        messages at one instant)."""
        last, held, replies, busy, cpu0 = -1, 0.0, -1, 0.0, None
        while True:
            _real_sleep(0.25)
            task, progress = SCHED.current, SCHED.progress
            if task is None or self.replies != replies:
                replies, busy = self.replies, 0.0
            else:
                busy += 0.25
            if task is None or progress != last:
                last, held, cpu0 = progress, 0.0, _cpu(task)
                if busy < self.guard:
                    continue
            else:
                held += 0.25
            if held >= self.guard:
                text = f"thread {task.name!r} ran {self.guard:g} s without waiting, at {where(task)}"
                cpu = _cpu(task)
                if cpu is not None and cpu0 is not None:  # how much of it was computing, not waiting outside ROS
                    text += f" (using {cpu - cpu0:.1f} s of CPU)"
            elif busy >= self.guard:
                names = ", ".join(sorted(t.name for t in list(SCHED.tasks.values()) if t is not SCHED.main))
                text = (
                    f"its threads ({names}) ran {self.guard:g} s at {SCHED.now:.2f} s handing each other the turn "
                    "without waiting on ROS time (a callback answering another's messages with its own?)"
                )
            else:
                continue
            out, GRAPH.out = GRAPH.out, []  # what it logged before it held on: the lines that explain it
            reply = Reply(SCHED.now, None, out, State.BUSY, Failure(text), None)
            with self.lock:
                self.busy = True
                self.channel.write(reply.wire())
            return
