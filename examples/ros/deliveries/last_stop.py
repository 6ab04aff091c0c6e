"""Counts: the report's delivery, and then the robot stands still where it delivered (a last target)."""

import math

import rospy
from course import Robot

robot = Robot("last_stop")
robot.to_first_office()
robot.turn(math.pi / 12, 6)
robot.turn(-math.pi / 12, 6)
robot.command(0.0, 0.0)
rospy.spin()
