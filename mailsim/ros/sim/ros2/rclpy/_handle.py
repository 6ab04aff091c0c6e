"""What rclpy's entities share: each holds rcl's handle of it, which is a context manager (``with entity.handle:``).
Here an entity is its own handle, and entering it checks nothing unless the entity says so."""

from __future__ import annotations


class OwnHandle:
    """``handle`` and the context manager of an entity that is its own handle."""

    __slots__ = ()

    @property
    def handle(self):
        return self

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return None
