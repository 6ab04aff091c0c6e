"""Counts: the report's delivery, 90 deg in (pi/12 rad/s for 6 s) and 90 deg back, standing, then on along the line."""

import math

from course import Robot

robot = Robot("report_turn")
robot.to_first_office()
robot.turn(math.pi / 12, 6)
robot.turn(-math.pi / 12, 6)
robot.follow(5)
