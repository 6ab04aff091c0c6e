"""rclpy.executors: what runs a node's callbacks, and on which thread, over mailsim's scheduler.

An executor waits, on the thread that spins it, until something of its nodes is ready: a timer whose time
has come, a subscription with a message waiting, a guard condition triggered. After each wait it yields
what is ready in rclpy's order, node by node (in the order they were added: rclpy keeps them in a set,
whose order is the memory's; here it is fixed): its timers first, then its subscriptions, then its guard
conditions, one message per ready subscription per wait. ``spin_once`` runs one of them; the next
``spin_once`` the next, until they are used up and it waits again.

:class:`SingleThreadedExecutor` runs each callback on the spinning thread: while one runs (or sleeps), no
other does. :class:`MultiThreadedExecutor` hands each to a pool of ``num_threads`` threads (4 by default,
the cores of the TurtleBot3's Raspberry Pi 4), as far as the callback groups allow: a
:class:`~rclpy.callback_groups.MutuallyExclusiveCallbackGroup` (every node's default) runs one at a time, a
:class:`~rclpy.callback_groups.ReentrantCallbackGroup` any number. The pool's threads are mailsim's, so
they take turns as every node thread does, and a run repeats to the bit.

A callback's exception propagates out of ``spin``. When the context is shut down during a wait (rclpy's
SIGINT handler does it), the wait raises :class:`ExternalShutdownException`.
"""

from __future__ import annotations

from collections import deque

from _mailsim_ros.graph import GRAPH
from _mailsim_ros.protocol import State
from _mailsim_ros.sched import EPS, SCHED, Waiters
from _mailsim_ros.unsupported import Unsupported

from .signals import SIGINT_WAITERS
from .task import Task
from .utilities import get_default_context, timeout_sec_to_nsec


class TimeoutException(Exception):
    """Signal that a timeout occurred."""


class ShutdownException(Exception):
    """Signal that executor was shut down."""


class ExternalShutdownException(Exception):
    """Context has been shutdown."""


class ConditionReachedException(Exception):
    """Future has been completed."""


class TimeoutObject:
    """A timeout that can change while it is used (``spin_until_future_complete``)."""

    def __init__(self, timeout):
        self.timeout = timeout


async def await_or_execute(callback, *args):
    """Await a callback if it is a coroutine, else execute it."""
    import inspect

    if inspect.iscoroutinefunction(callback):
        return await callback(*args)
    return callback(*args)


_COROUTINES = {}
"""callback -> whether it is a coroutine function (asked once per callback: inspect's answer takes a while)"""


def _is_coroutine(callback):
    try:
        return _COROUTINES[callback]
    except KeyError:
        import inspect

        answer = _COROUTINES[callback] = inspect.iscoroutinefunction(callback)
        return answer
    except TypeError:  # not hashable
        import inspect

        return inspect.iscoroutinefunction(callback)


class _Handler:
    """A plain callback's work as an executor runs it, done when called (what rclpy's handler task does for it,
    without a coroutine); a future of its outcome, as a task is."""

    __slots__ = ("_done", "_exception", "_executing", "_guard", "_result", "_shutdown", "_take", "entity")

    def __init__(self, entity, take, guard, shutdown):
        self.entity, self._take, self._guard, self._shutdown = entity, take, guard, shutdown
        self._done = self._executing = False
        self._result = self._exception = None

    def __call__(self):
        if self._done or self._executing:
            return
        self._executing = True
        entity, guard = self.entity, self._guard
        try:
            if self._shutdown or not entity.callback_group.beginning_execution(entity):
                entity._executor_event = False
                guard.trigger()
                return
            call = self._take(entity)
            entity._executor_event = False
            guard.trigger()
            try:
                if call is not None:
                    callback, args = call
                    self._result = callback(*args)
            except Exception as exc:
                self._exception = exc
            finally:
                entity.callback_group.ending_execution(entity)
                guard.trigger()
        finally:
            self._executing = False
            self._done = True

    def done(self):
        return self._done

    def executing(self):
        return self._executing

    def exception(self):
        return self._exception

    def result(self):
        if self._exception is not None:
            raise self._exception
        return self._result


