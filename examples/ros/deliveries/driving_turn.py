"""Does not count: the report's 90 deg in and back, but while driving at 0.1 m/s, not standing."""

import math

from course import Robot

robot = Robot("driving_turn")
robot.to_first_office()
robot.turn(math.pi / 12, 6, v=0.1)
robot.turn(-math.pi / 12, 6, v=0.1)
robot.follow(5)
