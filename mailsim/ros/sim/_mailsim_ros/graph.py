"""The process's part of the ROS graph: its nodes, their topics, and what mailsim is told.

A client library (the simulated ``rospy`` or ``rclpy``) is a façade over this module. Its publishers and
subscriptions hold handles from here, and its node classes hold their own API state: names and their
remappings, parameters, log throttling, shutdown. What the graph holds is the transport:

- :class:`Inbox`: one subscription's queue of messages, keep-last (a full one drops its oldest), and the
  threads waiting for it. A client library decides who takes from it and when: rospy a thread of the
  subscriber's own, rclpy whichever executor spins the node.
- :class:`Graph`: the topics of the process's nodes. A message published here reaches this process's
  inboxes of the same type at once, and mailsim (which routes it to other processes) with the next reply;
  a latched one also reaches later subscribers. What mailsim must see (a node's name, its topics, what it
  publishes and logs, what the process prints) is appended to the outbox as records
  (:mod:`~_mailsim_ros.protocol`) stamped with simulated time.
- How the process fails or exits, which its next reply says.

:data:`GRAPH` is the process's one graph. Plain Python (3.8 and later).
"""

from __future__ import annotations

import sys
from collections import deque

from .protocol import Advertise, Failure, Init, Log, Note, Print, Publish, State, Subscribe, Unsubscribe, record
from .sched import SCHED, Waiters


class Inbox:
    """A subscription's queue: wire messages of ``type_name`` on ``topic``, at most ``depth`` (None: all).

    ``reliable``: it takes messages only from reliable publishers (an rclpy reliable subscription).
    ``late``: it takes the last message of a latched (transient-local) publisher that came before it: every
    rospy subscriber does, an rclpy subscription only if it is transient-local itself.
    """

    def __init__(self, node, topic, type_name, depth, reliable=False, late=True):
        self.node, self.topic, self.type_name, self.reliable = node, topic, type_name, reliable
        self.late = late
        self.items = deque(maxlen=depth)
        self.waiters = Waiters()
        """the threads waiting for a message here"""
        self.register = self.waiters.register
        self.alive = True

    def push(self, wire):
        self.items.append(wire)  # a full deque drops its oldest, as rospy's and rclpy's queues do
        if self.waiters.items:
            self.waiters.notify("message")


