"""rospy, simulated by mailsim: the calls course nodes use, on simulated time (``use_sim_time``).

Anything of rospy's that is not here (services, actions, ...) stops the node with one line naming it.
"""

from __future__ import annotations

import contextlib
import copy
import signal as _signal
import sys

from _mailsim_ros.graph import GRAPH as _GRAPH
from _mailsim_ros.graph import caller as _caller
from _mailsim_ros.graph import describe, format_exc
from _mailsim_ros.message import wrong_field as _wrong_field
from _mailsim_ros.rostime import Duration as _Duration
from _mailsim_ros.rostime import Time as _Time
from _mailsim_ros.sched import EPS, SCHED
from _mailsim_ros.unsupported import missing as _not_here
from _mailsim_ros.world import CLOCK as _CLOCK

from ._node import LEVELS, NODE

__all__ = [
    "DEBUG",
    "ERROR",
    "FATAL",
    "INFO",
    "WARN",
    "Duration",
    "Publisher",
    "ROSException",
    "ROSInitException",
    "ROSInterruptException",
    "ROSSerializationException",
    "ROSTimeMovedBackwardsException",
    "Rate",
    "Subscriber",
    "Time",
    "Timer",
    "TimerEvent",
    "delete_param",
    "get_caller_id",
    "get_name",
    "get_namespace",
    "get_param",
    "get_param_names",
    "get_rostime",
    "get_time",
    "has_param",
    "init_node",
    "is_initialized",
    "is_shutdown",
    "is_shutdown_requested",
    "logdebug",
    "logerr",
    "logfatal",
    "loginfo",
    "logwarn",
    "myargv",
    "on_shutdown",
    "remap_name",
    "resolve_name",
    "search_param",
    "set_param",
    "signal_shutdown",
    "sleep",
    "spin",
    "wait_for_message",
]  # fmt: skip

DEBUG, INFO, WARN, ERROR, FATAL = 1, 2, 4, 8, 16
_LEVEL_NAMES = {DEBUG: "DEBUG", INFO: "INFO", WARN: "WARN", ERROR: "ERROR", FATAL: "FATAL"}
_log_level = [LEVELS["INFO"]]


class ROSException(Exception):
    """Base of rospy's exceptions."""


class ROSInitException(ROSException):
    pass


class ROSSerializationException(ROSException):
    pass


class ROSInterruptException(ROSException, KeyboardInterrupt):
    """Raised by sleeps and waits when the node is shut down."""


class ROSTimeMovedBackwardsException(ROSInterruptException):
    pass


class Time(_Time):
    """ROS time; :meth:`now` is simulated time."""

    __slots__ = ()

    @staticmethod
    def now():
        return get_rostime()


class Duration(_Duration):
    __slots__ = ()


# --- the node ------------------------------------------------------------------------------------


def init_node(name, argv=None, anonymous=False, log_level=None, disable_rostime=False, disable_rosout=False,
              disable_signals=False, xmlrpc_port=0, tcpros_port=0):  # fmt: skip
    """Name the node; ``name:=value`` and ``_param:=value`` of ``argv`` (default ``sys.argv``) apply."""
    if NODE.initialized:
        raise ROSException("rospy.init_node() has already been called with different arguments: " + str(name))
    if "/" in str(name).strip("/"):
        raise ValueError("namespaces are not allowed in node names")
    base = "/" + str(name).strip("/")
    if anonymous:
        base += f"_{_GRAPH.pid}_1600000000000"  # rospy adds _<pid>_<ms>: here a pid of the node's own seed
    name = base
    NODE.disable_signals = bool(disable_signals)
    if log_level is not None:
        _log_level[0] = LEVELS.get(_LEVEL_NAMES.get(log_level, "INFO"), 20)
    mappings = _mappings(sys.argv[1:] if argv is None else argv)
    for key, value in mappings:
        if key == "__name":
            name = "/" + value.strip("/")
        elif key == "__ns":
            NODE.namespace = "/" + value.strip("/")
        elif key.startswith("_") and not key.startswith("__"):
            NODE.params[name + "/" + key[1:]] = _param_value(value)
    NODE.name = name
    for key, value in mappings:  # remappings, resolved now that the name is known
        if not key.startswith("_"):
            NODE.mappings[key] = value
            NODE.remaps[NODE.resolve(key)] = NODE.resolve(value)
    NODE.named(name)
    if not NODE.disable_signals:
        _chain[_signal.SIGINT] = _signal.signal(_signal.SIGINT, _ros_signal)


