"""rospy, simulated by mailsim: the calls course nodes use, on simulated time (``use_sim_time``).

Anything of rospy's that is not here (services, actions, ...) stops the node with one line naming it.
"""

from __future__ import annotations

import contextlib
import copy
import signal as _signal
import sys

from _mailsim_ros import faults as _faults
from _mailsim_ros.graph import GRAPH as _GRAPH
from _mailsim_ros.graph import caller as _caller
from _mailsim_ros.graph import format_exc
from _mailsim_ros.message import Message as _Message
from _mailsim_ros.message import checked_wire as _checked_wire
from _mailsim_ros.message import to_wire as _to_wire
from _mailsim_ros.message import wrong_field as _wrong_field
from _mailsim_ros.plain import plain_value as _plain_value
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
    """Name the node; ``name:=value`` and ``_param:=value`` of ``argv`` (default ``sys.argv``) apply. A second
    call with the same arguments does nothing, as rospy's does."""
    given = (name, sys.argv if argv is None else argv, anonymous, log_level, disable_rostime, disable_signals)
    if not name:
        raise ValueError("name must not be empty")
    if "/" in name:
        raise ValueError("namespaces are not allowed in node names")
    if NODE.init_args is not None:
        if NODE.init_args != given:
            raise ROSException(
                "rospy.init_node() has already been called with different arguments: " + str(NODE.init_args)
            )
        return
    NODE.init_args = given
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
            NODE.remaps[NODE.resolve(key, remap=False)] = NODE.resolve(value, remap=False)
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
    return _plain_value(text)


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
    if not NODE.initialized:
        raise ROSInitException("client code must call rospy.init_node() first")
    while not NODE.shutdown:
        SCHED.wait()


# --- time ---------------------------------------------------------------------------------------


def _time_initialized():
    """ROS time is there once the node is: before ``init_node`` rospy refuses to read it."""
    if not NODE.initialized:
        raise ROSInitException("time is not initialized. Have you called init_node()?")


def get_time():
    """ROS time, seconds: the robot's wall clock, or the simulated Gazebo's (``ros.clock``)."""
    _time_initialized()
    SCHED.poll()
    return _CLOCK.ros0 + SCHED.now


def get_rostime():
    _time_initialized()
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
        _time_initialized()  # rospy's Rate reads ROS time as it is made
        self.last_time = SCHED.now
        self.sleep_dur = 1.0 / hz
        self._reset = reset

    def remaining(self):
        _time_initialized()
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
    """Call ``callback(TimerEvent)`` every ``period`` (a Duration) of simulated time, on its own thread.

    As rospy's Timer thread: a period that is not a Duration, ROS time not initialized, or a callback that raises
    ends the thread with its traceback, as Python prints a thread's exception, and the timer fires no more.
    """

    def __init__(self, period, callback, oneshot=False, reset=False):
        self._period, self._callback, self._oneshot = period, callback, oneshot
        self._shutdown = False
        self._task = SCHED.spawn("timer", self._run)

    def shutdown(self):
        self._shutdown = True

    def _run(self):
        try:
            self._fire()
        except Exception as exc:
            if _faults.fail_if_missing(exc):
                return
            sys.stderr.write(f"Exception in thread {self._task.name}:\n{format_exc()}")
            _faults.raised(0, self._callback, exc)

    def _fire(self):
        period = self._period.to_sec()  # rospy's Timer takes a Duration: a float has no to_sec
        _time_initialized()
        start = SCHED.now
        last_expected = last_real = last_duration = None
        n = 1
        while not self._shutdown and not NODE.shutdown:
            expected = start + n * period
            try:
                _sleep_until(expected)
            except ROSInterruptException:
                return
            if self._shutdown:
                return
            now = Time(0, _CLOCK.ros_ns(SCHED.now))
            self._callback(TimerEvent(last_expected, last_real, Time(0, _CLOCK.ros_ns(expected)), now, last_duration))
            if self._oneshot:
                return
            last_expected, last_real, last_duration = Time(0, _CLOCK.ros_ns(expected)), now, 0.0
            n += 1


# --- topics -------------------------------------------------------------------------------------


