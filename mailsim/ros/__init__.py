"""The ROS bridge: a rospy node file, unmodified, as a mailsim controller (``--controller ros:NODE.py``).

- :mod:`~mailsim.ros.bridge`: :class:`~mailsim.ros.bridge.RosNodes`, the controller, and the ``ros:``
  scheme it is registered under.
- :mod:`~mailsim.ros.process`: a node's child process, its terminal and its pipes.
- :mod:`~mailsim.ros.topics`: the camera topics in each year's message types, and ``cmd_vel``.
- :mod:`~mailsim.ros.manoeuvre`: recognising a delivery from the robot's motion.
- ``sim/``: the simulated ``rospy``, ``std_msgs``, ``geometry_msgs`` and ``roslib`` a node imports,
  put on the node's ``sys.path`` only.
"""
