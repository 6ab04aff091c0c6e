"""The simulated ROS 1 Python API a node imports: ``rospy``, ``std_msgs``, ``geometry_msgs``, ``roslib``.

This directory is put on a node's ``sys.path`` by mailsim's ROS bridge and on no one else's: it is
never installed as top-level packages, so it cannot shadow a real ROS. Everything in it is plain
Python 3.8+ with the standard library only, so that an older interpreter (``--python``) imports it.
"""

from pathlib import Path

PATH = Path(__file__).resolve().parent
"""The directory to put on a node's ``sys.path``."""
