"""The mail delivery: the localizer and the driver.

    ros2 launch mail_delivery delivery.launch.py targets:=[7,9,0]
    mailsim ros examples/ros2/mail_delivery/launch/delivery.launch.py --map galbraith --deliver 7 9 0

The localizer reads the map from config/galbraith.yaml and the camera's mean colour as its own ``colour``; the
driver takes the offices to deliver to from the launch argument ``targets``.
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare


def generate_launch_description():
    return LaunchDescription([
        DeclareLaunchArgument("targets", default_value="[7, 9, 0]", description="the offices to deliver to"),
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
            parameters=[{"targets": LaunchConfiguration("targets"), "speed": 0.1}],
            output="screen",
        ),
    ])  # fmt: skip
