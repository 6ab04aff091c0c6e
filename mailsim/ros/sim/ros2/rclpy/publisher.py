"""rclpy.publisher: a node's publisher, a handle on the process's graph (make one with ``Node.create_publisher``)."""

from __future__ import annotations

from _mailsim_ros.graph import GRAPH

from ._handle import OwnHandle
from ._wire import to_wire
from .exceptions import InvalidHandle, RCLError


class Publisher(OwnHandle):
    """Publishes ``msg_type`` messages on ``topic``: call :meth:`Node.create_publisher`, not this."""

    def __init__(self, node, msg_type, type_name, topic, qos_profile, where):
        self._node, self.msg_type, self._type_name = node, msg_type, type_name
        self.topic, self.qos_profile = topic, qos_profile
        self._latch, self._reliable = qos_profile._transient, qos_profile._reliable
        self._destroyed = False
        self.event_handlers = []
        GRAPH.advertise(node._number, topic, type_name, self._latch, where, self._reliable)

    def publish(self, msg):
        """Send ``msg`` to the topic's subscriptions; TypeError for a message of another type."""
        if self._destroyed:
            raise InvalidHandle("cannot use Destroyable because destruction was requested")
        if not isinstance(msg, self.msg_type):
            raise TypeError(f"Expected {self.msg_type}, got {type(msg)}")
        if not self._node.context.ok():
            raise RCLError("Failed to publish: publisher's context is invalid")
        GRAPH.publish(self._node._number, self.topic, self._type_name, to_wire(msg), self._latch, self._reliable)

    def get_subscription_count(self):
        return sum(1 for inbox in GRAPH.inboxes.get(self.topic, ()) if inbox.type_name == self._type_name)

    @property
    def topic_name(self):
        return self.topic

    def destroy(self):
        self._destroyed = True

    def assert_liveliness(self):
        pass

    def wait_for_all_acked(self, timeout=None):
        return True
