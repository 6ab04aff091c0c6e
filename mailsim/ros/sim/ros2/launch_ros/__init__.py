"""launch_ros, simulated by mailsim: ROS nodes in a launch file (``launch_ros.actions.Node``), recorded for mailsim to
start as ``ros2 launch`` starts them. Plain Python (3.8 and later), standard library only."""

from . import actions, parameter_descriptions, substitutions, utilities

__all__ = ["actions", "parameter_descriptions", "substitutions", "utilities"]
