#!/usr/bin/env python3
"""The report's node ported to rclpy, its callbacks still blocking with time.sleep (3 s rolling into an
office, 3 s standing, a 12 s delivery turn).

Under the single-threaded executor of ``rclpy.spin`` nothing else runs while a callback sleeps: the colour
callback does not run during the stand, so a colour measured at the end of the sleeps, as the rospy original
measures it, is the colour seen as the office was detected, at its edge (rospy ran each subscriber on a
thread of its own). Meanwhile the camera's messages wait in the subscriptions' queues, and with depth 1
(``create_subscription(..., 1)``) only the newest of each waits: so the node measures on the next colour
message after the stand, which is the one the camera sent last while it stood, and when the delivery turn
returns, the next line message is the camera's newest, so the PID steers on what the camera sees now.

    mailsim ros examples/ros2/sleepy_callbacks.py --map galbraith --deliver 7 9 0
"""

import math
import time

import rclpy
from geometry_msgs.msg import TwistStamped
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Float64MultiArray, UInt32

COLOUR_CODES = [(72, 255, 72), (255, 174, 0), (145, 145, 255), (255, 255, 0)]
"""green, orange, purple, yellow"""
COLOUR_MAP = [3, 1, 0, 3, 1, 2, 0, 2, 1, 0, 3]
"""Galbraith's offices in travel order, as indices of COLOUR_CODES"""


class MailRobot(Node):
    def __init__(self):
        super().__init__("sleepy_mail_robot")
        self.declare_parameter("targets", [7, 9, 0])
        self.targets = list(self.get_parameter("targets").value)
        self.create_subscription(Float64MultiArray, "mean_img_rgb", self.colour_callback, 1)
        self.create_subscription(UInt32, "line_idx", self.line_callback, 1)
        self.cmd_pub = self.create_publisher(TwistStamped, "cmd_vel", 1)
        n = len(COLOUR_MAP)
        self.belief = [1.0 / n] * n
        self.colour = None
        self.error = self.last_error = 0
        self.integral = 0.0
        self.cool_down = -100.0
        self.speed, self.turn = 0.1, 0.0
        self.measure_next = False

    def publish(self):
        msg = TwistStamped()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.twist.linear.x, msg.twist.angular.z = self.speed, self.turn
        self.cmd_pub.publish(msg)

    def colour_callback(self, msg):
        self.colour = list(msg.data)
        if self.measure_next:  # the newest reading of the stand: the one the depth-1 queue kept
            self.measure_next = False
            office = self.update_belief()
            if office in self.targets and self.belief[office] > 0.92:
                self.deliver(office)
                self.cool_down += 12
            self.speed = 0.1
            self.publish()

    def line_callback(self, msg):
        if self.colour is None:
            return
        self.last_error, self.error = self.error, 320 - msg.data
        if msg.data != 0:
            self.integral += self.error * 0.15
        now = time.time()
        if min(self.colour) > 210:
            if now - self.cool_down >= 9:
                derivative = self.error - self.last_error
                self.turn = 0.0055 * self.error + 0.001 * self.integral + 0.017 * derivative
        else:
            self.turn = 0.0
            self.publish()
            if now - self.cool_down >= 13:
                self.get_logger().info("colour detected, stopping line following")
                self.cool_down = now
                time.sleep(3)  # rolls on into the office: the callback blocks the executor
                self.speed = 0.0
                self.publish()
                time.sleep(3)  # stands; the colour is measured on the next colour message
                self.measure_next = True
                return
        self.publish()

    def deliver(self, office):
        self.get_logger().info(f"delivering mail at office {office}")
        self.targets.remove(office)
        self.speed, self.turn = 0.0, math.pi / 12
        self.publish()
        time.sleep(6)
        self.turn = -math.pi / 12
        self.publish()
        time.sleep(6)
        self.turn = 0.0

    def update_belief(self):
        distances = [sum((c - x) ** 2 for c, x in zip(code, self.colour)) for code in COLOUR_CODES]
        measured = distances.index(min(distances))
        n = len(COLOUR_MAP)
        predicted = [0.95 * self.belief[(i - 1) % n] + 0.05 * self.belief[i] for i in range(n)]
        posterior = [p * (0.88 if COLOUR_MAP[i] == measured else 0.04) for i, p in enumerate(predicted)]
        total = sum(posterior)
        self.belief = [p / total for p in posterior]
        office = max(range(n), key=lambda i: (self.belief[i], i))
        p = self.belief[office]
        self.get_logger().info(f"measured colour {measured}: most likely office {office}, p = {p:.3f}")
        return office


def main(args=None):
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    robot = MailRobot()
    try:
        rclpy.spin(robot)
    except KeyboardInterrupt:
        pass
    finally:
        robot.speed = robot.turn = 0.0
        for _ in range(3):
            robot.publish()
        robot.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
