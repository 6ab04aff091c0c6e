"""A ROS node as a controller: ``ros:NODE.py`` runs a node file (or a package's executable), unmodified, as the
robot's mind.

:class:`RosNodes` is one more implementation of the :class:`~mailsim.control.base.Controller` protocol.
At :meth:`~RosNodes.reset` each node process the command line names (:mod:`mailsim.ros.launch`) starts as a
child process of its own (:class:`~mailsim.ros.process.NodeProcess`) against the simulated client library it
imports, its clock at simulated time 0.
At every step :meth:`~RosNodes.act` holds the last ``cmd_vel`` the node published, as Gazebo's
differential-drive plugin does; at each camera frame (``ros.camera_rate`` Hz, on the steps that frame
times fall on) it sends the node the reading on the camera topics it subscribes to, in the types it
subscribes with (:mod:`mailsim.ros.topics`), and lets it run up to the next frame. The node's clock
advances only when every one of its threads waits, so a node and a seed give the same run to the bit.
A delivery is recognised from the manoeuvre (:mod:`mailsim.ros.manoeuvre`) and claimed for the
scoring to attribute. When the episode ends, :meth:`~RosNodes.close` does what a person does: types
Ctrl-C at the node's terminal, sends SIGINT, lets the node's ``finally`` blocks and shutdown hooks run
for ``ros.grace`` simulated seconds, and then ends it.

With several node processes (a launch file's worth), topics between them are routed at each step's time.
"""

from __future__ import annotations

import contextlib
import difflib
import math
import os
import shlex
import sys
from collections.abc import Callable, Sequence
from typing import Any, Protocol

from mailsim.config import RosConfig, check_value, lookup, parse_setting, setting_key
from mailsim.control.base import Controller, ControllerContext, Recorder
from mailsim.control.registry import Scheme
from mailsim.errors import ContractError, ControllerCrash, ControllerError, MailsimError
from mailsim.messages import Action, CameraReading, Delivery
from mailsim.ros.launch import NodeRun, prefixed, resolve
from mailsim.ros.manoeuvre import ManoeuvreDetector
from mailsim.ros.process import WALL_EPOCH, NodeProcess, started_ahead
from mailsim.ros.sim._mailsim_ros.protocol import (
    Advertise,
    Failure,
    Init,
    Log,
    Note,
    Op,
    Print,
    Publish,
    Raised,
    Reply,
    State,
    Subscribe,
    Unsubscribe,
)
from mailsim.ros.topics import (
    CLOCK,
    CLOCK_TYPE,
    CMD_VEL,
    ODOMETRY,
    OFFERED,
    ROBOT,
    TWIST,
    TWIST_STAMPED,
    TWISTS,
    base_type,
    camera_message,
    camera_types,
    clock_message,
    odometry_message,
    velocity,
)

__all__ = ["RosNodes", "interpreter", "node_spec", "parse_node_spec", "scheme", "started_early"]

EPS = 1e-9
CTRL_C = b"\x03"
MAX_ROUNDS = 1000
"""Rounds of messages routed between node processes at one instant before the nodes are stopped: a relay through
a launch file's nodes takes a round per node, nodes that answer each other's every message never end."""


def node_spec(files: Sequence[str], args: Sequence[str] = ()) -> str:
    """The controller name of ``files`` run together with ``args``: ``ros:a.py,b.py ARGS...``, the files
    quoted as a shell would need them (a folder with a space in its name).

    >>> node_spec(["nodes/drive.py"], ["camera_rgb:=colour", "_speed:=0.1"])
    'ros:nodes/drive.py camera_rgb:=colour _speed:=0.1'
    >>> node_spec(["ROS project/drive.py"])
    "ros:'ROS project/drive.py'"

    Raises:
        ControllerError: a file name with a comma, which separates the files.
    """
    for file in files:
        if "," in file:
            raise ControllerError(f"{file}: a node file's path cannot hold a comma (it separates node files)")
    return "ros:" + shlex.quote(",".join(files)) + ("" if not args else " " + shlex.join(args))


