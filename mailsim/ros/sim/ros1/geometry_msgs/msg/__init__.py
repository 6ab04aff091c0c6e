"""geometry_msgs.msg: every message of ROS 1's geometry_msgs (the points, vectors, poses, twists,
accelerations, wrenches, inertias and transforms, stamped and with covariance, polygons and pose arrays), each
class made from the definitions table when the node first uses it."""

from _mailsim_ros.message import package as _package

__getattr__, __dir__ = _package(__name__, globals())
