"""What the simulated ROS 2 is, for the runtime: which packages it has, and what to say of those it has not."""

CAMERA = (
    "mailsim publishes the camera as mean_img_rgb / camera_rgb / color_rgb (std_msgs/Float64MultiArray, a "
    "String or another *MultiArray) and line_idx (std_msgs/UInt32 or another integer), and drives the robot "
    "from cmd_vel (geometry_msgs/TwistStamped)"
)

SIMULATED = (
    "rclpy, std_msgs, geometry_msgs, builtin_interfaces, nav_msgs, sensor_msgs, rosgraph_msgs, rcl_interfaces, "
    "visualization_msgs, tf2_msgs, launch, launch_ros and ament_index_python"
)

PACKAGES = (
    "rclpy", "std_msgs", "geometry_msgs", "builtin_interfaces", "nav_msgs", "sensor_msgs", "rosgraph_msgs",
    "rcl_interfaces", "visualization_msgs", "tf2_msgs", "launch", "launch_ros", "ament_index_python",
)  # fmt: skip

_SERVICES = "services are not simulated; publish and subscribe to topics instead"

INSTEAD = {
    "cv_bridge": "no camera images are simulated; " + CAMERA,
    "image_transport": "no camera images are simulated; " + CAMERA,
    "std_srvs": _SERVICES,
    "example_interfaces": _SERVICES,
    "tf2_ros": "no transforms are simulated; " + CAMERA,
    "tf_transformations": "no transforms are simulated; " + CAMERA,
    "nav2_simple_commander": "Nav2 is not simulated; " + CAMERA,
    "action_msgs": "actions are not simulated; publish and subscribe to topics instead",
}
"""What to say of a ROS 2 package mailsim does not simulate, by its name."""

ROS_PACKAGES = {
    "ament_index_cpp", "diagnostic_msgs", "gazebo_msgs", "lifecycle_msgs", "message_filters", "rclpy_message_converter",
    "ros2cli", "ros2topic", "rosbag2_py", "rosidl_runtime_py", "shape_msgs", "statistics_msgs", "stereo_msgs",
    "trajectory_msgs", "turtlesim", "unique_identifier_msgs", "rmw", "rcl", "turtlebot3_msgs",
}  # fmt: skip
"""ROS 2 Python packages that exist in a ROS install and not here."""

MODULE_INSTEAD = {
    "srv": _SERVICES,
    "action": "actions are not simulated; publish and subscribe to topics instead",
    "lifecycle": "lifecycle nodes are not simulated; use rclpy.node.Node",
    "event_handlers": "a launch file's events and their handlers are not simulated: mailsim starts every node as the "
    "launch begins",
    "events": "a launch file's events are not simulated: mailsim starts every node as the launch begins",
    "frontend": "mailsim reads Python launch files",
}
"""What to use instead of a module of a simulated package that mailsim does not have, by its name."""
