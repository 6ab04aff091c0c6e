<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>mail_delivery</name>
  <version>0.1.0</version>
  <description>The final project's mail delivery as two nodes: a localizer that keeps the Bayes belief over the
    offices from the camera, and a driver that follows the line and delivers where the localizer is sure.</description>
  <maintainer email="team@example.com">ROB301 team</maintainer>
  <license>MIT</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