_chain = {}
"""The SIGINT handler the node's process had before rospy's, which rospy's calls on"""


def _ros_signal(sig, stackframe):
    """rospy's SIGINT handler: shut down, then the handler before it (Python's own raises KeyboardInterrupt,
    which rospy filters out)."""
    NODE.signal_shutdown("signal-" + str(sig))
    previous = _chain.get(sig)
    if callable(previous):
        with contextlib.suppress(KeyboardInterrupt):
            previous(sig, stackframe)


def _mappings(argv):
    """The ``name:=value`` arguments of ``argv`` as (name, value), by rosgraph's rules: both sides stripped,
    an empty side ignored, more than one ``:=`` refused with the line rospy writes."""
    found = []
    for arg in argv:
        parts = [part.strip() for part in str(arg).split(":=")]
        if len(parts) == 1:
            continue
        if len(parts) > 2:
            sys.stderr.write(f"ERROR: Invalid remapping argument '{arg}'\n")
        elif parts[0] and parts[1]:
            found.append((parts[0], parts[1]))
    return found


def _param_value(text):
    """A ``_param:=value`` argument's value, read as YAML as rospy reads it (``[1, 2]`` a list, ``yes`` True);
    an interpreter without PyYAML reads numbers and true/false alone."""
    try:
        import yaml
    except ImportError:
        pass
    else:
        try:
            return yaml.safe_load(text)
        except yaml.YAMLError:
            raise ROSInitException(f"invalid command-line parameters: {text!r} is not YAML") from None
    lowered = text.lower()
    if lowered in ("true", "false"):
        return lowered == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def get_name():
    return NODE.name or "/unnamed"


get_caller_id = get_name


def get_namespace():
    return NODE.namespace


def resolve_name(name, caller_id=None):
    """``name`` made global (``~x`` private to the node, ``x`` relative to its namespace), remapped."""
    return NODE.resolve(name)


def remap_name(name, caller_id=None, resolved=True):
    """What ``name``, as written, is remapped to by a ``name:=value`` argument (resolved), or ``name`` itself:
    rospy looks the name up as written, so ``remap_name("/chatter")`` is not remapped by ``chatter:=x``."""
    if name in NODE.mappings:
        return NODE.resolve(NODE.mappings[name], remap=False)
    return name


def is_initialized():
    """Whether :func:`init_node` has been called."""
    return NODE.initialized


def myargv(argv=None):
    """``argv`` (default ``sys.argv``) without remapping arguments (``name:=value``)."""
    return [a for a in (sys.argv if argv is None else argv) if ":=" not in str(a)]


def is_shutdown():
    SCHED.poll()
    return NODE.shutdown


is_shutdown_requested = is_shutdown
"""rospy's name for :func:`is_shutdown` in its ``core``"""


def signal_shutdown(reason):
    NODE.signal_shutdown(reason)


def on_shutdown(h):
    """Call ``h()`` when the node shuts down."""
    if NODE.shutdown:
        h()
    else:
        NODE.hooks.append(h)


def spin():
    """Wait until the node is shut down; callbacks run on their own threads meanwhile."""
    while not NODE.shutdown:
        SCHED.wait()


# --- time ---------------------------------------------------------------------------------------


def get_time():
    """ROS time, seconds: the robot's wall clock, or the simulated Gazebo's (``ros.clock``)."""
    SCHED.poll()
    return _CLOCK.ros0 + SCHED.now


def get_rostime():
    SCHED.poll()
    return Time(0, _CLOCK.ros_ns(SCHED.now))


def _seconds(duration):
    if isinstance(duration, _Duration):
        return duration.to_sec()
    if isinstance(duration, _Time):
        raise TypeError("rospy.sleep takes a Duration or seconds, not a Time")
    return float(duration)


def _sleep_until(deadline):
    while SCHED.now < deadline - EPS:
        if NODE.shutdown:
            raise ROSInterruptException("ROS shutdown request")
        SCHED.wait(deadline)
    if NODE.shutdown:
        raise ROSInterruptException("ROS shutdown request")


def sleep(duration):
    """Sleep ``duration`` (seconds or a Duration) of simulated time; raises when the node shuts down."""
    seconds = _seconds(duration)
    if seconds <= 0:
        return
    _sleep_until(SCHED.now + seconds)


