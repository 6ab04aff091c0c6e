from _mailsim_ros.idl import define

Time = define("builtin_interfaces/msg/Time", [("sec", "int32"), ("nanosec", "uint32")])
Duration = define("builtin_interfaces/msg/Duration", [("sec", "int32"), ("nanosec", "uint32")])
