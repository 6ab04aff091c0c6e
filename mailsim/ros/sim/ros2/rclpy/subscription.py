"""rclpy.subscription: a node's subscription, whose messages wait in a keep-last queue for an executor."""

from __future__ import annotations

import inspect
from enum import Enum

from _mailsim_ros.graph import GRAPH, Inbox

from ._handle import OwnHandle
from ._wire import from_wire


class Subscription(OwnHandle):
    """Takes ``msg_type`` messages on ``topic``: call :meth:`Node.create_subscription`, not this."""

    class CallbackType(Enum):
        MessageOnly = 0
        WithMessageInfo = 1

    def __init__(self, node, msg_type, type_name, topic, callback, callback_group, qos_profile, raw, where):
        self._node, self.msg_type, self.topic = node, msg_type, topic
        self.callback = callback
        self.callback_group, self.qos_profile, self.raw = callback_group, qos_profile, raw
        self._executor_event = False
        self.event_handlers = []
        self.inbox = Inbox(node._number, topic, type_name, qos_profile._queue_depth, reliable=qos_profile._reliable,
                           late=qos_profile._transient)  # fmt: skip
        self._received = 0
        GRAPH.subscribe(self.inbox, where)

    @property
    def callback(self):
        return self._callback

    @callback.setter
    def callback(self, value):
        self._callback = value
        self._callback_type = Subscription.CallbackType.MessageOnly
        try:
            inspect.signature(value).bind(object())
            return
        except TypeError:
            pass
        try:
            inspect.signature(value).bind(object(), object())
            self._callback_type = Subscription.CallbackType.WithMessageInfo
            return
        except TypeError:
            pass
        raise RuntimeError(
            "Subscription.__init__(): callback should be either be callable with one argument"
            "(to get only the message) or two (to get message and message info)"
        )

    def _take(self):
        """The arguments of the callback for the oldest message waiting (with its info, if the callback takes
        it); None when none waits."""
        items = self.inbox.items
        if not items:
            return None
        self._received += 1
        wire = items.popleft()
        if self.raw:
            import json

            msg = json.dumps(wire).encode()
        else:
            msg = from_wire(wire)
        if self._callback_type is Subscription.CallbackType.MessageOnly:
            return (msg,)
        from .clock import Clock

        stamp = Clock().now().nanoseconds
        info = {"source_timestamp": stamp, "received_timestamp": stamp, "publication_sequence_number": 0,
                "reception_sequence_number": self._received}  # fmt: skip
        return msg, info

    def get_publisher_count(self):
        return 1

    @property
    def topic_name(self):
        return self.topic

    def destroy(self):
        GRAPH.unsubscribe(self.inbox)
