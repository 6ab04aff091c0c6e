"""rclpy.task: futures, and the tasks an executor runs callbacks in (a coroutine callback resumes later)."""

from __future__ import annotations

import inspect
import sys
import warnings


class Future:
    """Represents the outcome of a task in the future."""

    def __init__(self, *, executor=None):
        self._done = False
        self._cancelled = False
        self._result = None
        self._exception = None
        self._exception_fetched = False
        self._callbacks = []
        self._executor = executor

    def __del__(self):
        if self._exception is not None and not self._exception_fetched:
            print("The following exception was never retrieved: " + str(self._exception), file=sys.stderr)

    def __await__(self):
        while not self._done:
            yield
        return self.result()

    def cancel(self):
        if not self._done:
            self._cancelled = True
        self._schedule_or_invoke_done_callbacks()

    def cancelled(self):
        return self._cancelled

    def done(self):
        return self._done

    def result(self):
        if self._exception:
            raise self.exception()
        return self._result

    def exception(self):
        self._exception_fetched = True
        return self._exception

    def set_result(self, result):
        self._result, self._done, self._cancelled = result, True, False
        self._schedule_or_invoke_done_callbacks()

    def set_exception(self, exception):
        self._exception, self._exception_fetched = exception, False
        self._done, self._cancelled = True, False
        self._schedule_or_invoke_done_callbacks()

    def _schedule_or_invoke_done_callbacks(self):
        callbacks, self._callbacks = self._callbacks, []
        executor = self._executor
        for callback in callbacks:
            if executor is not None:
                executor.create_task(callback, self)
            else:
                try:
                    callback(self)
                except Exception as e:
                    warnings.warn(f"Unhandled exception in done callback: {e}", stacklevel=1)

    def _set_executor(self, executor):
        self._executor = executor

    def add_done_callback(self, callback):
        if self._done:
            if self._executor is not None:
                self._executor.create_task(callback, self)
            else:
                callback(self)
        else:
            self._callbacks.append(callback)


class Task(Future):
    """Execute a function or coroutine to completion (a coroutine resumes each time it is run again)."""

    def __init__(self, handler, args=None, kwargs=None, executor=None):
        super().__init__(executor=executor)
        self._handler = handler
        self._args = [] if args is None else args
        self._kwargs = {} if kwargs is None else kwargs
        if inspect.iscoroutinefunction(handler):
            self._handler = handler(*self._args, **self._kwargs)
            self._args = self._kwargs = None
        self._executing = False

    def __call__(self):
        if self._done or self._executing:
            return
        self._executing = True
        try:
            if inspect.iscoroutine(self._handler):
                try:
                    self._handler.send(None)
                except StopIteration as e:
                    self._handler.close()
                    self.set_result(e.value)
                    self._complete_task()
                except Exception as e:
                    self.set_exception(e)
                    self._complete_task()
            else:
                try:
                    self.set_result(self._handler(*self._args, **self._kwargs))
                except Exception as e:
                    self.set_exception(e)
                self._complete_task()
        finally:
            self._executing = False

    def _complete_task(self):
        self._handler = self._args = self._kwargs = None

    def executing(self):
        return self._executing
