"""std_msgs.msg: the scalars, String, Bool, Empty, Header, ColorRGBA, Time, Duration and the multi-arrays."""

from _mailsim_ros.message import message as _message
from _mailsim_ros.unsupported import missing as _missing

_M = __name__

String = _message("std_msgs/String", [("data", "string")], _M)
Bool = _message("std_msgs/Bool", [("data", "bool")], _M)
Empty = _message("std_msgs/Empty", [], _M)
Char = _message("std_msgs/Char", [("data", "char")], _M)
Byte = _message("std_msgs/Byte", [("data", "byte")], _M)
Int8 = _message("std_msgs/Int8", [("data", "int8")], _M)
Int16 = _message("std_msgs/Int16", [("data", "int16")], _M)
Int32 = _message("std_msgs/Int32", [("data", "int32")], _M)
Int64 = _message("std_msgs/Int64", [("data", "int64")], _M)
UInt8 = _message("std_msgs/UInt8", [("data", "uint8")], _M)
UInt16 = _message("std_msgs/UInt16", [("data", "uint16")], _M)
UInt32 = _message("std_msgs/UInt32", [("data", "uint32")], _M)
UInt64 = _message("std_msgs/UInt64", [("data", "uint64")], _M)
Float32 = _message("std_msgs/Float32", [("data", "float32")], _M)
Float64 = _message("std_msgs/Float64", [("data", "float64")], _M)
Time = _message("std_msgs/Time", [("data", "time")], _M)
Duration = _message("std_msgs/Duration", [("data", "duration")], _M)
Header = _message("std_msgs/Header", [("seq", "uint32"), ("stamp", "time"), ("frame_id", "string")], _M)
ColorRGBA = _message("std_msgs/ColorRGBA", [("r", "float32"), ("g", "float32"), ("b", "float32"), ("a", "float32")], _M)
MultiArrayDimension = _message(
    "std_msgs/MultiArrayDimension", [("label", "string"), ("size", "uint32"), ("stride", "uint32")], _M
)
MultiArrayLayout = _message(
    "std_msgs/MultiArrayLayout", [("dim", "std_msgs/MultiArrayDimension[]"), ("data_offset", "uint32")], _M
)


def _array(name, element):
    return _message(f"std_msgs/{name}", [("layout", "std_msgs/MultiArrayLayout"), ("data", f"{element}[]")], _M)


ByteMultiArray = _array("ByteMultiArray", "byte")
Int8MultiArray = _array("Int8MultiArray", "int8")
Int16MultiArray = _array("Int16MultiArray", "int16")
Int32MultiArray = _array("Int32MultiArray", "int32")
Int64MultiArray = _array("Int64MultiArray", "int64")
UInt8MultiArray = _array("UInt8MultiArray", "uint8")
UInt16MultiArray = _array("UInt16MultiArray", "uint16")
UInt32MultiArray = _array("UInt32MultiArray", "uint32")
UInt64MultiArray = _array("UInt64MultiArray", "uint64")
Float32MultiArray = _array("Float32MultiArray", "float32")
Float64MultiArray = _array("Float64MultiArray", "float64")


def __getattr__(name):
    if name.startswith("__"):
        raise AttributeError(name)
    _missing("std_msgs.msg", name, globals())
