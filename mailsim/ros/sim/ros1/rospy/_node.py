"""rospy's one node per process: its names, parameters, subscriber threads, log and shutdown.

The transport is the runtime's (:data:`_mailsim_ros.graph.GRAPH`); this module is rospy's API state over
it, as rospy keeps it in its ``core``, ``names`` and ``client`` modules: the node's name and namespace and
the ``name:=value`` remappings, the private parameters, the log's once/throttle sites, the shutdown flag and
hooks. Each subscriber gets a thread of its own that takes its messages one at a time, as rospy's do.
"""

from __future__ import annotations

import sys

from _mailsim_ros import faults
from _mailsim_ros.graph import GRAPH, Inbox, describe, format_exc
from _mailsim_ros.message import from_wire
from _mailsim_ros.protocol import State
from _mailsim_ros.sched import SCHED
from _mailsim_ros.unsupported import Unsupported
from _mailsim_ros.world import CLOCK

NODE_NUMBER = 0
"""rospy has one node per process: the graph's node 0."""

LEVELS = {"DEBUG": 10, "INFO": 20, "WARN": 30, "ERROR": 40, "FATAL": 50}


class Subscription:
    """One ``rospy.Subscriber``: an inbox and the thread its callbacks run on, one message at a time."""

    def __init__(self, node, topic, data_class, callback, callback_args, queue_size):
        self.node, self.data_class = node, data_class
        self.callback, self.callback_args = callback, callback_args
        size = None if queue_size is None or queue_size <= 0 else int(queue_size)
        self.inbox = Inbox(NODE_NUMBER, topic, data_class._type, size)
        self.task = SCHED.spawn(f"callback {topic}", self._run)

    @property
    def topic(self):
        return self.inbox.topic

    def _run(self):
        node, inbox = self.node, self.inbox
        while inbox.alive and not node.shutdown:
            if not inbox.items:
                SCHED.wait(register=inbox.register)
                continue
            msg = from_wire(inbox.items.popleft())
            try:
                if self.callback_args is None:
                    self.callback(msg)
                else:
                    self.callback(msg, self.callback_args)
            except Unsupported as exc:
                GRAPH.fail(State.UNSUPPORTED, str(exc), exc)
                return
            except Exception as exc:
                if faults.fail_if_missing(exc):
                    return
                if not node.shutdown:  # during shutdown rospy only writes it to its log file
                    node.log("ERROR", f"bad callback: {describe(self.callback)}\n{format_exc()}")
                    faults.raised(NODE_NUMBER, self.callback, exc)


class RosNode:
    """This process's node, as rospy knows it."""

    def __init__(self):
        self.name = None
        self.namespace = "/"
        self.initialized = False
        self.disable_signals = True
        self.shutdown = False
        self.shutdown_reason = None
        self.hooks = []
        self.remaps = {}
        self.mappings = {}
        """the ``name:=value`` arguments as written (rospy's ``remap_name`` looks names up in them)"""
        self.params = {"/targets": list(GRAPH.targets)}
        """the parameter server, as this node sees it: mailsim's ``/targets``, the node's own ``_param:=value``"""
        self.subs = {}
        self.once = set()
        self.throttle = {}
        self.init_args = None
        """what ``init_node`` was called with, once it was"""
        self.pending = []
        """topics made before ``init_node``: rospy registers them with the master once the node is, so no message
        reaches them before"""
        self._argv_remaps = None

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
        if not remap:
            return full
        remaps = self.remaps if self.initialized else self.argv_remaps()
        return remaps.get(full, full)

    def argv_remaps(self):
        """The command line's remappings before ``init_node``, as rospy reads them when it is imported (resolved
        in the node's namespace; a name is not yet known)."""
        if self._argv_remaps is None:
            self._argv_remaps = {}
            for arg in sys.argv[1:]:
                parts = [part.strip() for part in str(arg).split(":=")]
                if len(parts) == 2 and parts[0] and parts[1] and not parts[0].startswith("_"):
                    self._argv_remaps[self.resolve(parts[0], remap=False)] = self.resolve(parts[1], remap=False)
        return self._argv_remaps

    def named(self, name):
        self.name = name
        self.initialized = True
        GRAPH.name_node(NODE_NUMBER, name)
        pending, self.pending = self.pending, []
        for register in pending:
            register()

    # --- topics -----------------------------------------------------------------------------------

    def _when_initialized(self, register):
        if self.initialized:
            register()
        else:
            self.pending.append(register)

    def advertise(self, topic, data_class, latch, where):
        self._when_initialized(lambda: GRAPH.advertise(NODE_NUMBER, topic, data_class._type, latch, where))

    def publish(self, topic, data_class, wire, latch):
        """``wire``: the message's :func:`to_wire` form."""
        GRAPH.publish(NODE_NUMBER, topic, data_class._type, wire, latch)

    def subscribe(self, topic, data_class, callback, callback_args, queue_size, where):
        sub = Subscription(self, topic, data_class, callback, callback_args, queue_size)
        self.subs.setdefault(topic, []).append(sub)
        self._when_initialized(lambda: sub.inbox.alive and GRAPH.subscribe(sub.inbox, where))
        return sub

    def unsubscribe(self, sub):
        subs = self.subs.get(sub.topic, [])
        if sub in subs:
            subs.remove(sub)
        GRAPH.unsubscribe(sub.inbox)

    # --- log --------------------------------------------------------------------------------------

    def log(self, level, text):
        now = SCHED.now
        GRAPH.log(NODE_NUMBER, level, f"[{level}] [{CLOCK.wall0 + now:.6f}, {CLOCK.ros0 + now:.6f}]: {text}")

    # --- ending -----------------------------------------------------------------------------------

    def signal_shutdown(self, reason):
        """Shut the node down: ``is_shutdown()`` turns True, waits on ROS time end, hooks run."""
        if self.shutdown:
            return
        self.shutdown, self.shutdown_reason = True, reason
        GRAPH.shut_down = True
        hooks, self.hooks = self.hooks, []
        if hooks:

            def run_hooks():
                for hook in hooks:
                    try:
                        hook() if not getattr(hook, "_with_reason", False) else hook(reason)
                    except Unsupported as exc:
                        GRAPH.fail(State.UNSUPPORTED, str(exc), exc)
                    except Exception:
                        self.log("ERROR", f"signal_shutdown hook error:\n{format_exc()}")

            SCHED.spawn("shutdown hooks", run_hooks)
        SCHED.wake_all("shutdown")


NODE = RosNode()
GRAPH.at_end.append(lambda: NODE.signal_shutdown("node exited"))


def _replaced(node):
    """Another node registered this one's name: the master tells this one to shut down, and rospy prints why."""
    why = f"[{NODE.name}] Reason: new node registered with same name"
    print(f"shutdown request: {why}")
    NODE.signal_shutdown(f"external shutdown request from [/master]: [{why}]")


GRAPH.on_replaced = _replaced
