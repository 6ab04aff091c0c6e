#!/usr/bin/env python3
"""A 2022-style mail robot node: mean_img_rgb as Float64MultiArray, line_idx as UInt32.

The node object is made before rospy.init_node, and a Rate(10) main loop runs a state machine that never
blocks: each state ends at a time on the ROS clock.

    mailsim ros examples/ros/node_2022.py --map galbraith --deliver 7 9 0
"""

import math

import rospy
from geometry_msgs.msg import Twist, Vector3
from std_msgs.msg import Float64MultiArray, UInt32

COLOURS = {"green": (72, 255, 72), "orange": (255, 174, 0), "purple": (145, 145, 255), "yellow": (255, 255, 0)}
LOOP = ["yellow", "orange", "green", "yellow", "orange", "purple", "green", "purple", "orange", "green", "yellow"]


def nearest(rgb):
    return min(COLOURS, key=lambda name: sum((a - b) ** 2 for a, b in zip(COLOURS[name], rgb)))


class MailNode:
    def __init__(self):
        self.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=10)
        self.rgb_sub = rospy.Subscriber("/mean_img_rgb", Float64MultiArray, self.colour_cb, queue_size=1)
        self.line_sub = rospy.Subscriber("/line_idx", UInt32, self.line_cb, queue_size=1)
        self.rgb, self.line, self.new_line = None, 0, False
        self.belief = [1.0 / len(LOOP)] * len(LOOP)
        self.state, self.until, self.detected = "follow", 0.0, -100.0
        self.err = self.prev = self.integral = 0.0
        self.targets = []

    def colour_cb(self, msg):
        self.rgb = list(msg.data)

    def line_cb(self, msg):
        self.line, self.new_line = msg.data, True

    def send(self, v, w):
        self.cmd.publish(Twist(Vector3(v, 0, 0), Vector3(0, 0, w)))

    def measure(self):
        colour = nearest(self.rgb)
        n = len(LOOP)
        predicted = [0.95 * self.belief[(i - 1) % n] + 0.05 * self.belief[i] for i in range(n)]
        post = [p * (0.88 if LOOP[i] == colour else 0.04) for i, p in enumerate(predicted)]
        total = sum(post)
        self.belief = [p / total for p in post]
        best = max(range(n), key=lambda i: (self.belief[i], i))
        rospy.loginfo("saw %s: office %d with p = %.3f", colour, best, self.belief[best])
        return best

    def tick(self):
        if self.rgb is None:
            return
        now = rospy.get_time()
        if self.state == "follow":
            if min(self.rgb) <= 210 and now - self.detected >= 13:
                self.detected, self.state, self.until = now, "roll", now + 3
                self.send(0.1, 0)
            elif min(self.rgb) <= 210 or now - self.detected < 9:
                self.send(0.1, 0)
            elif self.new_line:
                self.new_line = False
                self.prev, self.err = self.err, 320.0 - self.line
                if self.line:
                    self.integral += 0.15 * self.err
                self.send(0.1, 0.0055 * self.err + 0.001 * self.integral + 0.017 * (self.err - self.prev))
        elif now >= self.until:
            if self.state == "roll":
                self.state, self.until = "stand", now + 3
                self.send(0, 0)
            elif self.state == "stand":
                office = self.measure()
                if office in self.targets and self.belief[office] > 0.92:
                    self.targets.remove(office)
                    self.state, self.until = "turn_in", now + 6
                    self.detected += 12
                    self.send(0, math.pi / 12)
                else:
                    self.state = "follow"
                    self.send(0.1, 0)
            elif self.state == "turn_in":
                self.state, self.until = "turn_back", now + 6
                self.send(0, -math.pi / 12)
            elif self.state == "turn_back":
                self.state = "follow"
                self.send(0.1, 0)


node = MailNode()

if __name__ == "__main__":
    rospy.init_node("mail_robot_2022", anonymous=True)
    node.targets = rospy.get_param("/targets")  # the offices to deliver to: mailsim sets it from --deliver
    rospy.on_shutdown(lambda: node.send(0, 0))
    rate = rospy.Rate(10)
    while not rospy.is_shutdown():
        node.tick()
        rate.sleep()
