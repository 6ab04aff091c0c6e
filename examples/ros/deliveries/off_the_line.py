"""Counts: -135 deg (-pi/8 rad/s for 6 s) and +98 deg back (4.35 s), standing: 37 deg right of the line, which
the steering finds again as the robot drives on."""

import math

from course import Robot

robot = Robot("off_the_line")
robot.to_first_office()
robot.turn(-math.pi / 8, 6)
robot.turn(math.pi / 8, 4.35)
robot.follow(8)
