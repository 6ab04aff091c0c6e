"""rclpy.context: the lifecycle of init and shutdown.

A context is initialised once, and is ``ok()`` until it is shut down: by :meth:`Context.shutdown` (which runs
its ``on_shutdown`` callbacks) or by rclpy's signal handler, which shuts rcl down under it, as the real one
does, without the callbacks (a later ``shutdown()`` then raises ``RCLError``).
"""

from __future__ import annotations

from _mailsim_ros.sched import Waiters

from .exceptions import RCLError


class Context:
    """Encapsulates the lifecycle of init and shutdown."""

    def __init__(self):
        self._callbacks = []
        self._initialized = False
        self._ok = False
        self._args = None
        self._domain_id = 0
        self._waiters = Waiters()
        """threads that wait for this context's shutdown (sleeps, executors)"""

    @property
    def handle(self):
        return self if self._initialized else None

    def __enter__(self):
        self.init()
        return self

    def __exit__(self, *exc):
        self.try_shutdown()

    def init(self, args=None, *, initialize_logging=True, domain_id=None):
        import sys

        from . import _args

        if domain_id is not None and domain_id < 0:
            raise RuntimeError(f"Domain id ({domain_id}) should not be lower than zero.")
        if self._initialized:
            raise RuntimeError("Context.init() must only be called once")
        self._args = _args.parse(sys.argv if args is None else list(args))
        self._domain_id = 0 if domain_id is None else domain_id
        self._initialized = self._ok = True
        _CONTEXTS.append(self)

    def ok(self):
        """Whether the context has been initialised and not shut down."""
        return self._ok

    def _rcl_shutdown(self):
        """rcl's shutdown under the context: no longer ok, its waiters woken."""
        if self in _CONTEXTS:
            _CONTEXTS.remove(self)
        self._ok = False
        self._waiters.notify("shutdown")

    def _call_on_shutdown_callbacks(self):
        callbacks, self._callbacks = self._callbacks, []
        for callback in callbacks:
            callback()

    def shutdown(self):
        """Shut the context down; its ``on_shutdown`` callbacks run."""
        if not self._initialized:
            raise RuntimeError("Context must be initialized before it can be shutdown")
        if not self._ok:
            raise RCLError("failed to shutdown: rcl_shutdown already called on the given context")
        self._rcl_shutdown()
        self._call_on_shutdown_callbacks()

    def try_shutdown(self):
        """Shut the context down, if it is not already."""
        if self._initialized and self._ok:
            self._rcl_shutdown()
            self._call_on_shutdown_callbacks()

    def on_shutdown(self, callback):
        if not callable(callback):
            raise TypeError("callback should be a callable, got {}", type(callback))
        if self._initialized and not self._ok:
            callback()
        else:
            self._callbacks.append(callback)

    def _remove_callback(self, callback):
        if callback in self._callbacks:
            self._callbacks.remove(callback)

    def get_domain_id(self):
        if not self._initialized:
            raise RuntimeError("Context must be initialized before it can have a domain id")
        return self._domain_id

    def destroy(self):
        pass


_CONTEXTS = []
"""Every initialised context not yet shut down: what rclpy's signal handler shuts down."""


def shutdown_contexts():
    """Shut every context down under rclpy, as its signal handler does (no ``on_shutdown`` callbacks)."""
    for context in list(_CONTEXTS):
        context._rcl_shutdown()
