"""std_msgs.msg: every message of ROS 1's std_msgs (the scalars, String, Bool, Empty, Header, ColorRGBA, Time,
Duration and the multi-arrays), each class made from the definitions table when the node first uses it."""

from _mailsim_ros.message import package as _package

__getattr__, __dir__ = _package(__name__, globals())
