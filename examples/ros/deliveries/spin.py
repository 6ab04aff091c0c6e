"""Does not count: spinning in place for ever at an office."""

import math

import rospy
from course import Robot

robot = Robot("spin")
robot.to_first_office()
robot.command(0.0, math.pi / 4)
rospy.spin()