def _topic(name, data_class):
    """rospy's Topic checks of a name and a message class, in its words; the name resolved (before ``init_node``
    with the command line's remappings, as rospy resolves it)."""
    if not name or not isinstance(name, str):
        raise ValueError("topic name is not a non-empty string")
    if data_class is None:
        raise ValueError("topic parameter 'data_class' is not initialized")
    if not isinstance(data_class, type):
        raise ValueError(f"data_class [{data_class}] is not a class")
    if not issubclass(data_class, _Message):
        raise ValueError(f"data_class [{data_class.__class__.__name__}] is not a message data class")
    if not NODE.initialized and name.startswith("~"):
        raise ValueError("~name topics cannot be created before init_node() has been called")
    return NODE.resolve(name)


def _message(data_class, args, kwds):
    """rospy's ``args_kwds_to_message``: the message itself, or one made of the fields given."""
    if args and kwds:
        raise TypeError("publish() can be called with arguments or keywords, but not both.")
    if kwds:
        return data_class(**kwds)
    if len(args) == 1:
        arg = args[0]
        if isinstance(arg, _Message):
            if type(arg)._type == data_class._type:
                return arg
            if not data_class._slot_types:
                raise TypeError(f"expected [] but got [{arg._type}]")
            if arg._type != data_class._slot_types[0]:
                raise TypeError(f"expected [{data_class._slot_types[0]}] but got [{arg._type}]")
    return data_class(*args)


class Publisher:
    """Publish messages of ``data_class`` on ``name``."""

    def __init__(self, name, data_class, subscriber_listener=None, tcp_nodelay=False, latch=False, headers=None,
                 queue_size=None):  # fmt: skip
        self.name = self.resolved_name = _topic(name, data_class)
        self.data_class, self.latch = data_class, latch
        self.type = data_class._type
        if queue_size is None:
            import warnings

            warnings.warn(
                "The publisher should be created with an explicit keyword argument 'queue_size'. Please see "
                "http://wiki.ros.org/rospy/Overview/Publishers%20and%20Subscribers for more information.",
                SyntaxWarning,
                stacklevel=2,
            )
        self._registered = True
        NODE.advertise(self.resolved_name, data_class, latch, _caller())

    def publish(self, *args, **kwds):
        """``publish(msg)``, or the message's fields: ``publish(str(i))`` for a String."""
        if not self._registered:
            raise ROSException("publish() to an unregistered() handle")
        if not NODE.initialized:
            raise ROSException("ROS node has not been initialized yet. Please call init_node() first")
        msg = _message(self.data_class, args, kwds)
        # rospy serialises a message for the topic's subscribers, and so fails on one genpy cannot serialise:
        # mailsim's (cmd_vel) and the node's own; a topic nothing reads is not serialised at all
        connected = self.resolved_name == "/cmd_vel" or NODE.subs.get(self.resolved_name)
        wire = _checked_wire(msg) if connected else _to_wire(msg)
        if wire is None:
            raise ROSSerializationException(f"{self.type} on {self.resolved_name}: {_wrong_field(msg)}")
        NODE.publish(self.resolved_name, self.data_class, wire, self.latch)

    def get_num_connections(self):
        return 1

    def unregister(self):
        self._registered = False


class Subscriber:
    """Call ``callback(msg)`` (or ``callback(msg, callback_args)``) for each message on ``name``."""

    def __init__(self, name, data_class, callback=None, callback_args=None, queue_size=None, buff_size=65536,
                 tcp_nodelay=False):  # fmt: skip
        self.name = self.resolved_name = _topic(name, data_class)
        self.data_class = data_class
        self.type = data_class._type
        if queue_size == 0:
            raise ROSException("queue size may not be set to zero")
        if queue_size is not None and type(queue_size) is not int:
            raise ROSException("queue size must be an integer")
        if type(buff_size) is not int:
            raise ROSException("buffer size must be an integer")
        if buff_size <= 0:
            raise ROSException("buffer size must be a positive integer")
        self.callback = callback
        self._sub = NODE.subscribe(
            self.resolved_name, data_class, callback or (lambda msg: None), callback_args, queue_size, _caller()
        )

    def unregister(self):
        if self._sub is not None:
            NODE.unsubscribe(self._sub)
            self._sub = None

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
