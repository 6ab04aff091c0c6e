"""What the simulated ROS 1 is, for the runtime: which packages it has, and what to say of those it has not."""

CAMERA = (
    "mailsim publishes the camera as camera_rgb / mean_img_rgb / color_rgb (String or a *MultiArray) and "
    "line_idx (String or an integer), and drives the robot from cmd_vel (Twist)"
)

SIMULATED = "rospy, std_msgs.msg, geometry_msgs.msg and roslib"

PACKAGES = ("rospy", "std_msgs", "geometry_msgs", "roslib")

INSTEAD = {
    "sensor_msgs": "no camera images are simulated; " + CAMERA,
    "cv_bridge": "no camera images are simulated; " + CAMERA,
    "image_transport": "no camera images are simulated; " + CAMERA,
    "actionlib": "actions are not simulated; publish and subscribe to topics instead",
    "rosservice": "services are not simulated; publish and subscribe to topics instead",
    "std_srvs": "services are not simulated; publish and subscribe to topics instead",
    "tf": "no transforms are simulated; " + CAMERA,
    "tf2_ros": "no transforms are simulated; " + CAMERA,
    "nav_msgs": "no odometry or maps are simulated; " + CAMERA,
}
"""What to say of a ROS package mailsim does not simulate, by its name."""

ROS_PACKAGES = {
    "actionlib_msgs", "diagnostic_msgs", "dynamic_reconfigure", "gazebo_msgs", "genpy", "message_filters",
    "rosbag", "rosgraph", "rosgraph_msgs", "rosnode", "rosparam", "rospkg", "rostopic", "tf2_msgs",
    "tf_conversions", "trajectory_msgs", "turtlesim", "visualization_msgs",
}  # fmt: skip
"""ROS 1 Python packages that exist in a ROS install and not here."""

MODULE_INSTEAD = {
    "srv": "services are not simulated; publish and subscribe to topics instead",
    "service": "services are not simulated; publish and subscribe to topics instead",
    "numpy_msg": "no camera images are simulated; " + CAMERA,
}
"""What to use instead of a module of a simulated package that mailsim does not have, by its name."""
