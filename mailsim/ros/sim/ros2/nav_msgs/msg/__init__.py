"""nav_msgs.msg: every message of ROS 2 Jazzy's nav_msgs (Odometry, Path, OccupancyGrid, MapMetaData and GridCells),
each class made from the definitions table when the node first uses it, as rosidl_generator_py makes it."""

from _mailsim_ros.idl import package as _package

__getattr__, __dir__ = _package(__name__, globals())