def parse_node_spec(argument: str) -> tuple[list[str], list[str]]:
    """The files and arguments of a ``ros:`` controller's argument (what :func:`node_spec` wrote).

    >>> parse_node_spec("a.py,b.py _rate:=5 name:=other")
    (['a.py', 'b.py'], ['_rate:=5', 'name:=other'])

    Raises:
        ControllerError: unbalanced quotes.
    """
    try:
        words = shlex.split(argument)
    except ValueError as exc:  # "No closing quotation"
        raise ControllerError(f"{exc}", param="controller", value=f"ros:{argument}") from None
    if not words:
        return [], []
    return [f for f in words[0].split(",") if f], words[1:]


def interpreter(python: str) -> str:
    """The interpreter ``ros.python`` names: mailsim's own for ``current``; a relative path from here (not from
    the node's directory, where its process starts)."""
    python = sys.executable if python == "current" else python
    return os.path.abspath(python) if os.sep in python else python


def started_early(argument: str, settings: Sequence[str] = ()) -> contextlib.AbstractContextManager[None]:
    """Start the processes of the nodes ``argument`` names (a ``ros:`` controller's argument) under ``python``
    now, for the block's episode to take: a process started early is the same process, given the same start,
    as one started when the episode begins (see :class:`~mailsim.ros.process.NodeProcess`). Its start,
    mostly importing numpy, then takes the other core while mailsim imports its own modules and loads the
    map. One that the episode did not take (its config named another interpreter, or the command failed
    first) is ended with the block. A file that is not a node mailsim can run is left for the controller's
    own checks to refuse. The interpreter is the one the last ``ros.python`` of ``settings`` (``--set`` texts)
    names, or mailsim's own; a value that key cannot take is left for the config to refuse, with its own
    message, and nothing is started.
    """
    python = "current"
    for text in settings:
        if setting_key(text) == "ros.python":
            try:
                python = check_value(lookup("ros.python", "ros.python"), parse_setting(text).value, "ros.python")
            except MailsimError:
                return contextlib.nullcontext()
    # The episode imports threadpoolctl before its nodes start, and importing it sets KMP_DUPLICATE_LIB_OK:
    # imported now, the processes started now get the environment those would have.
    with contextlib.suppress(ImportError):
        import threadpoolctl  # noqa: F401
    try:
        files, args = parse_node_spec(argument)
        runs = resolve(files, args).runs
    except ControllerError:
        return contextlib.nullcontext()
    return started_ahead([(run, interpreter(python)) for run in runs])


COURSE_CAMERA_RATE = {"rospy": 8.0, "rclpy": 15.0}
"""How often the course's camera nodes published, Hz, by the client library of their year: the 2020 nodes after
a Python pass over each frame (well below the camera's 30 frames per second; see docs/ros.md), the 2026 nodes
with numpy at 10-30 Hz."""


def camera_rate(clients: Sequence[str]) -> float:
    """The camera's rate for nodes of ``clients`` when ``ros.camera_rate`` is null: the course's for their client
    library (the slower, for a mixed launch).

    >>> camera_rate(["rospy"]), camera_rate(["rclpy", "rclpy"])
    (8.0, 15.0)
    """
    return min(COURSE_CAMERA_RATE[client] for client in clients) if clients else COURSE_CAMERA_RATE["rospy"]


def make(argument: str) -> Callable[[], Controller]:
    """The ``ros:`` scheme's controllers: ``ros:TARGET[,TARGET...][ NODE_ARGS...]`` names the nodes run
    together, each target a node file, a package's executable or a launch file (see
    :func:`mailsim.ros.launch.resolve`)."""
    files, args = parse_node_spec(argument)
    if not files:
        raise ControllerError(
            "expected ros:NODE.py, ros:PACKAGE_DIR[:EXE] or ros:LAUNCH.launch.py",
            param="controller",
            value=f"ros:{argument}",
        )
    plan = resolve(files, args)
    return lambda: RosNodes(plan.runs, remarks=plan.remarks)


def _sources(argument: str) -> list[str]:
    """The files a ``ros:`` argument runs, whose bytes a sweep's spec records."""
    files, args = parse_node_spec(argument)
    return list(resolve(files, args).sources)


scheme = Scheme(make, files=_sources, early=started_early, sections=("ros",))
"""``ros:``: ROS nodes as the controller, registered under the ``mailsim.schemes`` entry point ``ros``."""


