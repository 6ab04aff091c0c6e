"""The one ROS node of this process: its name, topics, queues, parameters, log and shutdown.

What the node does that the simulator must see (publishing, subscribing, logging, printing) is
appended to :data:`NODE`'s outbox as records stamped with simulated time; the runtime sends them to
mailsim with its next reply. Messages for the node's subscribers arrive from mailsim, and from the
node's own publishers directly.
"""

from __future__ import annotations

import sys
from collections import deque

from .message import from_wire, to_wire
from .sched import SCHED
from .unsupported import Unsupported

EPOCH = 1_600_000_000.0
"""What the node's wall clock (``time.time``) reads at simulated time 0, seconds since 1970: the
wall clock follows simulated time, as Gazebo's clock does at a real-time factor of 1."""

LEVELS = {"DEBUG": 10, "INFO": 20, "WARN": 30, "ERROR": 40, "FATAL": 50}


def format_exc():
    """``traceback.format_exc()``; ``traceback`` (and what it imports) is loaded only once a node's code has
    failed, which most runs never do."""
    import traceback

    return traceback.format_exc()


def describe(callback):
    """A callback as rospy's log names it, without the memory address (which would differ run to run)."""
    name = getattr(callback, "__qualname__", None) or type(callback).__qualname__
    kind = "bound method" if hasattr(callback, "__self__") else "function"
    return f"<{kind} {name}>"


class Subscription:
    """One ``rospy.Subscriber``: a queue and the thread its callbacks run on, one message at a time."""

    def __init__(self, node, topic, data_class, callback, callback_args, queue_size):
        self.node, self.topic, self.data_class = node, topic, data_class
        self.callback, self.callback_args = callback, callback_args
        size = None if queue_size is None or queue_size <= 0 else int(queue_size)
        self.queue = deque(maxlen=size)
        self.alive = True
        self.waiting = None
        self.task = SCHED.spawn(f"callback {topic}", self._run)

    def push(self, msg):
        self.queue.append(msg)  # a full queue drops its oldest message, as rospy's does
        if self.waiting is not None:
            task, version = self.waiting
            self.waiting = None
            with SCHED.cv:
                SCHED.wake_if(task, version, "message")

    def _register(self, task):
        self.waiting = (task, task.version)

    def _run(self):
        node = self.node
        while self.alive and not node.shutdown:
            if not self.queue:
                SCHED.wait(register=self._register)
                continue
            msg = self.queue.popleft()
            try:
                if self.callback_args is None:
                    self.callback(msg)
                else:
                    self.callback(msg, self.callback_args)
            except Unsupported as exc:
                node.fail("unsupported", str(exc), exc)
                return
            except Exception:
                if not node.shutdown:  # during shutdown rospy only writes it to its log file
                    node.log("ERROR", f"bad callback: {describe(self.callback)}\n{format_exc()}")


