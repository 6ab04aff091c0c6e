"""The ROS bridge: a rospy node file, unmodified, as a mailsim controller (``--controller ros:NODE.py``).

- :mod:`~mailsim.ros.bridge`: :class:`~mailsim.ros.bridge.RosNodes`, the controller, and the ``ros:``
  scheme it is registered under.
- :mod:`~mailsim.ros.launch`: the node processes a command line's targets name (node files, packages'
  executables), resolved in one place.
- :mod:`~mailsim.ros.package`: ament_python packages and their executables, read without running them, and the
  packages of a workspace.
- :mod:`~mailsim.ros.process`: a node's child process, its terminal and its pipes.
- :mod:`~mailsim.ros.topics`: the camera topics in each year's message types, and ``cmd_vel``.
- :mod:`~mailsim.ros.manoeuvre`: recognising a delivery from the robot's motion.
- ``sim/``: the simulated ``rospy``, ``std_msgs``, ``geometry_msgs`` and ``roslib`` a node imports,
  put on the node's ``sys.path`` only.
"""
