"""rclpy.timer: timers on a node's clock, and Rate.

A timer first becomes ready one period after it starts, and then once a period, on the phase it started
with: when its callback ran late, the periods it missed are skipped (rcl's rule). It is run by whichever
executor spins its node. A :class:`Rate` is a timer whose callback wakes the threads sleeping on it: its
``sleep`` returns only when an executor runs that timer, so a ``rate.sleep()`` in a callback of the
single-threaded executor that spins the node would wait for ever (on the robot the node hangs there). Here
the node is stopped with one line saying where.
"""

from __future__ import annotations

from _mailsim_ros.graph import GRAPH, caller
from _mailsim_ros.protocol import State
from _mailsim_ros.sched import EPS, SCHED, Stopped, Waiters

from ._handle import OwnHandle
from .exceptions import InvalidHandle, ROSInterruptException


def _now_ns():
    return round(SCHED.now * 1e9)


class Timer(OwnHandle):
    """Calls ``callback`` every ``timer_period_ns`` of ``clock``: call :meth:`Node.create_timer`, not this."""

    def __init__(self, callback, callback_group, timer_period_ns, clock, *, context=None, autostart=True, node=None):
        self._node, self._clock = node, clock
        self.callback, self.callback_group = callback, callback_group
        self._period = int(timer_period_ns)
        self._last = _now_ns()
        self._next = self._last + self._period
        self._canceled = not autostart
        self._destroyed = False
        self._executor_event = False

    def __enter__(self):
        if self._destroyed:
            raise InvalidHandle("cannot use Destroyable because destruction was requested")
        return self

    def destroy(self):
        self._destroyed = True
        self._canceled = True

    @property
    def clock(self):
        return self._clock

    @property
    def timer_period_ns(self):
        return self._period

    @timer_period_ns.setter
    def timer_period_ns(self, value):
        self._period = int(value)
        self._next = self._last + self._period

    def is_ready(self):
        return not self._canceled and SCHED.now >= self._next / 1e9 - EPS

    def deadline(self):
        """When it next becomes ready, simulated seconds; None while canceled."""
        return None if self._canceled else self._next / 1e9

    def is_canceled(self):
        return self._canceled

    def cancel(self):
        self._canceled = True

    def reset(self):
        self._last = _now_ns()
        self._next = self._last + self._period
        self._canceled = False

    def time_since_last_call(self):
        return _now_ns() - self._last

    def time_until_next_call(self):
        return None if self._canceled else self._next - _now_ns()

    def _call(self):
        """The timer's call is taken (rcl_timer_call): the next on its phase, skipping what it missed. A call
        taken exactly on a later period's time skips that one too, as a real one, a little past it, does."""
        now = _now_ns()
        self._last = now
        self._next += self._period
        if self._next <= now:
            if self._period == 0:
                self._next = now
            else:
                self._next += (1 + (now - self._next) // self._period) * self._period


class Rate:
    """Sleeps so that a loop runs at a rate: call :meth:`Node.create_rate`, not this."""

    def __init__(self, timer, *, context):
        self._timer = timer
        self._is_shutdown = False
        self._is_destroyed = False
        self._fired = False
        self._waiters = Waiters()
        self._num_sleepers = 0
        timer.callback = self._fire
        context.on_shutdown(self._on_shutdown)

    def _fire(self):
        self._fired = True
        self._waiters.notify("rate")

    def _on_shutdown(self):
        self._is_shutdown = True
        self.destroy()

    def destroy(self):
        self._is_destroyed = True
        self._waiters.notify("destroyed")

    def sleep(self):
        """Wait until the rate's timer runs next."""
        if self._is_shutdown:
            raise ROSInterruptException()
        if self._is_destroyed:
            raise RuntimeError("Rate cannot sleep because it has been destroyed")
        if self._timer._destroyed:
            self.destroy()
            raise InvalidHandle("Rate cannot sleep because the timer has been destroyed")
        where = caller(2)
        self._num_sleepers += 1
        try:
            while not self._fired and not self._is_destroyed:
                deadline = self._check(where)
                SCHED.wait(deadline, register=self._waiters.register)
        finally:
            self._num_sleepers -= 1
            if self._num_sleepers == 0:
                self._fired = False
            if self._is_shutdown:
                self.destroy()
                raise ROSInterruptException()

    def _check(self, where):
        """Stop the node if nothing can ever run the rate's timer; else when to look again (or None)."""
        node = self._timer._node
        executor = node.executor if node is not None else None
        spinners = executor._spinners if executor is not None and node in executor._nodes else []
        me = SCHED.task()
        if spinners and all(task is me for task in spinners) and not executor._concurrent:
            _hang(where, "in a callback of the single-threaded executor that must run the rate's timer")
        if spinners:
            return None
        due = self._timer.deadline()
        if due is not None and SCHED.now >= due + self._timer._period / 1e9 - EPS:
            _hang(where, "while nothing spins its node, and only an executor spinning it runs the rate's timer")
        return None if due is None else due + self._timer._period / 1e9


def _hang(where, why):
    text = (
        f"{where or 'the node'}: rate.sleep() {why}: it would wait for ever (on the robot the node hangs "
        "here); sleep with time.sleep, or spin the node in another thread (rclpy.spin in a thread of its own, "
        "or a MultiThreadedExecutor) and sleep there"
    )
    GRAPH.fail(State.CRASHED, text)
    raise Stopped(text)
