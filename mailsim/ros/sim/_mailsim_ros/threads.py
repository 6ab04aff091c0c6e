"""The node's own threads, scheduled as its callbacks' threads are.

A thread the node starts with ``threading`` (``threading.Thread(target=rclpy.spin, args=(node,))``, a
``threading.Timer``, a worker of its own) becomes one of the scheduler's threads: it runs only while it
holds the turn and gives it up where it waits. So that it can wait, the locks the node makes
(``threading.Lock``, ``RLock``, and the ``Condition``, ``Event``, ``Semaphore`` and ``queue.Queue`` built on
them) wait in simulated time when a scheduled thread blocks on one, and ``Thread.join`` waits for the
thread's end in simulated time. A lock taken by a thread mailsim does not schedule behaves as it always
does. What is not scheduled: a wait inside C code (``queue.SimpleQueue``, ``concurrent.futures``' work
queue, a socket) holds the turn; the wall-clock guard then stops the node, saying where.

Plain Python (3.8 and later).
"""

from __future__ import annotations

import _thread
import sys
import threading

from .sched import EPS, SCHED, Stopped, Waiters

_allocate = _thread.allocate_lock
_real_start = threading.Thread.start
_real_join = threading.Thread.join
_real_is_alive = threading.Thread.is_alive


class Lock:
    """A lock whose blocking ``acquire`` by a scheduled thread waits in simulated time, giving up the turn."""

    __slots__ = ("_lock", "_waiters")

    def __init__(self):
        self._lock = _allocate()
        self._waiters = Waiters()

    def acquire(self, blocking=True, timeout=-1):
        if self._lock.acquire(False):
            return True
        if not blocking:
            return False
        task = SCHED.task()
        if task is None or task.hold:
            return self._lock.acquire(True, timeout)
        deadline = None if timeout is None or timeout < 0 else SCHED.now + timeout
        while True:
            SCHED.wait(deadline, register=self._waiters.register)
            if self._lock.acquire(False):
                return True
            if deadline is not None and SCHED.now >= deadline - EPS:
                return False

    def release(self):
        self._lock.release()
        self._waiters.notify("lock")

    def __enter__(self):
        return self.acquire()

    def __exit__(self, *exc):
        self.release()

    def locked(self):
        return self._lock.locked()

    def _at_fork_reinit(self):
        self._lock, self._waiters = _allocate(), Waiters()

    def __repr__(self):
        return f"<{'locked' if self.locked() else 'unlocked'} {type(self).__module__}.Lock object>"


def _start(self):
    """``Thread.start`` of a thread the node starts: it becomes a scheduled thread, runnable at once."""
    me = SCHED.task()
    if me is None:
        return _real_start(self)
    if getattr(self, "_mailsim_internal", False):  # one of mailsim's, scheduled by who starts it
        held, me.hold = me.hold, True
        try:
            return _real_start(self)
        finally:
            me.hold = held
    task = SCHED.new_task(self.name)
    run = self.run
    registered = _allocate()
    registered.acquire()

    def scheduled():
        with SCHED.cv:
            SCHED.tasks[_thread.get_ident()] = task
        task.thread = self
        registered.release()
        task.sem.acquire()
        try:
            run()
        except Stopped:
            pass
        except SystemExit:
            pass
        except BaseException:
            _report(self)
        finally:
            SCHED.exit_current()

    self.run = scheduled
    self._mailsim_task = task
    held, me.hold = me.hold, True  # the thread's start is waited for as it is, holding the turn: it takes no time
    try:
        _real_start(self)
    finally:
        me.hold = held
    registered.acquire()
    with SCHED.cv:
        SCHED.runnable.append(task)
    return None


def _report(thread):
    """A scheduled thread's exception, reported as threading reports one (still holding the turn)."""
    from .protocol import State
    from .unsupported import Unsupported

    exc_type, exc, tb = sys.exc_info()
    if isinstance(exc, Unsupported):
        from .graph import GRAPH

        GRAPH.fail(State.UNSUPPORTED, str(exc), exc)
        return
    threading.excepthook(threading.ExceptHookArgs([exc_type, exc, tb, thread]))


def _join(self, timeout=None):
    """``Thread.join`` of a scheduled thread by a scheduled thread: waits for its end in simulated time."""
    task = getattr(self, "_mailsim_task", None)
    me = SCHED.task()
    if task is None or me is None or me.hold:
        return _real_join(self, timeout)
    if self is threading.current_thread():
        raise RuntimeError("cannot join current thread")
    deadline = None if timeout is None else SCHED.now + max(0.0, float(timeout))
    if task.end is None:
        task.end = Waiters()
    while not task.ended:
        if deadline is not None and SCHED.now >= deadline - EPS:
            return None
        SCHED.wait(deadline, register=task.end.register)
    held, me.hold = me.hold, True  # its last bytecodes, outside the turn: waited for as they are
    try:
        _real_join(self)
    finally:
        me.hold = held
    return None


def _is_alive(self):
    task = getattr(self, "_mailsim_task", None)
    return _real_is_alive(self) if task is None else not task.ended


def _rlock(*args, **kwargs):
    return threading._PyRLock(*args, **kwargs)


def install(now):
    """Schedule the threads the node starts from now on, and make the locks it makes wait in simulated time
    (``now`` reads simulated time, for the timeouts ``threading`` and ``queue`` compute themselves)."""
    threading.Thread.start = _start
    threading.Thread.join = _join
    threading.Thread.is_alive = _is_alive
    threading.Lock = threading._allocate_lock = Lock
    threading.RLock = _rlock
    threading._time = now
    queue = sys.modules.get("queue")
    if queue is not None:
        queue.time = now
