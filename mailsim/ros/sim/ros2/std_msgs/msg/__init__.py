import builtin_interfaces.msg  # noqa
from _mailsim_ros.idl import define

String = define("std_msgs/msg/String", [("data", "string")])
UInt32 = define("std_msgs/msg/UInt32", [("data", "uint32")])
Int32 = define("std_msgs/msg/Int32", [("data", "int32")])
Float64 = define("std_msgs/msg/Float64", [("data", "float64")])
Header = define("std_msgs/msg/Header", [("stamp", "builtin_interfaces/msg/Time"), ("frame_id", "string")])
MultiArrayDimension = define(
    "std_msgs/msg/MultiArrayDimension", [("label", "string"), ("size", "uint32"), ("stride", "uint32")]
)
MultiArrayLayout = define(
    "std_msgs/msg/MultiArrayLayout", [("dim", "std_msgs/msg/MultiArrayDimension[]"), ("data_offset", "uint32")]
)
Float64MultiArray = define(
    "std_msgs/msg/Float64MultiArray", [("layout", "std_msgs/msg/MultiArrayLayout"), ("data", "float64[]")]
)
