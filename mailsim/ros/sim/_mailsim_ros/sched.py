"""The node's threads, run one at a time on simulated time.

Every thread of the node (its main thread, one per subscriber, one per timer) holds a turn while it
runs and gives it up only where it waits: on ROS time (``rospy.sleep``, ``Rate``, ``time.sleep``), on
an empty queue, on the keyboard (``select`` on stdin) or busy-polling the clock. The runtime thread
advances the clock only when no thread holds a turn, and wakes the threads whose time has come in a
fixed order (deadline, then the order they began to wait). So the same node, fed the same messages,
does the same things at the same simulated times, whatever the machine's load.

Plain Python (3.8 and later): this package runs under whatever interpreter runs the node.
"""

from __future__ import annotations

import _thread
import heapq
import threading
from collections import deque

_allocate = _thread.allocate_lock
"""The real lock (``threading.Lock`` is made to wait in simulated time in a node's process)."""

EPS = 1e-9
"""Times closer than this (seconds) are the same time."""

POLLS = 200
"""Clock reads in a row without waiting that make a thread a busy poller of the clock."""


class Interrupt(BaseException):
    """Raised inside a waiting thread to make it act on a signal (internal)."""


class Stopped(BaseException):
    """Raised to end a thread of a node that cannot go on (the process's failure is already set): a
    BaseException, so that the node's ``except Exception`` does not swallow it."""


class Task:
    """One scheduled thread; it runs while it holds the turn, which is handed to it by releasing ``sem``."""

    def __init__(self, name, seq):
        self.name = name
        self.seq = seq
        self.sem = _allocate()
        self.sem.acquire()
        self.deadline = None
        self.version = 0
        self.reason = None
        self.polls = 0
        self.pending = None  # a callable to run in this thread when it next wakes (a signal)
        self.thread = None
        self.hold = False
        """it waits for real, keeping the turn (while it starts a thread)"""
        self.ended = False
        self.end = None
        """the threads waiting for it to end (a :class:`Waiters`, made when one joins it)"""