class Rate:
    """Sleep so that a loop runs at ``hz`` in simulated time (rospy's own catch-up rule)."""

    def __init__(self, hz, reset=False):
        self.last_time = SCHED.now
        self.sleep_dur = 1.0 / hz
        self._reset = reset

    def remaining(self):
        return Duration.from_sec(self._remaining(SCHED.now))

    def _remaining(self, now):
        if self.last_time > now:
            self.last_time = now
        return self.sleep_dur - (now - self.last_time)

    def sleep(self):
        now = SCHED.now
        remaining = self._remaining(now)
        if remaining > 0:
            _sleep_until(now + remaining)
        elif NODE.shutdown:
            raise ROSInterruptException("ROS shutdown request")
        self.last_time = self.last_time + self.sleep_dur
        if now - self.last_time > self.sleep_dur * 2:
            self.last_time = now


class TimerEvent:
    def __init__(self, last_expected, last_real, current_expected, current_real, last_duration):
        self.last_expected, self.last_real = last_expected, last_real
        self.current_expected, self.current_real = current_expected, current_real
        self.last_duration = last_duration


class Timer:
    """Call ``callback(TimerEvent)`` every ``period`` (a Duration) of simulated time, on its own thread."""

    def __init__(self, period, callback, oneshot=False, reset=False):
        self._period = _seconds(period)
        self._callback, self._oneshot = callback, oneshot
        self._shutdown = False
        SCHED.spawn("timer", self._run)

    def shutdown(self):
        self._shutdown = True

    def _run(self):
        start = SCHED.now
        last_expected = last_real = last_duration = None
        n = 1
        while not self._shutdown and not NODE.shutdown:
            expected = start + n * self._period
            try:
                _sleep_until(expected)
            except ROSInterruptException:
                return
            if self._shutdown:
                return
            now = Time(0, _CLOCK.ros_ns(SCHED.now))
            event = TimerEvent(last_expected, last_real, Time(0, _CLOCK.ros_ns(expected)), now, last_duration)
            try:
                self._callback(event)
            except Exception:
                logerr("bad callback: %s\n%s", describe(self._callback), format_exc())
            last_expected, last_real, last_duration = Time(0, _CLOCK.ros_ns(expected)), now, 0.0
            n += 1
            if self._oneshot:
                return


# --- topics -------------------------------------------------------------------------------------


class Publisher:
    """Publish messages of ``data_class`` on ``name``."""

    def __init__(self, name, data_class, subscriber_listener=None, tcp_nodelay=False, latch=False, headers=None,
                 queue_size=None):  # fmt: skip
        self.name = self.resolved_name = NODE.resolve(name)
        self.data_class, self.latch = data_class, latch
        self.type = getattr(data_class, "_type", "")
        if not self.type:
            raise ROSException(f"Publisher {name!r}: data_class {data_class!r} is not a message class")
        NODE.advertise(self.resolved_name, data_class, latch, _caller())

    def publish(self, *args, **kwds):
        """``publish(msg)``, or the message's fields: ``publish(str(i))`` for a String."""
        if len(args) == 1 and not kwds and isinstance(args[0], self.data_class):
            msg = args[0]
        elif len(args) == 1 and not kwds and hasattr(args[0], "_type"):
            raise ROSSerializationException(f"expected a {self.type} on {self.resolved_name}, got a {args[0]._type}")
        else:
            try:
                msg = self.data_class(*args, **kwds)
            except (TypeError, AttributeError) as exc:
                raise ROSSerializationException(str(exc)) from None
        # rospy serialises a message for the topic's subscribers, and so fails on one genpy cannot serialise:
        # mailsim's (cmd_vel) and the node's own; a topic nothing reads is not serialised at all
        connected = self.resolved_name == "/cmd_vel" or NODE.subs.get(self.resolved_name)
        problem = _wrong_field(msg) if connected else None
        if problem is not None:
            raise ROSSerializationException(f"{self.type} on {self.resolved_name}: {problem}")
        NODE.publish(self.resolved_name, self.data_class, msg, self.latch)

    def get_num_connections(self):
        return 1

    def unregister(self):
        pass


class Subscriber:
    """Call ``callback(msg)`` (or ``callback(msg, callback_args)``) for each message on ``name``."""

    def __init__(self, name, data_class, callback=None, callback_args=None, queue_size=None, buff_size=65536,
                 tcp_nodelay=False):  # fmt: skip
        self.name = self.resolved_name = NODE.resolve(name)
        self.data_class = data_class
        self.type = getattr(data_class, "_type", "")
        if not self.type:
            raise ROSException(f"Subscriber {name!r}: data_class {data_class!r} is not a message class")
        self.callback = callback
        self._sub = NODE.subscribe(
            self.resolved_name, data_class, callback or (lambda msg: None), callback_args, queue_size, _caller()
        )

    def unregister(self):
        NODE.unsubscribe(self._sub)

    def get_num_connections(self):
        return 1


