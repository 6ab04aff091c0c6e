"""The topics mailsim publishes and reads, in the forms the course's nodes used from year to year.

| node subscribes | payload |
|---|---|
| ``camera_rgb``, ``mean_img_rgb`` or ``color_rgb`` as ``String`` | ``'r:{r}, g:{g}, b:{b}'`` |
| the same names as ``Float64MultiArray`` / ``Float32MultiArray`` | ``data = [r, g, b]`` |
| the same names as an integer ``*MultiArray`` | ``data = [round(r), round(g), round(b)]`` |
| ``line_idx`` as ``String`` | ``str(idx)`` |
| ``line_idx`` as an integer scalar or ``Float32`` / ``Float64`` | ``idx`` |

Messages are in the simulated client libraries' wire form: JSON-ready dicts tagged with their type (``_t``), named
as the subscriber's client library names it (``std_msgs/String`` in ROS 1, ``std_msgs/msg/String`` in ROS 2).

>>> from mailsim.messages import CameraReading
>>> camera_message("/camera_rgb", "std_msgs/String", CameraReading((223.5, 223.5, 0.25), 320))
{'_t': 'std_msgs/String', 'data': 'r:223.5, g:223.5, b:0.25'}
>>> camera_message("/line_idx", "std_msgs/UInt32", CameraReading((0.0, 0.0, 0.0), 320))
{'_t': 'std_msgs/UInt32', 'data': 320}
>>> camera_message("/mean_img_rgb", "std_msgs/msg/Float64MultiArray", CameraReading((1.0, 2.0, 3.0), 0))["layout"]
{'_t': 'std_msgs/msg/MultiArrayLayout', 'dim': [], 'data_offset': 0}
"""

from __future__ import annotations

import math
from typing import Any

from mailsim.messages import CameraReading, Odometry

__all__ = [
    "CLOCK",
    "CLOCK_TYPE",
    "CMD_VEL",
    "COLOUR_TOPICS",
    "LINE_TOPIC",
    "ODOM",
    "ODOMETRY",
    "OFFERED",
    "ROBOT",
    "TWIST",
    "TWIST_STAMPED",
    "base_type",
    "camera_message",
    "camera_types",
    "clock_message",
    "odometry_message",
    "velocity",
]

COLOUR_TOPICS = ("/camera_rgb", "/mean_img_rgb", "/color_rgb")
LINE_TOPIC = "/line_idx"
CMD_VEL = "/cmd_vel"
ODOM = "/odom"
CLOCK = "/clock"
OFFERED = (*COLOUR_TOPICS, LINE_TOPIC)
"""The camera's topics, which mailsim publishes at each frame."""
ROBOT = (ODOM, CLOCK)
"""The robot's other topics, which mailsim publishes at each frame to a ROS 2 node that subscribes to them."""
ODOMETRY = "nav_msgs/msg/Odometry"
CLOCK_TYPE = "rosgraph_msgs/msg/Clock"

_INTS = ("Int8", "Int16", "Int32", "Int64", "UInt8", "UInt16", "UInt32", "UInt64")
FLOAT_ARRAYS = frozenset({"std_msgs/Float64MultiArray", "std_msgs/Float32MultiArray"})
INT_ARRAYS = frozenset({f"std_msgs/{n}MultiArray" for n in (*_INTS, "Byte")})
INT_SCALARS = frozenset({f"std_msgs/{n}" for n in _INTS})
FLOAT_SCALARS = frozenset({"std_msgs/Float32", "std_msgs/Float64"})
STRING = "std_msgs/String"
TWIST, TWIST_STAMPED = "geometry_msgs/Twist", "geometry_msgs/TwistStamped"
TWISTS = frozenset({TWIST, TWIST_STAMPED})


def base_type(type_name: str) -> str:
    """A message type's name as ROS 1 writes it: ``std_msgs/msg/String`` -> ``std_msgs/String``.

    >>> base_type("geometry_msgs/msg/TwistStamped"), base_type("std_msgs/String")
    ('geometry_msgs/TwistStamped', 'std_msgs/String')
    """
    base = _BASES.get(type_name)
    if base is None:  # a name seen first: the few a run has are kept, so that each frame's messages look theirs up
        package, _, name = type_name.rpartition("/")
        base = _BASES[type_name] = f"{package.removesuffix('/msg')}/{name}"
    return base


_BASES: dict[str, str] = {}


def _layout(type_name: str) -> dict[str, Any]:
    """An empty ``MultiArrayLayout``, named as ``type_name``'s client library names types."""
    name = "std_msgs/msg/MultiArrayLayout" if "/msg/" in type_name else "std_msgs/MultiArrayLayout"
    return {"_t": name, "dim": [], "data_offset": 0}


