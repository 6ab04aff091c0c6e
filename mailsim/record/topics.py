"""A recording's topics and messages, in standard ROS types, for one ROS (a :class:`~mailsim.record.store.Store`).

Times are simulated: a message at simulated time ``t`` is stamped, and logged in the bag, at
``1600000000 s + t``, the wall clock a ROS node's process reads (so a node's own stamps and the recording's
agree). The frames are ``map`` (the map's), ``odom`` (where the robot started, as its wheels' odometry counts:
``map`` to ``odom`` is static, no slip being simulated), ``base_footprint`` and ``camera`` (the centre of the
camera's footprint). The steps kept at the camera's frames (:mod:`mailsim.record.observe`) give ``/clock``,
``/tf``, ``/odom``, the ground truth, the camera's view and, for a controller that speaks no ROS (every built-in
one), the camera topics in the course's current types and ``/cmd_vel``; a ROS node's own messages stand for
those; these messages, thousands alike, are packed straight into their bytes (:mod:`~mailsim.record.wire`).
Events give ``/mailsim/events``, the belief, the state, ``/rosout`` and the delivery flags.
"""

from __future__ import annotations

import json
import math
import re
import struct
from typing import Any, NamedTuple

from mailsim.messages import EventKind, Pose
from mailsim.record import markers
from mailsim.record.observe import Frame, Recording
from mailsim.record.store import Store, ros2_name
from mailsim.record.wire import Packer, Sequence
from mailsim.ros.process import WALL_EPOCH

__all__ = ["EPOCH_NS", "Message", "Topic", "messages", "stamp_ns"]

EPOCH_NS = round(WALL_EPOCH) * 1_000_000_000
"""The recording's time 0: the wall clock of a ROS node's process at simulated time 0, nanoseconds."""
TRAIL_PERIOD = 1.0
"""simulated seconds between two messages of the trail"""
MAP, ODOM, BASE, CAMERA = "map", "odom", "base_footprint", "camera"
"""the frames: the map's; the wheels' odometry's, where the robot started (a ROS 2 node's ``/odom`` is in it); the
robot's (the wheel axle's midpoint, on the floor); the centre of the camera's footprint"""

ROS1_LEVELS = {"DEBUG": 1, "INFO": 2, "WARN": 4, "ERROR": 8, "FATAL": 16}
ROS2_LEVELS = {"DEBUG": 10, "INFO": 20, "WARN": 30, "ERROR": 40, "FATAL": 50}
PRINTED = {"stdout": "INFO", "stderr": "ERROR"}
"""the level in ``/rosout`` of what a node printed (its stream)"""
_CONSOLE = re.compile(r"^\[[A-Z]+\](?: \[[^\]]*\])+: ")
"""the prefix a client library prints before a log line's text: ``[INFO] [1600000006.58, 1600000006.58]: ``"""


class Topic(NamedTuple):
    name: str
    type: str
    """as rosbags names it: ``std_msgs/msg/String``"""
    latched: bool = False
    """published once, for late subscribers too (ROS 1's latch, ROS 2's transient-local durability)"""


class Message(NamedTuple):
    t_ns: int
    """bag time, nanoseconds since the epoch"""
    topic: str
    message: object
    """the message, or its bytes in the bag already (a frame topic's, :class:`_FramePackers`)"""


def stamp_ns(t: float) -> int:
    """The bag time of simulated time ``t`` (seconds), nanoseconds."""
    return EPOCH_NS + round(t * 1e9)