def wait_for_message(topic, topic_type, timeout=None):
    """The next message on ``topic``; ROSException after ``timeout`` simulated seconds."""
    got = []
    task = SCHED.task()
    version = [None]

    def callback(msg):
        if not got:
            got.append(msg)
            if version[0] is not None:
                with SCHED.cv:
                    SCHED.wake_if(task, version[0], "message")

    sub = Subscriber(topic, topic_type, callback)
    deadline = None if timeout is None else SCHED.now + _seconds(timeout)

    def register(t):
        version[0] = t.version

    try:
        while not got:
            if NODE.shutdown:
                raise ROSInterruptException("rospy shutdown")
            if deadline is not None and SCHED.now >= deadline - EPS:
                raise ROSException(f"timeout exceeded while waiting for message on topic {sub.resolved_name}")
            SCHED.wait(deadline, register=register)
    finally:
        sub.unregister()
    return got[0]


# --- parameters ---------------------------------------------------------------------------------

_missing = object()


def get_param(param_name, default=_missing):
    """The parameter's value: a copy of it, as rospy's comes from the parameter server each time."""
    key = NODE.resolve(param_name)
    if key in NODE.params:
        value = NODE.params[key]
        return value if type(value) in (int, float, str, bool) else copy.deepcopy(value)
    if default is _missing:
        raise KeyError(param_name)
    return default


def set_param(param_name, param_value):
    NODE.params[NODE.resolve(param_name)] = param_value


def has_param(param_name):
    return NODE.resolve(param_name) in NODE.params


def delete_param(param_name):
    key = NODE.resolve(param_name)
    if key not in NODE.params:
        raise KeyError(param_name)
    del NODE.params[key]


def search_param(param_name):
    key = NODE.resolve(param_name)
    return key if key in NODE.params else None


def get_param_names():
    return sorted(NODE.params)


# --- logging ------------------------------------------------------------------------------------


def _log(level, msg, args, kwargs):
    if LEVELS[level] < _log_level[0]:
        return
    text = str(msg)
    if args:
        text = text % args
    NODE.log(level, text)


def _site():
    frame = sys._getframe(3)
    return frame.f_code.co_filename, frame.f_lineno


def _make(level):
    def log(msg, *args, **kwargs):
        _log(level, msg, args, kwargs)

    def once(msg, *args, **kwargs):
        site = _site()
        if (level, site) not in NODE.once:
            NODE.once.add((level, site))
            _log(level, msg, args, kwargs)

    def throttle(period, msg, *args, **kwargs):
        site = _site()
        last = NODE.throttle.get((level, site))
        if last is None or SCHED.now - last >= _seconds(period) - EPS:
            NODE.throttle[(level, site)] = SCHED.now
            _log(level, msg, args, kwargs)

    return log, once, throttle


logdebug, logdebug_once, logdebug_throttle = _make("DEBUG")
loginfo, loginfo_once, loginfo_throttle = _make("INFO")
logwarn, logwarn_once, logwarn_throttle = _make("WARN")
logerr, logerr_once, logerr_throttle = _make("ERROR")
logfatal, logfatal_once, logfatal_throttle = _make("FATAL")
logout = loginfo
logerror = logerr

_INSTEAD = {
    "Service": "services are not simulated; use topics",
    "ServiceProxy": "services are not simulated; use topics",
    "wait_for_service": "services are not simulated; use topics",
    "ServiceException": "services are not simulated; use topics",
}


_MODULES = ("client", "core", "exceptions", "names", "rostime", "timer", "topics")
"""rospy's own modules, where it keeps the names it exports (``from rospy.timer import Rate``,
``rospy.core.is_shutdown()``): here each is this module itself, whose names they all are."""

for _name in _MODULES:
    sys.modules[f"{__name__}.{_name}"] = sys.modules[__name__]


def __getattr__(name):
    if name.startswith("__"):
        raise AttributeError(name)
    if name not in _MODULES:
        _not_here("rospy", name, globals(), _INSTEAD.get(name))  # raises
    return sys.modules[__name__]