class Scheduler:
    """The clock and the turn.

    A thread that gives up the turn hands it straight to the next runnable thread. When none is
    runnable, the thread giving it up does the runtime's work itself before it sleeps: it moves the
    clock to the next deadline short of :attr:`until`, or, when there is none, calls :attr:`on_idle`
    (which answers mailsim and takes its next command). So a thread that waits for a deadline of its
    own before anything else is due goes on without a switch between threads.
    """

    def __init__(self):
        self.cv = _allocate()
        self.now = 0.0
        self.until = 0.0
        self.runnable = deque()
        self.current = None
        self.heap = []
        self.seq = 0
        self.tasks = {}
        self.main = None
        self.input_waiters = []
        self.progress = 0
        self.on_idle = None
        self.stopped = lambda: False

    # --- tasks -----------------------------------------------------------------------------------

    def new_task(self, name):
        with self.cv:
            self.seq += 1
            return Task(name, self.seq)

    def adopt_main(self, name="MainThread"):
        """Make the calling thread (the node's main thread) a task holding the turn."""
        task = self.new_task(name)
        task.thread = threading.current_thread()
        with self.cv:
            self.tasks[task.thread.ident] = task
            self.current = task
            self.main = task
        return task

    def spawn(self, name, body):
        """Start ``body()`` on a new scheduled thread; it runs when it is first given a turn."""
        task = self.new_task(name)
        started = _allocate()
        started.acquire()

        def run():
            self.tasks[threading.get_ident()] = task
            started.release()
            task.sem.acquire()
            try:
                body()
            except Stopped:
                pass
            finally:
                self.exit_current()

        thread = threading.Thread(target=run, name=name, daemon=True)
        thread._mailsim_internal = True  # started as it is: it is scheduled by this method
        task.thread = thread
        thread.start()
        started.acquire()
        with self.cv:
            self.runnable.append(task)
        return task

    def task(self):
        """The calling thread's task, or None for a thread mailsim does not schedule."""
        return self.tasks.get(threading.get_ident())

    # --- giving up and taking the turn ------------------------------------------------------------

    def _wake(self, task, reason):
        """Make a waiting ``task`` runnable (lock held)."""
        if task.reason is not None or task is self.current or task in self.runnable:
            return
        task.reason = reason
        task.version += 1
        self.runnable.append(task)

    def _hand_on(self, me):
        """Give the turn to the next runnable task, doing the runtime's work while there is none.

        Returns True when the next task is ``me`` (no switch needed).
        """
        while True:
            with self.cv:
                self.progress += 1
                if self.runnable:
                    self.current = nxt = self.runnable.popleft()
                    break
                self.current = None
            self._runtime_step()
        if nxt is me:
            return True
        nxt.sem.release()
        return False

    def _runtime_step(self):
        """No task is runnable: move the clock on, or answer mailsim and take its next command."""
        self.wake_due()
        if self.runnable:
            return
        if not self.stopped():
            nd = self.next_deadline()
            if nd is not None and nd < self.until - EPS:
                with self.cv:
                    self.now = max(self.now, nd)
                self.wake_due()
                return
        self.on_idle()

    def wait(self, deadline=None, register=None):
        """Give up the turn until ``deadline`` (simulated seconds) or until woken; the wake reason.

        ``register(task)`` is called with the lock held to put the task where it will be woken from
        (a subscriber's queue, the keyboard's waiters).
        """
        task = self.task()
        if task is None:
            raise RuntimeError("a thread mailsim does not schedule cannot wait on ROS time")
        with self.cv:
            task.reason = None
            task.polls = 0
            task.deadline = deadline
            if deadline is not None:
                heapq.heappush(self.heap, (deadline, task.seq, task.version, task))
            if register is not None:
                register(task)
        if not self._hand_on(task):
            task.sem.acquire()
        reason = task.reason
        task.reason = None
        if task.pending is not None:
            action, task.pending = task.pending, None
            action()
        return reason

    def exit_current(self):
        """The calling task ends: hand the turn on."""
        task = self.tasks.pop(threading.get_ident(), None)
        if task is not None:
            task.ended = True
            if task.end is not None:
                task.end.notify("ended")
        if task is not None and self.current is task:
            self._hand_on(None)

    # --- the clock -------------------------------------------------------------------------------

    def poll(self):
        """A read of the clock; a thread that reads it again and again without waiting waits a step."""
        task = self.tasks.get(threading.get_ident())
        if task is None:
            return
        task.polls += 1
        if task.polls >= POLLS:
            self.wait(self.now + POLL_STEP[0])

    def next_deadline(self):
        with self.cv:
            while self.heap and self.heap[0][2] != self.heap[0][3].version:
                heapq.heappop(self.heap)
            return self.heap[0][0] if self.heap else None

    def wake_due(self):
        """Wake every task whose deadline has come."""
        with self.cv:
            while self.heap and self.heap[0][0] <= self.now + EPS:
                _deadline, _, version, task = heapq.heappop(self.heap)
                if version == task.version:
                    self._wake(task, "time")

    def wake_all(self, reason, tasks=None):
        with self.cv:
            for task in sorted(tasks if tasks is not None else self.tasks.values(), key=lambda t: t.seq):
                if task is not self.current and task.reason is None and task not in self.runnable:
                    self._wake(task, reason)

    def type_input(self):
        """Keys have been typed at the node's terminal: wake the threads waiting on it."""
        with self.cv:
            waiters, self.input_waiters = self.input_waiters, []
            for task, version in waiters:
                self.wake_if(task, version, "input")

    def wake_if(self, task, version, reason):
        """Wake ``task`` if it still waits the wait it registered at ``version`` (lock held)."""
        if task.version == version:
            self._wake(task, reason)


class Waiters:
    """The threads waiting for one thing (a message, a guard condition, a shutdown), each woken once by it.

    A thread may wait for several things at once (an executor waits for all its subscriptions): the first of
    them to happen wakes it, and its registrations with the others are stale from then on (its version has
    moved on), dropped at the next registration.
    """

    __slots__ = ("items",)

    def __init__(self):
        self.items = []

    def register(self, task):
        """``task`` waits here (called by :meth:`Scheduler.wait` with the lock held)."""
        items = self.items
        if items:
            items[:] = [(t, v) for t, v in items if t.version == v and t is not task]
        items.append((task, task.version))

    def notify(self, reason):
        """Wake the threads waiting here (the lock not held)."""
        if self.items:
            items, self.items = self.items, []
            with SCHED.cv:
                for task, version in items:
                    SCHED.wake_if(task, version, reason)


POLL_STEP = [0.02]
"""How far a busy poller of the clock waits, seconds (set from the simulation's step)."""

SCHED = Scheduler()
