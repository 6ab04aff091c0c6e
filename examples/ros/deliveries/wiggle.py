"""Does not count: wiggles of 30 deg to each side (pi/12 rad/s for 2 s), below ros.deliver_turn, standing."""

import math

from course import Robot

robot = Robot("wiggle")
robot.to_first_office()
for _ in range(3):
    robot.turn(math.pi / 12, 2)
    robot.turn(-math.pi / 12, 4)
    robot.turn(math.pi / 12, 2)
robot.follow(5)
