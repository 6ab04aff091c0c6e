#!/usr/bin/env python3
"""The driver of a two-node pair (run with pair_localizer.py): it follows the line and stops at offices.

At each office it reports on ``/driver/at_office`` and waits for the localizer's answer on
``/localizer/decision``; ``deliver K`` makes it turn towards the doors and back.
"""

import math

import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import Float64MultiArray, String, UInt32


class Driver:
    def __init__(self):
        self.cmd = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.at_office = rospy.Publisher("/driver/at_office", String, queue_size=1)
        self.rgb, self.line, self.fresh = None, 0, False
        self.err = self.prev = self.integral = 0.0
        self.detected = -100.0
        rospy.Subscriber("mean_img_rgb", Float64MultiArray, self.on_colour, queue_size=1)
        rospy.Subscriber("line_idx", UInt32, self.on_line, queue_size=1)

    def on_colour(self, msg):
        self.rgb = msg.data

    def on_line(self, msg):
        self.line, self.fresh = msg.data, True

    def drive(self, v, w):
        twist = Twist()
        twist.linear.x, twist.angular.z = v, w
        self.cmd.publish(twist)

    def step(self):
        if self.rgb is None:
            return
        now = rospy.get_time()
        office = min(self.rgb) <= 210
        if office and now - self.detected >= 13:
            self.detected = now
            self.drive(0.1, 0)
            rospy.sleep(3)
            self.drive(0, 0)
            rospy.sleep(3)
            self.at_office.publish("measure")
            answer = rospy.wait_for_message("/localizer/decision", String, timeout=5).data
            if answer.startswith("deliver"):
                rospy.loginfo("delivering: %s", answer)
                self.drive(0, math.pi / 12)
                rospy.sleep(6)
                self.drive(0, -math.pi / 12)
                rospy.sleep(6)
                self.detected += 12
            self.drive(0.1, 0)
        elif office or now - self.detected < 9:
            self.drive(0.1, 0)
        elif self.fresh:
            self.fresh = False
            self.prev, self.err = self.err, 320.0 - self.line
            if self.line:
                self.integral += 0.15 * self.err
            self.drive(0.1, 0.0055 * self.err + 0.001 * self.integral + 0.017 * (self.err - self.prev))


if __name__ == "__main__":
    rospy.init_node("driver")
    driver = Driver()
    rate = rospy.Rate(20)
    while not rospy.is_shutdown():
        driver.step()
        rate.sleep()
