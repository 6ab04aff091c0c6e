"""geometry_msgs.msg: Twist, TwistStamped, Vector3, Point, Quaternion, Pose, Pose2D, PoseStamped."""

import std_msgs.msg  # noqa: F401  (declares std_msgs/Header, which the stamped messages hold)
from _mailsim_ros.message import message as _message
from _mailsim_ros.unsupported import unsupported as _unsupported

_M = __name__
_XYZ = [("x", "float64"), ("y", "float64"), ("z", "float64")]

Vector3 = _message("geometry_msgs/Vector3", _XYZ, _M)
Point = _message("geometry_msgs/Point", _XYZ, _M)
Quaternion = _message("geometry_msgs/Quaternion", [*_XYZ, ("w", "float64")], _M)
Twist = _message("geometry_msgs/Twist", [("linear", "geometry_msgs/Vector3"), ("angular", "geometry_msgs/Vector3")], _M)
TwistStamped = _message(
    "geometry_msgs/TwistStamped", [("header", "std_msgs/Header"), ("twist", "geometry_msgs/Twist")], _M
)
Pose = _message(
    "geometry_msgs/Pose", [("position", "geometry_msgs/Point"), ("orientation", "geometry_msgs/Quaternion")], _M
)
Pose2D = _message("geometry_msgs/Pose2D", [("x", "float64"), ("y", "float64"), ("theta", "float64")], _M)
PoseStamped = _message("geometry_msgs/PoseStamped", [("header", "std_msgs/Header"), ("pose", "geometry_msgs/Pose")], _M)


def __getattr__(name):
    if name.startswith("__"):
        raise AttributeError(name)
    _unsupported(f"geometry_msgs.msg.{name}")
