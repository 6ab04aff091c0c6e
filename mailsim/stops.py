"""Stops (Ctrl-C, SIGTERM) raised as exceptions, and the few steps a stop must not fall between.

A command stops by the exception its signal handler raises in the main thread, so that every ``finally`` runs
(:func:`~mailsim.cli.common.sigterm_as_interrupt`). The exception lands wherever the main thread is, and a few
steps must not be cut in two: between making a temporary file and the ``try`` that removes it, nothing knows the
file's name yet. Such a step runs :func:`held`: a stop that comes meanwhile is raised as it ends.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["held", "stop"]

_held = [0]
"""How many :func:`held` steps the main thread is in."""
_pending: list[BaseException] = []
"""The stop that came during one."""


def stop(exc: BaseException) -> None:
    """Raise ``exc`` (from a signal handler), or keep it for the end of the :func:`held` step under way."""
    if _held[0]:
        _pending[:] = [exc]
        return
    raise exc


@contextmanager
def held() -> Iterator[None]:
    """Run a step that a stop must not cut in two; a stop that came meanwhile is raised at its end."""
    _held[0] += 1
    try:
        yield
    finally:
        _held[0] -= 1
        if not _held[0] and _pending:
            exc = _pending.pop()
            raise exc
