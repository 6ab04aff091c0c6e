import std_msgs.msg  # noqa
from _mailsim_ros.idl import define

Vector3 = define("geometry_msgs/msg/Vector3", [("x", "float64"), ("y", "float64"), ("z", "float64")])
Twist = define(
    "geometry_msgs/msg/Twist", [("linear", "geometry_msgs/msg/Vector3"), ("angular", "geometry_msgs/msg/Vector3")]
)
TwistStamped = define(
    "geometry_msgs/msg/TwistStamped", [("header", "std_msgs/msg/Header"), ("twist", "geometry_msgs/msg/Twist")]
)
