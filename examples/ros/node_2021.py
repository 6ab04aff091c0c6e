#!/usr/bin/env python3
"""A 2021-style mail robot node: mean_img_rgb as UInt32MultiArray, line_idx as String.

The callbacks only store the latest reading; a `while not rospy.is_shutdown()` loop in main does the
driving, and blocks in it (rospy.sleep) to stand at offices and to deliver.

    mailsim ros examples/ros/node_2021.py --map galbraith --deliver 7 9 0
"""

import math

import numpy as np
import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import String, UInt32MultiArray

COLOUR_MAP = [3, 1, 0, 3, 1, 2, 0, 2, 1, 0, 3]  # Galbraith in travel order: 0 green 1 orange 2 purple 3 yellow
COLOUR_CODES = np.array([[72, 255, 72], [255, 174, 0], [145, 145, 255], [255, 255, 0]], dtype=float)


class Robot:
    def __init__(self, targets):
        self.targets = targets
        self.rgb = None
        self.line = None
        self.fresh = False
        self.error = self.last_error = 0.0
        self.integral = 0.0
        self.belief = np.full(len(COLOUR_MAP), 1.0 / len(COLOUR_MAP))
        self.last_office = -100.0
        self.pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        rospy.Subscriber("mean_img_rgb", UInt32MultiArray, self.on_colour, queue_size=1)
        rospy.Subscriber("line_idx", String, self.on_line, queue_size=1)

    def on_colour(self, msg):
        self.rgb = np.array(msg.data, dtype=float)

    def on_line(self, msg):
        self.line = int(msg.data)
        self.fresh = True

    def command(self, v, w):
        twist = Twist()
        twist.linear.x, twist.angular.z = v, w
        self.pub.publish(twist)

    def step(self):
        if self.rgb is None or self.line is None:
            return
        now = rospy.get_time()
        on_office = self.rgb.min() <= 210
        if on_office and now - self.last_office >= 13:
            self.visit_office(now)
            return
        if on_office or now - self.last_office < 9:
            self.command(0.1, 0.0)
            return
        if self.fresh:
            self.fresh = False
            self.last_error, self.error = self.error, 320.0 - self.line
            if self.line != 0:
                self.integral += 0.15 * self.error
            w = 0.0055 * self.error + 0.001 * self.integral + 0.017 * (self.error - self.last_error)
            self.command(0.1, w)

    def visit_office(self, now):
        rospy.loginfo("office ahead")
        self.last_office = now
        self.command(0.1, 0.0)
        rospy.sleep(3)
        self.command(0.0, 0.0)
        rospy.sleep(3)
        colour = int(np.argmin(((COLOUR_CODES - self.rgb) ** 2).sum(axis=1)))
        predicted = 0.95 * np.roll(self.belief, 1) + 0.05 * self.belief
        posterior = predicted * np.where(np.array(COLOUR_MAP) == colour, 0.88, 0.04)
        self.belief = posterior / posterior.sum()
        office = int(np.flatnonzero(self.belief == self.belief.max())[-1])
        rospy.loginfo("measured %d: office %d, p = %.3f", colour, office, self.belief[office])
        if office in self.targets and self.belief[office] > 0.92:
            rospy.loginfo("delivering to office %d", office)
            self.targets.remove(office)
            self.command(0.0, math.pi / 12)
            rospy.sleep(6)
            self.command(0.0, -math.pi / 12)
            rospy.sleep(6)
            self.last_office += 12
        self.command(0.1, 0.0)


if __name__ == "__main__":
    rospy.init_node("mail_robot_2021")
    robot = Robot(rospy.get_param("/targets"))  # the offices to deliver to: mailsim sets it from --deliver
    rate = rospy.Rate(20)
    try:
        while not rospy.is_shutdown():
            robot.step()
            rate.sleep()
    except rospy.ROSInterruptException:
        pass
    finally:
        robot.command(0.0, 0.0)