class Scored(Protocol):
    """What the bridge reads of a scored delivery (a :class:`~mailsim.task.DeliveryRecord`, a layer above)."""

    @property
    def office(self) -> int | None: ...

    @property
    def t(self) -> float: ...


class RosNodes:
    """The node processes ``runs`` (:func:`mailsim.ros.launch.resolve` makes them from a command line's
    targets) as one controller (see the module's description).

    ``ahead``: a node's process may be one started ahead, during an earlier episode of the same node
    (see :class:`~mailsim.ros.process.NodeProcess`); the run is the same either way, only its start is quicker.
    """

    done_is_finish = False
    """Its ``done`` comes ``ros.settle_time`` after a node's last delivery: the node finished at that delivery."""

    def __init__(
        self, runs: Sequence[NodeRun], *, ahead: bool = True, remarks: Sequence[tuple[str, str, str]] = ()
    ) -> None:
        self.runs, self.ahead, self.remarks = list(runs), ahead, list(remarks)
        self.procs: list[NodeProcess] = []

    # --- the protocol --------------------------------------------------------------------------

    def reset(self, ctx: ControllerContext) -> None:
        self.close()
        cfg: RosConfig = ctx.config.ros
        self.cfg, self.dt, self.recorder = cfg, ctx.config.sim.dt, ctx.recorder
        self.odometry = ctx.odometry
        self.sink = ctx.messages
        """where the messages the nodes send and receive go while the episode is recorded (None: it is not)"""
        self.n_targets, self.targets = len(ctx.targets), tuple(ctx.targets)
        python = interpreter(cfg.python)
        self.names: list[dict[int, str]] = [{} for _ in self.runs]
        """each process's nodes' names by their number in it"""
        self.replaced: set[tuple[int, int]] = set()
        """(process, node) of the nodes whose name a later node took"""
        self.subs: list[dict[str, str]] = [{} for _ in self.runs]
        self.reliable_subs: list[dict[str, int]] = [{} for _ in self.runs]
        """each process's reliable subscriptions (ROS 2's), by topic, with the node that made one"""
        self.unreliable_pubs: list[dict[str, int]] = [{} for _ in self.runs]
        """each process's best-effort publishers (ROS 2's), by topic, with the node that made one"""
        self.published: set[str] = set(OFFERED) | set(ROBOT)
        self.ever_subscribed: set[str] = set()
        """every topic some node subscribed to during the run"""
        self.heard: list[dict[str, str]] = [{} for _ in self.runs]
        """each process's topics subscribed to during the run, unsubscribed since or not (an rclpy node's
        destroy_node in its finally drops its subscriptions before the end's warnings)"""
        self.twists: list[dict[str, str]] = [{} for _ in self.runs]
        """each process's advertised Twist / TwistStamped topics and their types"""
        self.drives: list[set[str]] = [set() for _ in self.runs]
        """the message types in which each process's cmd_vel reaches the robot (the robot's side of Jazzy
        takes TwistStamped from a reliable publisher only)"""
        self.notices: list[list[list[Any]]] = [[] for _ in self.runs]
        """what each process's nodes are to be told with the next advance (an incompatible type or QoS)"""
        self.state = [State.RUNNING for _ in self.runs]
        self.running = True
        """some process is still running"""
        self.queue: list[tuple[float, int, int, Any]] = []
        self.routed: list[list[list[Any]]] = [[] for _ in self.runs]
        self.flows: dict[tuple[int, str, int], int] = {}
        """messages routed between processes in this round of an instant, by (from, topic, to)"""
        self.seq = 0
        self.v = self.w = 0.0
        self.last_cmd = 0.0
        self.driven = False
        """some node published on cmd_vel"""
        self.driver = 0
        """the process whose node published the cmd_vel the robot drives by"""
        self.warned: set[str] = set()
        self.raised: dict[tuple[int, int, str], tuple[int, float, Raised]] = {}
        """how often each node's callback raised, from when, and the first time's record"""
        self.detector = ManoeuvreDetector(
            stand_speed=cfg.stand_speed, min_turn=cfg.deliver_turn, back_turn=cfg.back_turn, back_within=cfg.back_within
        )
        self.claims, self.last_claim = 0, math.inf
        self.frame = 0
        self.next_frame = 0.0
        self.next_contact = 0.0
        self.t = 0.0
        self.next_wake: list[float | None] = [None] * len(self.runs)
        for who, level, text in self.remarks:  # what the launch said as it began (a launch file's LogInfo)
            self.recorder.log(0.0, who, level, text)
        clock = {"wall": WALL_EPOCH, "gazebo": cfg.launch_delay, "mode": cfg.clock}
        for run in self.runs:  # each node's random numbers drawn from the controller's stream
            seed = int(ctx.rng.integers(2**32))
            proc = NodeProcess(run, python, cfg.wall_guard, self.dt, seed, clock, ahead=self.ahead, targets=ctx.targets)
            self.procs.append(proc)
        self.clients = [proc.client for proc in self.procs]
        """each process's client library"""
        self.camera_rate = cfg.camera_rate or camera_rate(self.clients)
        # every process's first answer taken (what it logged as it began), before one that failed ends the others
        first = [proc.receive() for proc in self.procs]
        failed: Exception | None = None
        for i, reply in enumerate(first):
            try:
                self._take(i, reply)
            except (ControllerError, ControllerCrash) as exc:
                failed = failed or exc
        if failed is not None:
            raise failed

    def act(self, reading: CameraReading, t: float) -> Action:
        self.t = t
        queue = self.queue
        if queue and queue[0][0] <= t + EPS:
            self._flush(t)
        if t >= self.next_contact - EPS and self.running:
            self._contact(reading, t)
            self._flush(t)
        v, w = self.v, self.w
        timeout = self.cfg.cmd_timeout
        if timeout is not None and t - self.last_cmd > timeout + EPS:
            v = w = 0.0
        deliver = None
        found = self.detector.update(t, v, w, self.dt)
        if found is not None:
            deliver = Delivery(None, None, None, at=found.at, turn=found.side)
            self.claims += 1
            self.last_claim = t
            self._remark(
                t,
                "INFO",
                f"delivery manoeuvre recognised: turned {math.degrees(found.turn):+.0f} deg, then back to "
                f"{math.degrees(found.end):+.0f} deg",
            )
        done = not self.running or (self.claims >= self.n_targets and t - self.last_claim >= self.cfg.settle_time - EPS)
        return Action(v, w, deliver, done)

    def scored(self, record: Scored) -> None:
        """A delivery the episode scored (a :class:`~mailsim.task.DeliveryRecord`): one at an office that is not a
        target says where the node's are."""
        if record.office is not None and record.office not in self.targets:
            targets = " ".join(str(t) for t in self.targets)
            self._remark(
                record.t,
                "WARN",
                f"{self._name(self.driver)} delivered at office {record.office}, which is not a target ({targets}); "
                "mailsim gives the nodes the targets as the global parameter /targets (rospy.get_param('/targets'))",
            )

    def close(self) -> None:
        """Shut the nodes down as a person would (Ctrl-C, SIGINT), give them ``ros.grace``, end them."""
        procs, self.procs = self.procs, []
        if not procs:
            return
        try:
            t_end = self.t
            for i, proc in enumerate(procs):
                if self.state[i] is not State.RUNNING:
                    continue
                proc.type_keys(CTRL_C)
                self._take(i, proc.send(Op.INPUT))
                if self.state[i] is State.RUNNING:
                    self._take(i, proc.send(Op.SIGNAL, until=t_end + self.cfg.grace))
                if self.state[i] is State.RUNNING:
                    proc.kill()
                    self._set_state(i, State.EXITED)
                    self._remark(
                        t_end + self.cfg.grace,
                        "WARN",
                        f"{self._name(i)} had not exited {self.cfg.grace:g} s after Ctrl-C and SIGINT; ended it",
                    )
            self._flush(math.inf)
            self._sum_up_raised(t_end)
            self._warn_unpublished(t_end)
            self._warn_undriven(t_end)
        finally:
            for i, proc in enumerate(procs):
                if self.state[i] is State.BUSY:  # its threads never wait, so nothing in it reads "quit": end it now
                    proc.kill()
                proc.close()

    # --- talking to the nodes ------------------------------------------------------------------

    def _name(self, i: int, node: int | None = None) -> str:
        """The name of process ``i``'s node ``node`` (its first, if None), or the process's own before it has one."""
        names = self.names[i]
        name = names.get(node if node is not None else 0) if names else None
        return name if name is not None else self.runs[i].name

    def _contact(self, reading: CameraReading, t: float) -> None:
        if t >= self.next_frame - EPS:
            sent: set[tuple[str, str]] = set()
            for i, subs in enumerate(self.subs):
                for topic, type_name in subs.items():
                    if topic in OFFERED:
                        msg = camera_message(topic, type_name, reading)
                        if msg is not None:
                            self.routed[i].append([topic, type_name, msg])
                            if self.sink is not None and (topic, type_name) not in sent:  # once for all its nodes
                                sent.add((topic, type_name))
                                self.sink(t, topic, type_name, msg)
                    elif topic in ROBOT and self.clients[i] == "rclpy":
                        msg = self._robot_message(topic, type_name, t)
                        if msg is not None:
                            self.routed[i].append([topic, type_name, msg])
            self.frame += 1
            # the first step at or after the frame's time: frames fall on steps
            self.next_frame = math.ceil(self.frame / self.camera_rate / self.dt - 1e-6) * self.dt
        single = len(self.procs) == 1
        until = self.next_frame if single else t
        rounds = 0
        while True:
            self.flows.clear()
            for i, proc in enumerate(self.procs):
                if self.state[i] is not State.RUNNING:
                    continue
                msgs, self.routed[i] = self.routed[i], []
                notices, self.notices[i] = self.notices[i], []
                self._take(i, proc.send(Op.ADVANCE, now=t, until=until, msgs=msgs, notices=notices))
            if single or not any(self.routed[i] for i in range(len(self.procs)) if self.state[i] is State.RUNNING):
                break
            rounds += 1
            if rounds >= MAX_ROUNDS:
                self._endless(t, rounds)
        nexts = [r for r in self.next_wake if r is not None]
        self.next_contact = min([self.next_frame, *nexts])

    def _robot_message(self, topic: str, type_name: str, t: float) -> dict[str, Any] | None:
        """The robot's ``/odom`` or ``/clock`` at time ``t``, for a ROS 2 node subscribed in their types: odometry
        stamped with the robot's clock (Gazebo's, when that is ROS time), the clock with Gazebo's."""
        gazebo_ns = round(self.cfg.launch_delay * 1e9) + round(t * 1e9)
        if topic == CLOCK:
            return clock_message(gazebo_ns) if type_name == CLOCK_TYPE else None
        if type_name != ODOMETRY or self.odometry is None:
            return None
        stamp_ns = gazebo_ns if self.cfg.clock == "gazebo" else round(WALL_EPOCH * 1e9) + round(t * 1e9)
        return odometry_message(stamp_ns, self.odometry())

    def _endless(self, t: float, rounds: int) -> None:
        """Stop nodes that kept answering each other's messages at one instant: simulated time could not move."""
        busiest = sorted(self.flows.items(), key=lambda item: (-item[1], item[0]))
        flows = ", ".join(f"{topic.lstrip('/')} ({self._name(i)} -> {self._name(j)})" for (i, topic, j), _ in busiest)
        for i in range(len(self.procs)):
            if self.state[i] is State.RUNNING:
                self._set_state(i, State.BUSY)  # stopped, as a node holding the clock is: ended, not asked to quit
        raise ControllerCrash(
            f"mailsim: stopped nodes {' and '.join(sorted({self._name(i) for i in range(len(self.procs))}))}: they "
            f"published to each other {rounds} times at {t:.2f} s without waiting on ROS time, so simulated time "
            f"could not move: {flows}"
        )

    def _take(self, i: int, reply: Reply) -> None:
        """Act on a node's reply: bookkeeping now, velocities and log lines when their time comes."""
        self.next_wake[i] = reply.next
        queue, ordered = self.queue, True
        for record in reply.out:
            kind = type(record)
            if kind is Init:
                self.names[i][record.node] = record.name.lstrip("/")
                self._replace_namesake(i, record.node)
            elif kind is Subscribe:
                self._subscribed(i, record.topic, record.type, record.where)
                if record.reliable:
                    self.reliable_subs[i].setdefault(record.topic, record.node)
                    self._match(record.topic)
            elif kind is Unsubscribe:
                self.subs[i].pop(record.topic, None)
            elif kind is Advertise:
                self._advertised(i, record)
            else:
                if kind is Publish and len(self.procs) > 1:
                    unreliable = record.topic in self.unreliable_pubs[i]
                    for j, subs in enumerate(self.subs):
                        takes = not (unreliable and record.topic in self.reliable_subs[j])
                        if j != i and subs.get(record.topic) == record.type and takes:
                            self.routed[j].append([record.topic, record.type, record.msg])
                            self.flows[(i, record.topic, j)] = self.flows.get((i, record.topic, j), 0) + 1
                self.seq += 1
                stamp = float(record.t)
                if queue and stamp < queue[-1][0]:
                    ordered = False
                queue.append((stamp, i, self.seq, record))
        if not ordered:  # several nodes' records interleave; one node's come in time order
            queue.sort(key=lambda item: (item[0], item[2]))
        if reply.state is State.RUNNING:
            return
        self._set_state(i, reply.state)
        failure = reply.failure or Failure("")
        if reply.state is State.UNSUPPORTED:
            where = failure.where or str(self.runs[i].program)
            # a failure whose text begins with its place is a sentence about it ("node.py:3 imports cv2, which ...")
            raise ControllerError(failure.text if failure.text.startswith(where + " ") else f"{where}: {failure.text}")
        if reply.state.stopped:
            self._flush(math.inf)  # what the node logged up to its failure: the lines that explain it
        if reply.state is State.CRASHED:  # its traceback, prefixed as its other output is
            raise ControllerCrash(prefixed(failure.text.rstrip("\n"), self.runs[i].label))
        if reply.state is State.BUSY:
            raise ControllerCrash(f"mailsim: stopped node {self._name(i)}: {failure.text}")
        if reply.state is State.EXITED:
            self._flush(self.t)
            if reply.code:  # sys.exit(1), sys.exit("message"): the node said it failed
                self._remark(reply.t, "WARN", f"{self._name(i)} exited with status {reply.code}")

    def _replace_namesake(self, i: int, node: int) -> None:
        """Process ``i``'s node ``node`` took a name another running node has: that one is told, as ROS's master
        tells it (rospy's shuts down)."""
        name = self.names[i][node]
        self.replaced.discard((i, node))
        for j, names in enumerate(self.names):
            for other, taken in list(names.items()):
                if (j, other) != (i, node) and taken == name and (j, other) not in self.replaced:
                    self.replaced.add((j, other))
                    if self.state[j] is State.RUNNING:
                        self._take(j, self.procs[j].send(Op.REPLACED, node=other))

    def _set_state(self, i: int, state: State) -> None:
        self.state[i] = state
        self.running = any(s is State.RUNNING for s in self.state)

    def _subscribed(self, i: int, topic: str, type_name: str, where: str | None) -> None:
        """Process ``i`` subscribed to ``topic`` as ``type_name`` at ``where`` (``file:line`` in it, if known)."""
        if topic in OFFERED and camera_message(topic, type_name, _PROBE) is None:
            raise ControllerError(
                f"{where or self.runs[i].program}: subscribes to {topic.lstrip('/')} as {type_name}; "
                f"mailsim publishes {topic.lstrip('/')} as {camera_types(topic)}"
            )
        self.subs[i][topic] = type_name
        self.heard[i][topic] = type_name
        self.ever_subscribed.add(topic)

    def _advertised(self, i: int, record: Advertise) -> None:
        """Process ``i`` advertised a topic (at ``record.where``, ``file:line`` in it, if known)."""
        topic, type_name, base = record.topic, record.type, base_type(record.type)
        ros2 = self.clients[i] == "rclpy"
        if topic == CMD_VEL and base not in TWISTS:
            takes = (
                "geometry_msgs/msg/TwistStamped, as the TurtleBot3 on Jazzy"
                if ros2
                else "geometry_msgs/Twist or TwistStamped"
            )
            where = record.where or self.runs[i].program
            raise ControllerError(f"{where}: publishes cmd_vel as {type_name}; mailsim drives the robot from {takes}")
        self.published.add(topic)
        if base in TWISTS:
            self.twists[i].setdefault(topic, type_name)
        if not record.reliable:
            self.unreliable_pubs[i].setdefault(topic, record.node)
            self._match(topic)
        if topic != CMD_VEL:
            return
        if not ros2:
            self.drives[i].add(type_name)
        elif base == TWIST:  # turtlebot3_node subscribes TwistStamped: the types do not match
            self.notices[i].append(["incompatible_type", record.node, topic])
            self._remark(
                record.t,
                "WARN",
                f"{self._name(i, record.node)} publishes cmd_vel as {type_name}; the TurtleBot3 on Jazzy takes "
                "geometry_msgs/msg/TwistStamped (enable_stamped_cmd_vel), so the robot does not move: publish a "
                "TwistStamped, its twist the Twist and header.stamp the node's clock's now().to_msg()",
            )
        elif not record.reliable:  # turtlebot3_node's subscription is reliable, KeepLast(10)
            self.notices[i].append(["incompatible_qos", record.node, topic, "RELIABILITY"])
            self._remark(
                record.t,
                "WARN",
                f"{self._name(i, record.node)} publishes cmd_vel best effort; the TurtleBot3's subscription is "
                "reliable, so the robot does not move: publish with a reliable QoS (a depth, such as 10)",
            )
        else:
            self.drives[i].add(type_name)

    def _match(self, topic: str) -> None:
        """Tell both sides of a best-effort publisher and a reliable subscription in different processes, as
        the middleware's events tell them (each pair once): no message passes between them."""
        for i, pubs in enumerate(self.unreliable_pubs):
            for j, subs in enumerate(self.reliable_subs):
                pair = f"qos {i} {j} {topic}"
                if i == j or topic not in pubs or topic not in subs or pair in self.warned:
                    continue
                self.warned.add(pair)
                self.notices[i].append(["incompatible_qos", pubs[topic], topic, "RELIABILITY"])
                self.notices[j].append(["incompatible_qos_sub", subs[topic], topic, "RELIABILITY"])

    def _flush(self, t: float) -> None:
        """Apply what the nodes did up to time ``t``: velocities held, lines logged."""
        queue = self.queue
        k = 0
        while k < len(queue) and queue[k][0] <= t + EPS:
            stamp, i, _, record = queue[k]
            k += 1
            kind = type(record)
            if kind is Publish:
                if self.sink is not None:
                    self.sink(stamp, record.topic, record.type, record.msg)
                if record.topic == CMD_VEL and record.type in self.drives[i]:
                    self.v, self.w, others = velocity(record.msg)
                    if not (math.isfinite(self.v) and math.isfinite(self.w)):
                        self._not_finite(i, record)
                    self.last_cmd, self.driven, self.driver = stamp, True, i
                    if others and "others" not in self.warned:
                        self.warned.add("others")
                        self._remark(
                            stamp, "WARN", "cmd_vel: only linear.x and angular.z drive the robot; others ignored"
                        )
            elif kind is Log:
                self.recorder.log(stamp, self._name(i, record.node), record.level, record.line, self.runs[i].label)
            elif kind is Print:
                self.recorder.log(stamp, self._name(i), record.stream, record.text, self.runs[i].label)
            elif kind is Raised:
                self._raised(stamp, i, record)
            elif kind is Note:
                self._remark(stamp, "WARN", f"{self._name(i)}: {record.text}")
        del queue[:k]

    def _raised(self, t: float, i: int, record: Raised) -> None:
        """A node's callback raised (its log said so): counted, and what mailsim knows of it said once."""
        key = (i, record.node, record.callback)
        count, first_t, first = self.raised.get(key, (0, t, record))
        self.raised[key] = (count + 1, first_t, first)
        if record.hint is not None and record.hint not in self.warned:
            self.warned.add(record.hint)
            self._remark(t, "WARN", record.hint.removeprefix("mailsim: "))

    def _sum_up_raised(self, t: float) -> None:
        """One line for each callback that raised more than once: its log shows each time, this the count."""
        for (i, node, callback), (count, first_t, first) in sorted(self.raised.items(), key=lambda kv: kv[1][1]):
            if count > 1:
                where = f", {first.where}" if first.where else ""
                self._remark(
                    t,
                    "WARN",
                    f"{self._name(i, node)}: callback {callback} raised {count} times (first at {first_t:.2f} s: "
                    f"{first.error}{where})",
                )

    def _not_finite(self, i: int, record: Publish) -> None:
        """A velocity on cmd_vel that is NaN or infinite: named by its field and the node's publish call."""
        field, value = ("linear.x", self.v) if not math.isfinite(self.v) else ("angular.z", self.w)
        if base_type(record.type) == TWIST_STAMPED:
            field = "twist." + field
        where = record.where or self.runs[i].program
        raise ContractError(
            f"{where}: {self._name(i, record.node)} published cmd_vel with {field} = {value}; "
            "mailsim drives the robot with finite numbers, linear.x in m/s and angular.z in rad/s"
        )

    def _remark(self, t: float, level: str, text: str) -> None:
        recorder: Recorder = self.recorder
        recorder.log(t, "mailsim", level, text)

    def _warn_unpublished(self, t: float) -> None:
        for i, subs in enumerate(self.heard):
            silent = sorted(topic for topic in subs if topic not in self.published)
            if silent:
                offered = [topic.lstrip("/") for topic in OFFERED]
                names = [topic.lstrip("/") for topic in silent]
                pairs = [(name, close[0]) for name in names if (close := difflib.get_close_matches(name, offered, 1))]
                if self.clients[i] == "rclpy":
                    hint = self._remapping(i, pairs or [("NAME", "camera_rgb")])
                else:
                    fixes = [f"{name}:={to}" for name, to in pairs]
                    hint = f"remap it: {' '.join(fixes)}" if fixes else "remap a name with name:=camera_rgb"
                    hint += ", after -- on the command line"
                self._remark(
                    t,
                    "WARN",
                    f"{self._name(i)} subscribes to {', '.join(names)}, which nothing published; mailsim publishes "
                    f"{', '.join(offered)} ({hint})",
                )

    def _remapping(self, i: int, pairs: Sequence[tuple[str, str]]) -> str:
        """How to remap ``pairs`` (from, to) for process ``i`` of ROS 2: in its launch file, or after ``--``. A name in
        a namespace is remapped by its full name, to a full name (a relative one would be put in the namespace)."""
        pairs = [(f"/{source}", f"/{target}") if "/" in source else (source, target) for source, target in pairs]
        if self.runs[i].label is not None:
            return f"remap it in the launch file: remappings=[{', '.join(repr(pair) for pair in pairs)}]"
        rules = " ".join(f"-r {source}:={target}" for source, target in pairs)
        return f"remap it: --ros-args {rules}, after -- on the command line"

    def _warn_undriven(self, t: float) -> None:
        """Nothing published on ``cmd_vel``: a velocity on a topic no node reads (a typo, likely), or none."""
        if self.driven:
            return
        if any(state.stopped or state is State.UNSUPPORTED for state in self.state):
            return  # its failure says why
        if any(CMD_VEL in twists and not drives for twists, drives in zip(self.twists, self.drives, strict=False)):
            return  # a cmd_vel the robot cannot take: said when it was advertised
        if CMD_VEL in self.published or not any(self.twists):
            ros2 = "rclpy" in self.clients
            takes = "geometry_msgs/msg/TwistStamped" if ros2 else " or ".join(sorted(TWISTS))
            self._remark(
                t,
                "WARN",
                f"no node published on cmd_vel, so the robot never moved; mailsim drives it from cmd_vel ({takes})",
            )
            return
        for i, twists in enumerate(self.twists):
            for topic, type_name in sorted(twists.items()):
                if topic in self.ever_subscribed:
                    continue
                name = topic.lstrip("/")
                hint = f"remap the name with {name}:=cmd_vel"
                if self.clients[i] == "rclpy":
                    hint = self._remapping(i, [(name, "cmd_vel")])
                self._remark(
                    t,
                    "WARN",
                    f"{self._name(i)} publishes {name} as {type_name}, which nothing subscribes to; mailsim drives "
                    f"the robot from cmd_vel ({hint})",
                )


_PROBE = CameraReading((0.0, 0.0, 0.0), 0)
