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

from typing import Any

from mailsim.messages import CameraReading

__all__ = [
    "CMD_VEL",
    "COLOUR_TOPICS",
    "LINE_TOPIC",
    "OFFERED",
    "TWIST",
    "TWIST_STAMPED",
    "base_type",
    "camera_message",
    "camera_types",
    "velocity",
]

COLOUR_TOPICS = ("/camera_rgb", "/mean_img_rgb", "/color_rgb")
LINE_TOPIC = "/line_idx"
CMD_VEL = "/cmd_vel"
OFFERED = (*COLOUR_TOPICS, LINE_TOPIC)
"""Every topic mailsim publishes."""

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
    package, _, name = type_name.rpartition("/")
    return f"{package.removesuffix('/msg')}/{name}"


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
    r, g, b = (float(c) for c in reading.rgb)
    if base == STRING:
        return {"_t": type_name, "data": f"r:{r}, g:{g}, b:{b}"}
    if base in FLOAT_ARRAYS:
        return {"_t": type_name, "layout": _layout(type_name), "data": [r, g, b]}
    if base in INT_ARRAYS:
        return {"_t": type_name, "layout": _layout(type_name), "data": [round(r), round(g), round(b)]}
    return None


def velocity(msg: dict[str, Any]) -> tuple[float, float, bool]:
    """``(linear.x, angular.z, others)`` of a Twist or TwistStamped; ``others`` says another component
    is non-zero (mailsim's robot drives on the plane and ignores them)."""
    twist = msg["twist"] if base_type(msg["_t"]) == TWIST_STAMPED else msg
    linear, angular = twist["linear"], twist["angular"]
    v, w = float(linear["x"]), float(angular["z"])
    others = any(float(c) != 0.0 for c in (linear["y"], linear["z"], angular["x"], angular["y"]))
    return v, w, others