class Graph:
    """The topics of this process's nodes, and its outbox to mailsim."""

    def __init__(self):
        self.out = []
        """records for mailsim's next reply, in time order"""
        self.names = []
        """each node's fully qualified name, by its number"""
        self.inboxes = {}
        self.publishers = {}
        """topic -> (node, type name, reliable) of each of the process's publishers"""
        self.latched = {}
        """topic -> the last latched message (type name, wire)"""
        self.state = State.RUNNING
        self.failure = None
        self.exited = None
        """the node's exit status once its main ended"""
        self.pid = 1
        """what the process's id reads as (an anonymous name's suffix): one per node, from its seed"""
        self.targets = []
        """the offices the episode delivers to, which each client library gives its nodes as a parameter (rospy's
        global ``/targets``)"""
        self.shut_down = False
        """the client library has shut down (a ``KeyboardInterrupt`` out of the node's main is then no failure)"""
        self.listeners = []
        """what the client library calls with mailsim's notices (``kind, node, topic, ...``): a publisher whose
        type or QoS no subscription can take, which rclpy's default event callbacks log"""
        self.on_replaced = None
        """what the client library does when another process's node takes the name of its node (a number)"""
        self.at_end = []
        """what the client library does when the node's main ends, unless it failed (rospy shuts down)"""

    def emit(self, item):
        self.out.append(record(item))

    # --- nodes -----------------------------------------------------------------------------------

    def add_node(self, name):
        """A new node of the process named ``name``; its number."""
        self.names.append(name)
        self.emit(Init(SCHED.now, len(self.names) - 1, name))
        return len(self.names) - 1

    def name_node(self, node, name):
        """Node ``node`` (made before it had a name, as rospy's one node is) is named ``name``."""
        while len(self.names) <= node:
            self.names.append(None)
        self.names[node] = name
        self.emit(Init(SCHED.now, node, name))

    # --- topics ----------------------------------------------------------------------------------

    def advertise(self, node, topic, type_name, latch, where, reliable=True):
        self.publishers.setdefault(topic, []).append((node, type_name, reliable))
        self.emit(Advertise(SCHED.now, node, topic, type_name, bool(latch), where, reliable))
        if not reliable:
            for inbox in self.inboxes.get(topic, ()):
                if inbox.type_name == type_name and inbox.reliable:
                    self._incompatible(node, inbox.node, topic)

    def subscribe(self, inbox, where):
        self.inboxes.setdefault(inbox.topic, []).append(inbox)
        self.emit(Subscribe(SCHED.now, inbox.node, inbox.topic, inbox.type_name, where, inbox.reliable))
        if inbox.reliable:
            for node, type_name, reliable in self.publishers.get(inbox.topic, ()):
                if type_name == inbox.type_name and not reliable:
                    self._incompatible(node, inbox.node, inbox.topic)
        latched = self.latched.get(inbox.topic)
        if latched is not None and latched[0] == inbox.type_name and inbox.late:
            inbox.push(latched[1])

    def _incompatible(self, publisher, subscriber, topic):
        """A best-effort publisher of node ``publisher`` and a reliable subscription of node ``subscriber``:
        no message passes, and each side's client library is told, as middleware events tell them."""
        for listener in self.listeners:
            listener("incompatible_qos", publisher, topic, "RELIABILITY")
            listener("incompatible_qos_sub", subscriber, topic, "RELIABILITY")

    def unsubscribe(self, inbox):
        inbox.alive = False
        inboxes = self.inboxes.get(inbox.topic, [])
        if inbox in inboxes:
            inboxes.remove(inbox)
            self.emit(Unsubscribe(SCHED.now, inbox.node, inbox.topic, inbox.type_name))
        inbox.waiters.notify("unregistered")

    def publish(self, node, topic, type_name, wire, latch=False, reliable=True, where=None):
        """``wire`` goes to mailsim, and to the process's own inboxes of ``type_name`` on ``topic``. A velocity that
        is not a finite number goes with the ``file:line`` of the publish call, which mailsim names."""
        if where is None and topic == CMD_VEL and not _finite(wire):
            where = caller(1)
        self.emit(Publish(SCHED.now, node, topic, type_name, wire, where))
        if latch:
            self.latched[topic] = (type_name, wire)
        for inbox in list(self.inboxes.get(topic, ())):
            if inbox.type_name == type_name and (reliable or not inbox.reliable):
                inbox.push(wire)

    def deliver(self, topic, type_name, wire):
        """A message from mailsim (the camera, another process's node) for the inboxes of ``topic``."""
        for inbox in list(self.inboxes.get(topic, ())):
            if inbox.type_name == type_name:
                inbox.push(wire)

    # --- output ----------------------------------------------------------------------------------

    def log(self, node, level, line):
        self.emit(Log(SCHED.now, node, level, line))

    def print_text(self, stream, text):
        self.emit(Print(SCHED.now, stream, text))

    def note(self, text):
        """mailsim should say ``text`` of the node (what it waits for, say)."""
        self.emit(Note(SCHED.now, text))

    # --- ending ----------------------------------------------------------------------------------

    def fail(self, state, text, exc=None):
        """The process cannot go on: ``state`` is :attr:`State.UNSUPPORTED` or :attr:`State.CRASHED`."""
        if self.failure is None:
            self.state = state
            self.failure = Failure(text, node_frame(exc) if exc is not None else None)

    def finish(self, code):
        """The node's main ended with exit status ``code``: the client library's end, then the state."""
        if self.failure is None:
            for hook in self.at_end:
                hook()
            self.state, self.exited = State.EXITED, code

    @property
    def over(self):
        """The node's main ended, by itself or by failing: the clock moves no further on its own."""
        return self.state is not State.RUNNING


def _finite(wire):
    """Whether the velocity a Twist or TwistStamped on the wire drives the robot with (``linear.x``,
    ``angular.z``) is finite (no NaN, no infinity); True for another message, which mailsim refuses elsewhere."""
    twist = wire.get("twist", wire)
    try:
        v, w = twist["linear"]["x"], twist["angular"]["z"]
        return v - v == 0 and w - w == 0
    except (KeyError, TypeError):
        return True


CMD_VEL = "/cmd_vel"
"""The topic mailsim drives the robot from."""

GRAPH = Graph()

NODE_FILES = set()
"""The node's own source files, to say where in them something happened."""


def caller(depth=2):
    """``file:line`` of the innermost frame of the node's own files on this thread's stack (where it made a
    publisher or a subscription, say), or None: a few frames' walk, once per construction."""
    frame = sys._getframe(depth)
    while frame is not None:
        if frame.f_code.co_filename in NODE_FILES:
            return f"{frame.f_code.co_filename}:{frame.f_lineno}"
        frame = frame.f_back
    return None


def node_frame(exc):
    """``file:line`` of the innermost frame of the node's own files in ``exc``'s traceback, or None."""
    tb = exc.__traceback__
    found = None
    while tb is not None:
        if tb.tb_frame.f_code.co_filename in NODE_FILES:
            found = f"{tb.tb_frame.f_code.co_filename}:{tb.tb_lineno}"
        tb = tb.tb_next
    return found


def format_exc():
    """``traceback.format_exc()``; ``traceback`` (and what it imports) is loaded only once a node's code has
    failed, which most runs never do."""
    import traceback

    return traceback.format_exc()


def describe(callback):
    """A callback as the client libraries' logs name it, without the memory address (which would differ
    run to run)."""
    name = getattr(callback, "__qualname__", None) or type(callback).__qualname__
    kind = "bound method" if hasattr(callback, "__self__") else "function"
    return f"<{kind} {name}>"