def camera_types(topic: str) -> str:
    """The message types mailsim publishes ``topic`` in, as a phrase for a message."""
    if topic == LINE_TOPIC:
        return "String, an integer (UInt32, Int32, Int16, ...) or Float64"
    return "String, Float64MultiArray / Float32MultiArray or an integer MultiArray (UInt32MultiArray, ...)"


def camera_message(topic: str, type_name: str, reading: CameraReading) -> dict[str, Any] | None:
    """The message for ``topic`` subscribed as ``type_name``, or None when mailsim has no such form."""
    base = base_type(type_name)
    if topic == LINE_TOPIC:
        idx = int(reading.line_idx)
        if base == STRING:
            return {"_t": type_name, "data": str(idx)}
        if base in INT_SCALARS:
            return {"_t": type_name, "data": idx}
        if base in FLOAT_SCALARS:
            return {"_t": type_name, "data": float(idx)}
        return None
    r, g, b = map(float, reading.rgb)
    if base == STRING:
        return {"_t": type_name, "data": f"r:{r}, g:{g}, b:{b}"}
    if base in FLOAT_ARRAYS:
        return {"_t": type_name, "layout": _layout(type_name), "data": [r, g, b]}
    if base in INT_ARRAYS:
        return {"_t": type_name, "layout": _layout(type_name), "data": [round(r), round(g), round(b)]}
    return None


def _stamp(ns: int) -> dict[str, Any]:
    return {"_t": "builtin_interfaces/msg/Time", "sec": ns // 1_000_000_000, "nanosec": ns % 1_000_000_000}


def _vector(x: float, y: float, z: float) -> dict[str, Any]:
    return {"_t": "geometry_msgs/msg/Vector3", "x": x, "y": y, "z": z}


def odometry_message(stamp_ns: int, odometry: Odometry) -> dict[str, Any]:
    """The ROS 2 ``nav_msgs/msg/Odometry`` the TurtleBot3 publishes for ``odometry``, stamped ``stamp_ns``: the
    pose in ``odom`` (where the robot started), the velocity in ``base_footprint``, no covariance.

    >>> msg = odometry_message(1_600_000_001_500_000_000, Odometry(1.0, 0.0, 0.0, 0.1, 0.0))
    >>> msg["header"]["stamp"], msg["pose"]["pose"]["position"]["x"], msg["twist"]["twist"]["linear"]["x"]
    ({'_t': 'builtin_interfaces/msg/Time', 'sec': 1600000001, 'nanosec': 500000000}, 1.0, 0.1)
    """
    x, y, theta, v, w = odometry
    half = 0.5 * theta
    pose = {
        "_t": "geometry_msgs/msg/Pose",
        "position": {"_t": "geometry_msgs/msg/Point", "x": x, "y": y, "z": 0.0},
        "orientation": {
            "_t": "geometry_msgs/msg/Quaternion",
            "x": 0.0,
            "y": 0.0,
            "z": math.sin(half),
            "w": math.cos(half),
        },
    }
    twist = {"_t": "geometry_msgs/msg/Twist", "linear": _vector(v, 0.0, 0.0), "angular": _vector(0.0, 0.0, w)}
    return {
        "_t": ODOMETRY,
        "header": {"_t": "std_msgs/msg/Header", "stamp": _stamp(stamp_ns), "frame_id": "odom"},
        "child_frame_id": "base_footprint",
        "pose": {"_t": "geometry_msgs/msg/PoseWithCovariance", "pose": pose, "covariance": [0.0] * 36},
        "twist": {"_t": "geometry_msgs/msg/TwistWithCovariance", "twist": twist, "covariance": [0.0] * 36},
    }


def clock_message(stamp_ns: int) -> dict[str, Any]:
    """The ROS 2 ``rosgraph_msgs/msg/Clock`` reading ``stamp_ns``."""
    return {"_t": CLOCK_TYPE, "clock": _stamp(stamp_ns)}


def velocity(msg: dict[str, Any]) -> tuple[float, float, bool]:
    """``(linear.x, angular.z, others)`` of a Twist or TwistStamped; ``others`` says another component
    is non-zero (mailsim's robot drives on the plane and ignores them)."""
    twist = msg["twist"] if base_type(msg["_t"]) == TWIST_STAMPED else msg
    linear, angular = twist["linear"], twist["angular"]
    v, w = float(linear["x"]), float(angular["z"])
    others = any(float(c) != 0.0 for c in (linear["y"], linear["z"], angular["x"], angular["y"]))
    return v, w, others
