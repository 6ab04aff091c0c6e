"""The mail delivery: the localizer and the driver.

    ros2 launch mail_delivery delivery.launch.py
    mailsim ros examples/ros2/mail_delivery/launch/delivery.launch.py --map galbraith --deliver 7 9 0

The localizer reads the map from config/galbraith.yaml and the camera's mean colour as its own ``colour``; the
driver's ``targets`` parameter, which mailsim gives every node that declares it, names the offices to deliver
to (on the robot, its default, or ``ros2 param set /driver targets "[3]"`` before it starts driving).
"""

from launch import LaunchDescription
from launch.substitutions import PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare


def generate_launch_description():
    return LaunchDescription([
        Node(
            package="mail_delivery",
            executable="localizer",
            name="localizer",
            parameters=[PathJoinSubstitution([FindPackageShare("mail_delivery"), "config", "galbraith.yaml"])],
            remappings=[("colour", "mean_img_rgb")],
            output="screen",
        ),
        Node(
            package="mail_delivery",
            executable="driver",
            name="driver",
            parameters=[{"speed": 0.1}],
            output="screen",
        ),
    ])  # fmt: skip