class _Wake:
    """An executor's own guard condition (rclpy's ``Executor._guard``): it wakes the executor's waiting thread
    when its work may have changed (a node added or removed, an entity made, a callback done, a shutdown).
    It holds no flag: a thread that is not waiting gathers the executor's entities afresh before it waits, which
    is all the flag would make it do."""

    __slots__ = ("waiters",)

    def __init__(self):
        self.waiters = Waiters()

    def trigger(self):
        self.waiters.notify("guard")

    def destroy(self):
        pass


class Executor:
    """The base class for an executor (a custom one defines :meth:`spin_once`)."""

    _concurrent = False
    """whether its callbacks may run on threads other than the spinning one"""

    def __init__(self, *, context=None):
        self._context = get_default_context() if context is None else context
        self._nodes = []
        self._tasks = []
        """(task, entity, node) in progress, oldest first"""
        self._guard = _Wake()
        self._is_shutdown = False
        self._cb_iter = None
        self._last_args = self._last_kwargs = None
        self._spinners = []
        """the threads inside this executor's spin now"""
        self._context.on_shutdown(self.wake)

    @property
    def context(self):
        return self._context

    def create_task(self, callback, *args, **kwargs):
        task = Task(callback, args, kwargs, executor=self)
        self._tasks.append((task, None, None))
        self._guard.trigger()
        return task

    def shutdown(self, timeout_sec=None):
        if not self._is_shutdown:
            self._is_shutdown = True
            self._guard.trigger()
        self._nodes = []
        self._cb_iter = None
        self._last_args = self._last_kwargs = None
        return True

    def add_node(self, node):
        if node in self._nodes:
            return False
        self._nodes.append(node)
        node.executor = self
        self._guard.trigger()
        return True

    def remove_node(self, node):
        if node in self._nodes:
            self._nodes.remove(node)
            self._guard.trigger()

    def wake(self):
        if self._guard is not None:
            self._guard.trigger()

    def get_nodes(self):
        return list(self._nodes)

    def spin(self):
        while self._context.ok() and not self._is_shutdown:
            self.spin_once()

    def spin_until_future_complete(self, future, timeout_sec=None):
        future.add_done_callback(lambda _: self.wake())
        if timeout_sec is None or timeout_sec < 0:
            while self._context.ok() and not future.done() and not self._is_shutdown:
                self.spin_once_until_future_complete(future, timeout_sec)
        else:
            end = SCHED.now + timeout_sec
            left = TimeoutObject(timeout_sec)
            while self._context.ok() and not future.done() and not self._is_shutdown:
                self.spin_once_until_future_complete(future, left)
                if SCHED.now >= end - EPS:
                    return
                left.timeout = end - SCHED.now

    def spin_once(self, timeout_sec=None):
        raise NotImplementedError()

    def spin_once_until_future_complete(self, future, timeout_sec=None):
        raise NotImplementedError()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.shutdown()

    # --- taking work ------------------------------------------------------------------------------
    # Each take returns the callback to run and its arguments, or None when there is nothing to run; it is what
    # rclpy's _take_* do, the entity taken off the wait list.

    def _take_timer(self, tmr):
        if tmr._destroyed:
            return None
        tmr._call()
        return None if tmr.callback is None else (tmr.callback, ())

    def _take_subscription(self, sub):
        taken = sub._take()
        if taken is None:
            return None
        return sub.callback, taken

    def _take_guard_condition(self, gc):
        gc._executor_triggered = False
        return None if gc.callback is None else (gc.callback, ())

    def _make_handler(self, entity, node, take):
        """The work of a ready entity, as rclpy's handler task does it: the callback group's permission, the take,
        the callback, the group's release, and a trigger of the executor's guard between them. A coroutine
        callback runs in a :class:`Task` that resumes as it awaits; any other runs at once in a :class:`_Handler`."""
        entity._executor_event = True
        if not _is_coroutine(entity.callback):
            return _Handler(entity, take, self._guard, self._is_shutdown)
        guard = self._guard

        async def handler(entity, gc, is_shutdown):
            if is_shutdown or not entity.callback_group.beginning_execution(entity):
                entity._executor_event = False
                gc.trigger()
                return
            call = take(entity)
            entity._executor_event = False
            gc.trigger()
            try:
                if call is not None:
                    callback, args = call
                    await await_or_execute(callback, *args)
            finally:
                entity.callback_group.ending_execution(entity)
                gc.trigger()

        task = Task(handler, (entity, guard, self._is_shutdown), executor=self)
        self._tasks.append((task, entity, node))
        return task

    def can_execute(self, entity):
        return not entity._executor_event and entity.callback_group.can_execute(entity)

    # --- the wait ---------------------------------------------------------------------------------

    def _wait_for_ready_callbacks(self, timeout_sec=None, nodes=None, condition=lambda: False):
        """Yield (handler, entity, node) for what is ready; TimeoutException when the time ran out."""
        timeout = timeout_sec.timeout if isinstance(timeout_sec, TimeoutObject) else timeout_sec
        timeout_ns = timeout_sec_to_nsec(timeout)
        deadline = None if timeout_ns < 0 else SCHED.now + timeout_ns / 1e9
        can_execute = self.can_execute
        yielded = False
        while not yielded and not self._is_shutdown and not condition():
            nodes_to_use = self.get_nodes() if nodes is None else nodes
            if self._tasks:
                for task, entity, node in reversed(list(self._tasks)):
                    if not task.executing() and not task.done() and (node is None or node in nodes_to_use):
                        yielded = True
                        yield task, entity, node
                self._tasks = [t for t in self._tasks if not t[0].done()]

            gathered = []
            """per node: its timers, subscriptions and guard conditions that may run now"""
            for node in nodes_to_use:
                guards = [gc for gc in node._guards if can_execute(gc)]
                for gc in guards:
                    if gc._executor_triggered:  # triggered but not taken: it stays ready
                        gc._triggered = True
                timers = [t for t in node._timers if can_execute(t)]
                subs = [s for s in node._subscriptions if can_execute(s)]
                gathered.append((node, timers, subs, guards))

            self._wait(gathered, 0.0 if timeout_ns == 0 else deadline)
            if self._is_shutdown:
                raise ShutdownException()
            if not self._context.ok():
                raise ExternalShutdownException()

            # what is ready after the wait, node by node: timers, then subscriptions, then guard conditions
            ready = []
            for node, timers, subs, guards in gathered:
                timers = [t for t in timers if t.is_ready()]
                subs = [s for s in subs if s.inbox.items]
                for gc in guards:
                    if gc._triggered:
                        gc._triggered = False
                        gc._executor_triggered = True
                ready.append((node, timers, subs, guards))
            for node, timers, subs, guards in ready:
                for tmr in timers:
                    if tmr.is_ready() and tmr.callback_group.can_execute(tmr):
                        yielded = True
                        yield self._make_handler(tmr, node, self._take_timer), tmr, node
                for sub in subs:
                    if sub.callback_group.can_execute(sub):
                        yielded = True
                        yield self._make_handler(sub, node, self._take_subscription), sub, node
                for gc in guards:
                    if gc._executor_triggered and gc.callback_group.can_execute(gc):
                        yielded = True
                        yield self._make_handler(gc, node, self._take_guard_condition), gc, node

            if timeout_ns == 0 or (deadline is not None and SCHED.now >= deadline - EPS):
                raise TimeoutException()
        if self._is_shutdown:
            raise ShutdownException()
        if condition():
            raise ConditionReachedException()

    def _wait(self, gathered, deadline):
        """Wait until one of the gathered entities is ready, the executor is woken, the context shuts down, or
        ``deadline`` comes (None: no limit)."""
        due = []
        waiters = [self._guard.waiters, self._context._waiters, SIGINT_WAITERS]
        for _node, timers, subs, guards in gathered:
            for tmr in timers:
                if tmr.is_ready():
                    return
                if not tmr._canceled:
                    due.append(tmr._next / 1e9)
            for sub in subs:
                if sub.inbox.items:
                    return
                waiters.append(sub.inbox.waiters)
            for gc in guards:
                if gc._triggered:
                    return
                waiters.append(gc._waiters)
        if not self._context.ok() or (deadline is not None and SCHED.now >= deadline - EPS):
            return
        if deadline is not None:
            due.append(deadline)

        def register(task):
            for waiting in waiters:
                waiting.register(task)

        SCHED.wait(min(due) if due else None, register=register)

    def wait_for_ready_callbacks(self, *args, **kwargs):
        """The next ready callback (the generator of :meth:`_wait_for_ready_callbacks`, kept between calls)."""
        while True:
            if self._cb_iter is None or self._last_args != args or self._last_kwargs != kwargs:
                self._last_args, self._last_kwargs = args, kwargs
                self._cb_iter = self._wait_for_ready_callbacks(*args, **kwargs)
            try:
                return next(self._cb_iter)
            except StopIteration:
                self._cb_iter = None

    def _spinning(self, run):
        """Run ``run()`` as a spin of this executor on the calling thread."""
        me = SCHED.task()
        self._spinners.append(me)
        try:
            run()
        finally:
            self._spinners.remove(me)


