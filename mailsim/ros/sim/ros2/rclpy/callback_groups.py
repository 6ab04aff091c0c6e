"""rclpy.callback_groups: which callbacks may run at the same time (under a multi-threaded executor)."""

from __future__ import annotations


class CallbackGroup:
    """The base class for a callback group."""

    def __init__(self):
        self.entities = set()

    def add_entity(self, entity):
        self.entities.add(id(entity))

    def has_entity(self, entity):
        return id(entity) in self.entities

    def can_execute(self, entity):
        raise NotImplementedError()

    def beginning_execution(self, entity):
        raise NotImplementedError()

    def ending_execution(self, entity):
        raise NotImplementedError()


class ReentrantCallbackGroup(CallbackGroup):
    """Allow callbacks to be executed in parallel without restriction."""

    def can_execute(self, entity):
        return True

    def beginning_execution(self, entity):
        return True

    def ending_execution(self, entity):
        pass


class MutuallyExclusiveCallbackGroup(CallbackGroup):
    """Allow only one callback to be executing at a time."""

    def __init__(self):
        super().__init__()
        self._active_entity = None

    def can_execute(self, entity):
        return self._active_entity is None

    def beginning_execution(self, entity):
        assert id(entity) in self.entities
        if self._active_entity is None:
            self._active_entity = entity
            return True
        return False

    def ending_execution(self, entity):
        assert self._active_entity is entity
        self._active_entity = None
