"""geometry_msgs.msg: every message of ROS 1's geometry_msgs but Inertia: the points, vectors, poses, twists,
accelerations, wrenches and transforms, stamped and with covariance, polygons and pose arrays."""

import std_msgs.msg  # noqa: F401  (declares std_msgs/Header, which the stamped messages hold)
from _mailsim_ros.message import message as _message
from _mailsim_ros.unsupported import missing as _missing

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
Point32 = _message("geometry_msgs/Point32", [("x", "float32"), ("y", "float32"), ("z", "float32")], _M)
Polygon = _message("geometry_msgs/Polygon", [("points", "geometry_msgs/Point32[]")], _M)
PoseArray = _message("geometry_msgs/PoseArray", [("header", "std_msgs/Header"), ("poses", "geometry_msgs/Pose[]")], _M)
Accel = _message("geometry_msgs/Accel", [("linear", "geometry_msgs/Vector3"), ("angular", "geometry_msgs/Vector3")], _M)
Wrench = _message("geometry_msgs/Wrench", [("force", "geometry_msgs/Vector3"), ("torque", "geometry_msgs/Vector3")], _M)
Transform = _message(
    "geometry_msgs/Transform", [("translation", "geometry_msgs/Vector3"), ("rotation", "geometry_msgs/Quaternion")], _M
)
TransformStamped = _message(
    "geometry_msgs/TransformStamped",
    [("header", "std_msgs/Header"), ("child_frame_id", "string"), ("transform", "geometry_msgs/Transform")],
    _M,
)
PoseWithCovariance = _message(
    "geometry_msgs/PoseWithCovariance", [("pose", "geometry_msgs/Pose"), ("covariance", "float64[36]")], _M
)
TwistWithCovariance = _message(
    "geometry_msgs/TwistWithCovariance", [("twist", "geometry_msgs/Twist"), ("covariance", "float64[36]")], _M
)
AccelWithCovariance = _message(
    "geometry_msgs/AccelWithCovariance", [("accel", "geometry_msgs/Accel"), ("covariance", "float64[36]")], _M
)


def _stamped(name, field, inner):
    return _message(f"geometry_msgs/{name}", [("header", "std_msgs/Header"), (field, f"geometry_msgs/{inner}")], _M)


PointStamped = _stamped("PointStamped", "point", "Point")
Vector3Stamped = _stamped("Vector3Stamped", "vector", "Vector3")
QuaternionStamped = _stamped("QuaternionStamped", "quaternion", "Quaternion")
PolygonStamped = _stamped("PolygonStamped", "polygon", "Polygon")
AccelStamped = _stamped("AccelStamped", "accel", "Accel")
WrenchStamped = _stamped("WrenchStamped", "wrench", "Wrench")
PoseWithCovarianceStamped = _stamped("PoseWithCovarianceStamped", "pose", "PoseWithCovariance")
TwistWithCovarianceStamped = _stamped("TwistWithCovarianceStamped", "twist", "TwistWithCovariance")
AccelWithCovarianceStamped = _stamped("AccelWithCovarianceStamped", "accel", "AccelWithCovariance")


def __getattr__(name):
    if name.startswith("__"):
        raise AttributeError(name)
    _missing("geometry_msgs.msg", name, globals())
