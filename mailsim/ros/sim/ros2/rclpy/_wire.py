"""The ROS 2 messages as the runtime carries them: a class's type name, and a message to and from the wire."""

from _mailsim_ros.idl import from_wire, is_message_class, to_wire, type_name

__all__ = ["from_wire", "is_message_class", "to_wire", "type_name"]
