"""Does not count: a U-turn, 180 deg in place (pi/4 rad/s for 4 s), then driving off along the line the other way."""

import math

from course import Robot

robot = Robot("u_turn")
robot.to_first_office()
robot.turn(math.pi / 4, 4)
robot.follow(8)
