"""builtin_interfaces.msg: every message of ROS 2 Jazzy's builtin_interfaces (Time and Duration), each class made
from the definitions table when the node first uses it, as rosidl_generator_py makes it."""

from _mailsim_ros.idl import package as _package

__getattr__, __dir__ = _package(__name__, globals())
