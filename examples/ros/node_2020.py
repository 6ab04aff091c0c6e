#!/usr/bin/env python
"""A 2020-style mail robot node, in the manner of the course's final projects of that year.

Topics: camera_rgb and line_idx as std_msgs/String, cmd_vel as Twist. All the thinking happens in the
line callback, which blocks: 3 s rolling into an office, 3 s standing, a 12 s delivery turn, and a
Rate(50).sleep() after every command. The main thread reads the keyboard through termios until Ctrl-C;
a finally block stops the robot.

    mailsim ros examples/ros/node_2020.py --map galbraith --deliver 7 9 0
"""

import math
import os
import select
import sys

import numpy as np
import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import String

if os.name != "nt":
    import termios
    import tty

settings = None


def get_key():
    tty.setraw(sys.stdin.fileno())
    ready, _, _ = select.select([sys.stdin], [], [], 0.1)
    key = sys.stdin.read(1) if ready else ""
    termios.tcsetattr(sys.stdin, termios.TCSADRAIN, settings)
    return key


class MailRobot:
    def __init__(self, colour_map, colour_codes, targets):
        self.colour_sub = rospy.Subscriber("camera_rgb", String, self.colour_callback)
        self.line_sub = rospy.Subscriber("line_idx", String, self.line_callback)
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.colour_map = colour_map
        self.colour_codes = np.array(colour_codes, dtype=float)
        self.targets = targets
        n = len(colour_map)
        self.belief = np.full(n, 1.0 / n)
        self.colour = None
        self.error = self.last_error = 0
        self.integral = 0.0
        self.cool_down = 0  # as the report's code has it: ROS time is the robot's clock, long past 13 s
        self.twist = Twist()
        self.twist.linear.x = 0.10
        self.rate = rospy.Rate(50)

    def colour_callback(self, msg):
        text = msg.data.replace("r:", "").replace("g:", "").replace("b:", "").replace(" ", "")
        self.colour = np.array([float(c) for c in text.split(",")])

    def line_callback(self, msg):
        if self.colour is None:
            return
        idx = int(msg.data)
        self.last_error = self.error
        self.error = 320 - idx
        if idx != 0:
            self.integral += self.error * 0.15
        self.drive()

    def drive(self):
        now = rospy.get_time()
        if min(self.colour) > 210:
            if now - self.cool_down >= 9:
                derivative = self.error - self.last_error
                self.twist.angular.z = 0.0055 * self.error + 0.001 * self.integral + 0.017 * derivative
        else:
            self.twist.angular.z = 0
            self.cmd_pub.publish(self.twist)
            if now - self.cool_down >= 13:
                rospy.loginfo("Colour detected, stopping line following")
                self.cool_down = now
                self.twist.linear.x = 0
                rospy.sleep(3)
                self.cmd_pub.publish(self.twist)
                rospy.sleep(3)
                self.update_belief()
                office = int(np.flatnonzero(self.belief == self.belief.max())[-1])
                rospy.loginfo("Most likely office %d, p = %.3f", office, self.belief[office])
                if office in self.targets and self.belief[office] > 0.92:
                    self.deliver(office)
                    self.targets.remove(office)
                    self.cool_down += 12
                self.twist.linear.x = 0.10
        self.cmd_pub.publish(self.twist)
        self.rate.sleep()

    def deliver(self, office):
        rospy.loginfo("Delivering mail at office %d", office)
        self.twist.linear.x = 0
        self.twist.angular.z = math.pi / 12
        self.cmd_pub.publish(self.twist)
        rospy.sleep(6)
        self.twist.angular.z = -math.pi / 12
        self.cmd_pub.publish(self.twist)
        rospy.sleep(6)
        self.twist.angular.z = 0

    def update_belief(self):
        distances = ((self.colour_codes - self.colour) ** 2).sum(axis=1)
        measured = int(np.argmin(distances))
        rospy.loginfo("Measured colour %d", measured)
        likelihood = np.where(np.array(self.colour_map) == measured, 0.88, 0.04)
        predicted = 0.95 * np.roll(self.belief, 1) + 0.05 * self.belief
        posterior = predicted * likelihood
        self.belief = posterior / posterior.sum()


if __name__ == "__main__":
    settings = termios.tcgetattr(sys.stdin)
    # 0 green, 1 orange, 2 purple, 3 yellow: the Galbraith loop in travel order
    colour_map = [3, 1, 0, 3, 1, 2, 0, 2, 1, 0, 3]
    colour_codes = [[72, 255, 72], [255, 174, 0], [145, 145, 255], [255, 255, 0]]
    rospy.init_node("mail_robot_2020")
    targets = rospy.get_param("/targets")  # the offices to deliver to: mailsim sets it from --deliver
    robot = MailRobot(colour_map, colour_codes, targets)
    rospy.sleep(0.5)
    try:
        while True:
            if get_key() == "\x03":
                rospy.loginfo("Finished!")
                break
    except Exception as e:
        print(f"comm failed: {e}")
    finally:
        rospy.loginfo("Final belief: %s", np.round(robot.belief, 3).tolist())
        cmd_publisher = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        cmd_publisher.publish(Twist())
