"""The simulated ROS a node's process imports: the runtime (``_mailsim_ros``) and a client library's packages.

- ``_mailsim_ros/``: the runtime every node's process runs on, whatever its client library: the scheduler
  and the simulated clock, the process's part of the ROS graph, the node's world, the protocol spoken with
  mailsim (which mailsim imports too, as :mod:`mailsim.ros.sim._mailsim_ros.protocol`).
- ``ros1/``: ``rospy``, ``std_msgs``, ``geometry_msgs`` and ``roslib`` of ROS 1, as genpy makes messages.
- ``ros2/``: ``rclpy`` of ROS 2 Jazzy and the message packages its nodes use, as rosidl makes messages.

These directories are put on a node's ``sys.path`` by mailsim's ROS bridge (:data:`PATH` and the client
library's own) and on no one else's: they are never installed as top-level packages, so they cannot shadow
a real ROS. Everything in them is plain Python 3.8+ with the standard library only, so that an older
interpreter (``--python``) imports it.
"""

from pathlib import Path

PATH = Path(__file__).resolve().parent
"""The directory of the runtime, first on every node's ``sys.path``."""

CLIENTS = {"rospy": PATH / "ros1", "rclpy": PATH / "ros2"}
"""Each simulated client library's directory, by the module a node imports it as."""