class Node:
    """This process's node."""

    def __init__(self):
        self.name = None
        self.namespace = "/"
        self.initialized = False
        self.pid = 1
        """what an anonymous name's suffix takes for the node's process id: one per node, from its seed"""
        self.disable_signals = True
        self.shutdown = False
        self.shutdown_reason = None
        self.hooks = []
        self.remaps = {}
        self.mappings = {}
        """the ``name:=value`` arguments as written (rospy's ``remap_name`` looks names up in them)"""
        self.params = {}
        self.subs = {}
        self.latched = {}
        self.out = []
        self.once = set()
        self.throttle = {}
        self.failure = None
        self.exited = None

    # --- names ------------------------------------------------------------------------------------

    def resolve(self, name, remap=True):
        """A graph name made global: ``~x`` is private to the node, ``x`` relative to ``/``; remapped
        (unless not ``remap``)."""
        name = str(name)
        if name.startswith("~"):
            full = f"{self.name or '/unnamed'}/{name[1:]}"
        elif name.startswith("/"):
            full = name
        else:
            full = self.namespace.rstrip("/") + "/" + name
        return self.remaps.get(full, full) if remap else full

    # --- topics -----------------------------------------------------------------------------------

    def record(self, *fields):
        self.out.append([fields[0], SCHED.now, *fields[1:]])

    def advertise(self, topic, data_class, latch):
        self.record("adv", topic, data_class._type, bool(latch), _caller())

    def publish(self, topic, data_class, msg, latch):
        wire = to_wire(msg)
        self.record("pub", topic, data_class._type, wire)
        if latch:
            self.latched[topic] = wire
        for sub in list(self.subs.get(topic, ())):
            if sub.data_class._type == data_class._type:
                sub.push(from_wire(wire))

    def subscribe(self, topic, data_class, callback, callback_args, queue_size):
        sub = Subscription(self, topic, data_class, callback, callback_args, queue_size)
        self.subs.setdefault(topic, []).append(sub)
        self.record("sub", topic, data_class._type, _caller())
        if topic in self.latched:
            sub.push(from_wire(self.latched[topic]))
        return sub

    def unsubscribe(self, sub):
        sub.alive = False
        subs = self.subs.get(sub.topic, [])
        if sub in subs:
            subs.remove(sub)
            self.record("unsub", sub.topic, sub.data_class._type)
        if sub.waiting is not None:
            task, version = sub.waiting
            sub.waiting = None
            with SCHED.cv:
                SCHED.wake_if(task, version, "unregistered")

    def deliver(self, topic, type_name, wire):
        """A message from mailsim (the camera, or another node) for the subscribers of ``topic``."""
        for sub in list(self.subs.get(topic, ())):
            if sub.data_class._type == type_name:
                sub.push(from_wire(wire))

    # --- log and output ---------------------------------------------------------------------------

    def log(self, level, text):
        now = SCHED.now
        line = f"[{level}] [{EPOCH + now:.6f}, {now:.6f}]: {text}"
        self.record("log", level, line)

    def print_text(self, stream, text):
        self.record("print", stream, text)

    # --- ending -----------------------------------------------------------------------------------

    def signal_shutdown(self, reason):
        """Shut the node down: ``is_shutdown()`` turns True, waits on ROS time end, hooks run."""
        if self.shutdown:
            return
        self.shutdown, self.shutdown_reason = True, reason
        hooks, self.hooks = self.hooks, []
        if hooks:

            def run_hooks():
                for hook in hooks:
                    try:
                        hook() if not getattr(hook, "_with_reason", False) else hook(reason)
                    except Unsupported as exc:
                        self.fail("unsupported", str(exc), exc)
                    except Exception:
                        self.log("ERROR", f"signal_shutdown hook error:\n{format_exc()}")

            SCHED.spawn("shutdown hooks", run_hooks)
        SCHED.wake_all("shutdown")

    def fail(self, kind, text, exc=None):
        """The node cannot go on: ``kind`` is ``unsupported`` or ``crashed``."""
        if self.failure is None:
            where = _node_frame(exc) if exc is not None else None
            self.failure = {"kind": kind, "text": text, "where": where}


NODE_FILES = set()
"""The node's own source files, to say where in them something happened."""


def _caller():
    """``file:line`` of the innermost frame of the node's own file on this thread's stack (where it
    constructed a Publisher or Subscriber), or None: a few frames' walk, once per construction."""
    frame = sys._getframe(2)
    while frame is not None:
        if frame.f_code.co_filename in NODE_FILES:
            return f"{frame.f_code.co_filename}:{frame.f_lineno}"
        frame = frame.f_back
    return None


def _node_frame(exc):
    tb = exc.__traceback__
    found = None
    while tb is not None:
        if tb.tb_frame.f_code.co_filename in NODE_FILES:
            found = f"{tb.tb_frame.f_code.co_filename}:{tb.tb_lineno}"
        tb = tb.tb_next
    return found


NODE = Node()