class SingleThreadedExecutor(Executor):
    """Runs callbacks in the thread that calls :meth:`Executor.spin`."""

    def _spin_once_impl(self, timeout_sec=None, wait_condition=lambda: False):
        try:
            handler, _entity, _node = self.wait_for_ready_callbacks(timeout_sec, None, wait_condition)
        except (ShutdownException, TimeoutException, ConditionReachedException):
            return
        handler()
        if handler.exception() is not None:
            raise handler.exception()
        handler.result()

    def spin_once(self, timeout_sec=None):
        self._spinning(lambda: self._spin_once_impl(timeout_sec))

    def spin_once_until_future_complete(self, future, timeout_sec=None):
        future.add_done_callback(lambda _: self.wake())
        self._spinning(lambda: self._spin_once_impl(timeout_sec, future.done))


class MultiThreadedExecutor(Executor):
    """Runs callbacks in a pool of ``num_threads`` threads (4 by default: the TurtleBot3's Raspberry Pi 4)."""

    _concurrent = True

    def __init__(self, num_threads=None, *, context=None):
        super().__init__(context=context)
        if num_threads is None:
            num_threads = 4
        if num_threads == 1:
            import warnings

            warnings.warn(
                "MultiThreadedExecutor is used with a single thread.\nUse the SingleThreadedExecutor instead.",
                stacklevel=2,
            )
        self._futures = []
        self._pool = _Pool(num_threads)

    def _spin_once_impl(self, timeout_sec=None, wait_condition=lambda: False):
        try:
            handler, _entity, _node = self.wait_for_ready_callbacks(timeout_sec, None, wait_condition)
        except (ExternalShutdownException, ShutdownException, TimeoutException, ConditionReachedException):
            pass
        else:
            self._pool.submit(handler)
            self._futures.append(handler)
            for future in self._futures[:]:
                if future.done():
                    self._futures.remove(future)
                    future.result()

    def spin_once(self, timeout_sec=None):
        self._spinning(lambda: self._spin_once_impl(timeout_sec))

    def spin_once_until_future_complete(self, future, timeout_sec=None):
        future.add_done_callback(lambda _: self.wake())
        self._spinning(lambda: self._spin_once_impl(timeout_sec, future.done))

    def shutdown(self, timeout_sec=None):
        done = super().shutdown(timeout_sec)
        self._pool.shutdown()
        return done


class _Pool:
    """A thread pool of mailsim's threads: work runs first in, first out, on the first free thread."""

    _count = [0]

    def __init__(self, size):
        self.size = size
        self.work = deque()
        self.waiters = Waiters()
        self.threads = 0
        self.idle = 0
        self.closed = False
        self.number = _Pool._count[0]
        _Pool._count[0] += 1

    def submit(self, task):
        self.work.append(task)
        if self.idle == 0 and self.threads < self.size:
            name = f"ThreadPoolExecutor-{self.number}_{self.threads}"
            self.threads += 1
            SCHED.spawn(name, self._worker)
        self.waiters.notify("work")

    def shutdown(self):
        self.closed = True
        self.waiters.notify("shutdown")

    def _worker(self):
        while True:
            while not self.work:
                if self.closed:
                    return
                self.idle += 1
                try:
                    SCHED.wait(register=self.waiters.register)
                finally:
                    self.idle -= 1
            task = self.work.popleft()
            try:
                task()
            except Unsupported as exc:
                GRAPH.fail(State.UNSUPPORTED, str(exc), exc)
                return