class _Make:
    """The recording's own messages, made directly from the store's classes (the frames' are many)."""

    def __init__(self, store: Store) -> None:
        self.store, self.ros2 = store, store.ros2
        types: dict[str, Any] = store.types.types
        self.Time = types["builtin_interfaces/msg/Time"]
        self.Header = types["std_msgs/msg/Header"]
        self.Vector3 = types["geometry_msgs/msg/Vector3"]
        self.Point = types["geometry_msgs/msg/Point"]
        self.Quaternion = types["geometry_msgs/msg/Quaternion"]
        self.Pose = types["geometry_msgs/msg/Pose"]
        self.Twist = types["geometry_msgs/msg/Twist"]
        self.Transform = types["geometry_msgs/msg/Transform"]
        self.TransformStamped = types["geometry_msgs/msg/TransformStamped"]
        self.TFMessage = types["tf2_msgs/msg/TFMessage"]
        self.types = types
        self.zeros = store.build("geometry_msgs/msg/PoseWithCovariance", {}).covariance  # type: ignore[attr-defined]

    def time(self, ns: int) -> Any:
        return self.Time(ns // 1_000_000_000, ns % 1_000_000_000)

    def header(self, ns: int, frame: str) -> Any:
        return self.Header(self.time(ns), frame) if self.ros2 else self.Header(0, self.time(ns), frame)

    def header_dict(self, ns: int, frame: str) -> dict[str, Any]:
        return {"stamp": {"_time": ns}, "frame_id": frame}

    def pose(self, p: Pose) -> Any:
        h = p.theta / 2
        return self.Pose(self.Point(p.x, p.y, 0.0), self.Quaternion(0.0, 0.0, math.sin(h), math.cos(h)))

    def twist(self, v: float, w: float) -> Any:
        return self.Twist(self.Vector3(v, 0.0, 0.0), self.Vector3(0.0, 0.0, w))

    def transform(self, header: Any, child: str, x: float, y: float, theta: float) -> Any:
        """``geometry_msgs/TransformStamped`` to ``child`` from the frame of ``header``."""
        h = theta / 2
        t = self.Transform(self.Vector3(x, y, 0.0), self.Quaternion(0.0, 0.0, math.sin(h), math.cos(h)))
        return self.TransformStamped(header, child, t)

    def tf(self, *transforms: Any) -> Any:
        return self.TFMessage(list(transforms))

    def array(self, values: list[float], label: str = "") -> Any:
        dims = [{"label": label, "size": len(values), "stride": len(values)}] if label else []
        return self.store.build("std_msgs/msg/Float64MultiArray", {"layout": {"dim": dims}, "data": values})

    def string(self, text: str) -> Any:
        return self.types["std_msgs/msg/String"](text)

    def markers(self, items: list[dict[str, Any]]) -> Any:
        return self.store.build("visualization_msgs/msg/MarkerArray", {"markers": items})

    def log(self, ns: int, name: str, level: str, text: str, file: str = "") -> Any:
        if self.ros2:
            fields = {"stamp": {"_time": ns}, "level": ROS2_LEVELS[level], "name": name, "msg": text, "file": file}
            return self.store.build("rcl_interfaces/msg/Log", fields)
        fields = {"header": self.header_dict(ns, ""), "level": ROS1_LEVELS[level], "name": name, "msg": text}
        return self.store.build("rosgraph_msgs/msg/Log", {**fields, "file": file})


class _Stream:
    """The recording's messages as they are made, and their topics in the order of their first messages."""

    def __init__(self) -> None:
        self.topics: dict[str, Topic] = {}
        self.messages: list[Message] = []

    def add(self, ns: int, topic: Topic, message: object) -> None:
        if topic.name not in self.topics:
            self.topics[topic.name] = topic
        self.messages.append(Message(ns, topic.name, message))


def messages(recording: Recording, store: Store) -> tuple[list[Topic], list[Message], list[str]]:
    """The recording's topics, its messages in time order, and what was left out (one line each: a message
    type this ROS lacks, a second type on one topic)."""
    make, stream = _Make(store), _Stream()
    left_out: list[str] = []
    add, topics = stream.add, stream.topics
    _static(recording, make, add)
    _frames(recording, make, stream)
    _events(recording, make, add)
    for t, name, type_name, msg in recording.messages:
        kept = topics.get(name)
        if not store.has(type_name):
            note = f"{name}: {type_name} is not a standard message of ROS {'2 Jazzy' if store.ros2 else '1 Noetic'}"
        elif kept is not None and kept.type != ros2_name(type_name):
            note = f"{name}: a second type, {type_name}, on a topic recorded as {kept.type}"
        else:
            add(stamp_ns(t), Topic(name, ros2_name(type_name)), store.build(type_name, msg))
            continue
        if note not in left_out:
            left_out.append(note)
    out = stream.messages
    out.sort(key=lambda m: m.t_ns)  # stable: at one time, in the order made
    return list(topics.values()), out, left_out


def _static(recording: Recording, make: _Make, add: Any) -> None:
    ns = stamp_ns(0.0)
    camera = recording.config.camera
    frames = recording.kept_frames()
    x0, y0, theta0 = frames[0].pose if frames else (0.0, 0.0, 0.0)
    add(
        ns,
        Topic("/tf_static", "tf2_msgs/msg/TFMessage", True),
        make.tf(
            make.transform(make.header(ns, MAP), ODOM, x0, y0, theta0),  # where the robot started: no drift
            make.transform(make.header(ns, BASE), CAMERA, camera.ahead, 0.0, 0.0),
        ),
    )
    add(
        ns,
        Topic("/mailsim/map", "visualization_msgs/msg/MarkerArray", True),
        make.markers(markers.map_markers(recording.world, make.header_dict(ns, MAP))),
    )


def _frames(recording: Recording, make: _Make, stream: _Stream) -> None:
    ros2, own = make.ros2, not recording.speaks_ros
    camera, dt = recording.config.camera, recording.dt
    frames = recording.kept_frames()
    if not frames:
        return
    clock = Topic("/clock", "rosgraph_msgs/msg/Clock")
    tf = Topic("/tf", "tf2_msgs/msg/TFMessage")
    odom = Topic("/odom", "nav_msgs/msg/Odometry")
    truth = Topic("/mailsim/ground_truth", "geometry_msgs/msg/PoseStamped")
    view = Topic("/mailsim/camera_view", "visualization_msgs/msg/MarkerArray")
    cmd_vel = Topic("/cmd_vel", "geometry_msgs/msg/TwistStamped" if ros2 else "geometry_msgs/msg/Twist")
    rgb_topic = Topic("/mean_img_rgb", "std_msgs/msg/Float64MultiArray")
    line_topic = Topic("/line_idx", "std_msgs/msg/UInt32")
    for topic in [clock, tf, odom, truth, view, *([cmd_vel, rgb_topic, line_topic] if own else [])]:
        stream.topics.setdefault(topic.name, topic)  # as their messages at the first frame would add them
    trail_topic = Topic("/mailsim/trail", "visualization_msgs/msg/MarkerArray")
    pack = _FramePackers(make, camera)
    put, M = stream.messages.extend, Message
    trail: list[Pose] = []
    points = bytearray()
    point = pack.point
    next_trail = 0.0
    start = frames[0].pose
    cos0, sin0 = math.cos(start.theta), math.sin(start.theta)
    sin, cos = math.sin, math.cos
    alpha = markers.VIEW_ALPHA
    for frame in frames:
        t, p = frame.t, frame.pose
        ns = stamp_ns(t)
        stamp = divmod(ns, 1_000_000_000)
        v, w = _driven(frame, dt)
        dx, dy = p.x - start.x, p.y - start.y  # the wheels' odometry: the pose from where the robot started
        x, y = cos0 * dx + sin0 * dy, cos0 * dy - sin0 * dx
        h = math.remainder(p.theta - start.theta, math.tau) / 2
        in_odom = (x, y, 0.0, 0.0, 0.0, sin(h), cos(h))
        h = p.theta / 2
        rgb = frame.reading.rgb
        r, g, b = rgb
        tint = (min(max(r / 255.0, 0.0), 1.0), min(max(g / 255.0, 0.0), 1.0), min(max(b / 255.0, 0.0), 1.0), alpha)
        put((
            M(ns, clock.name, pack.clock.pack(stamp)),
            M(ns, tf.name, pack.tf.pack(stamp, in_odom)),
            M(ns, odom.name, pack.odom.pack(stamp, in_odom, (v, 0.0, 0.0, 0.0, 0.0, w))),
            M(ns, truth.name, pack.truth.pack(stamp, (p.x, p.y, 0.0, 0.0, 0.0, sin(h), cos(h)))),
            M(ns, view.name, pack.view.pack(stamp, tint)),
        ))  # fmt: skip
        if own:
            cv, cw = frame.action[:2] if frame.action is not None else (0.0, 0.0)
            linear, angular = (cv, 0.0, 0.0), (0.0, 0.0, cw)
            command = pack.cmd_vel.pack(stamp, linear + angular) if ros2 else pack.cmd_vel.pack(linear, angular)
            put((
                M(ns, cmd_vel.name, command),
                M(ns, rgb_topic.name, pack.rgb.pack(pack.rgb_item.pack(r, g, b))),
                M(ns, line_topic.name, pack.line.pack((int(frame.reading.line_idx),))),
            ))  # fmt: skip
        if not trail or math.hypot(p.x - trail[-1].x, p.y - trail[-1].y) >= markers.TRAIL_SPACING:
            trail.append(p)
            points += point.pack(p.x, p.y, markers.TRAIL_HEIGHT)
        if t >= next_trail - 1e-9 and len(trail) > 1:
            now = points if trail[-1] is p else points + point.pack(p.x, p.y, markers.TRAIL_HEIGHT)
            stream.add(ns, trail_topic, pack.trail.pack(stamp, now))
            next_trail = t + TRAIL_PERIOD


class _FramePackers:
    """The frame topics' messages, packed into their bytes (:mod:`~mailsim.record.wire`) from samples made as
    the other messages are; each varying field's values in its message's order (a pose: position, then
    orientation)."""

    def __init__(self, make: _Make, camera: Any) -> None:
        store, ros2 = make.store, make.ros2
        types: dict[str, Any] = make.types
        zero, origin, still = make.header(0, ODOM), Pose(0.0, 0.0, 0.0), make.twist(0.0, 0.0)
        self.clock = Packer(store, "rosgraph_msgs/msg/Clock", types["rosgraph_msgs/msg/Clock"](zero.stamp), ["clock"])
        self.tf = Packer(
            store,
            "tf2_msgs/msg/TFMessage",
            make.tf(make.transform(zero, BASE, 0.0, 0.0, 0.0)),
            ["transforms.0.header.stamp", "transforms.0.transform"],
        )
        PoseCov, TwistCov = (
            types["geometry_msgs/msg/PoseWithCovariance"],
            types["geometry_msgs/msg/TwistWithCovariance"],
        )
        odometry = types["nav_msgs/msg/Odometry"](
            zero, BASE, PoseCov(make.pose(origin), make.zeros), TwistCov(still, make.zeros)
        )
        self.odom = Packer(store, "nav_msgs/msg/Odometry", odometry, ["header.stamp", "pose.pose", "twist.twist"])
        truth = types["geometry_msgs/msg/PoseStamped"](make.header(0, MAP), make.pose(origin))
        self.truth = Packer(store, "geometry_msgs/msg/PoseStamped", truth, ["header.stamp", "pose"])
        in_camera, in_map = make.header_dict(0, CAMERA), make.header_dict(0, MAP)
        view = markers.camera_view(in_camera, camera.length, camera.width, (0, 0, 0))
        self.view = Packer(
            store,
            "visualization_msgs/msg/MarkerArray",
            make.markers(view),
            ["markers.0.header.stamp", "markers.0.color"],
        )
        trail = markers.trail(in_map, [origin])
        self.trail = Packer(
            store,
            "visualization_msgs/msg/MarkerArray",
            make.markers(trail),
            ["markers.0.header.stamp", "markers.0.points"],
        )
        points = self.trail.fields[1]
        assert isinstance(points, Sequence)
        self.point = points.item
        """a trail's point: x, y, z"""
        if ros2:
            command = types["geometry_msgs/msg/TwistStamped"](make.header(0, BASE), still)
            self.cmd_vel = Packer(store, "geometry_msgs/msg/TwistStamped", command, ["header.stamp", "twist"])
        else:
            self.cmd_vel = Packer(store, "geometry_msgs/msg/Twist", still, ["linear", "angular"])
        rgb = make.store.build("std_msgs/msg/Float64MultiArray", {"data": [0.0, 0.0, 0.0]})
        self.rgb = Packer(store, "std_msgs/msg/Float64MultiArray", rgb, ["data"])
        self.rgb_item = struct.Struct("<3d")
        """the mean colour's three items at once"""
        self.line = Packer(store, "std_msgs/msg/UInt32", types["std_msgs/msg/UInt32"](0), ["data"])


def _driven(frame: Frame, dt: float) -> tuple[float, float]:
    """The velocity the robot drove over the step that ended at ``frame``: (m/s forward, rad/s)."""
    if frame.step == 0:
        return 0.0, 0.0
    a, b = frame.before, frame.pose
    turn = math.remainder(b.theta - a.theta, math.tau)
    mid = a.theta + turn / 2
    return ((b.x - a.x) * math.cos(mid) + (b.y - a.y) * math.sin(mid)) / dt, turn / dt


def _events(recording: Recording, make: _Make, add: Any) -> None:
    events = Topic("/mailsim/events", "std_msgs/msg/String")
    belief = Topic("/mailsim/belief", "std_msgs/msg/Float64MultiArray")
    state = Topic("/mailsim/state", "std_msgs/msg/String")
    rosout = Topic("/rosout", "rcl_interfaces/msg/Log" if make.ros2 else "rosgraph_msgs/msg/Log")
    flags = Topic("/mailsim/deliveries", "visualization_msgs/msg/MarkerArray")
    delivered: list[tuple[Pose, int, bool]] = []
    line_of = recording.log_line
    for kept in recording.events:
        event, t = kept.event, kept.t
        ns = stamp_ns(t)
        add(ns, events, make.string(kept.text))
        if event is None:  # the crash
            add(ns, rosout, make.log(ns, "mailsim", "FATAL", json.loads(kept.text)["error"]))
            continue
        data = event.data
        if event.kind is EventKind.MEASURED:
            add(ns, belief, make.array(data["belief"], "office"))
        elif event.kind is EventKind.STATE:
            add(ns, state, make.string(data["state"]))
        elif event.kind is EventKind.DELIVERED:
            delivered.append((kept.pose, data["target"], bool(data["correct"])))
            add(ns, flags, make.markers(markers.delivery_flags(make.header_dict(ns, MAP), delivered)))
        if event.kind is EventKind.LOG:
            printed = data["level"] in PRINTED
            level = PRINTED.get(data["level"], data["level"])
            level = level if level in ROS2_LEVELS else "INFO"
            text = _CONSOLE.sub("", data["text"], count=1) if not printed else data["text"]
            add(ns, rosout, make.log(ns, data["node"], level, text, f"<{data['level']}>" if printed else ""))
        elif line_of is not None and (line := line_of(event)) is not None:
            add(
                ns,
                rosout,
                make.log(ns, "mailsim", "WARN" if event.kind is EventKind.LINE_LOST else "INFO", _bare(line)),
            )


def _bare(line: str) -> str:
    """A log line without its time (``/rosout`` has its own stamp): ``[  6.58 s] colour detected`` -> ``colour
    detected``."""
    return re.sub(r"^\[\s*[0-9.]+ s\] ", "", line, count=1)
