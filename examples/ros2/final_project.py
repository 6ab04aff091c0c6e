#!/usr/bin/env python3
"""The final project in the course's 2026 style: an rclpy node that follows the line, localizes itself with a
discrete Bayes filter over the offices, and delivers mail at its targets by turning towards the doors and back.

A timer runs a state machine on the node's clock (follow, roll, stand, turn in, turn back); the camera topics
only store the latest reading. The robot takes TwistStamped on cmd_vel, as the TurtleBot3 on Jazzy does.
The targets come as the parameter ``targets``, which mailsim gives every node that declares it
(``--ros-args -p targets:=[7,9,0]`` on the robot).

    mailsim ros examples/ros2/final_project.py --map galbraith --deliver 7 9 0
"""

import math

import rclpy
from geometry_msgs.msg import TwistStamped
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Float64MultiArray, UInt32

COLOURS = {"green": (72, 255, 72), "orange": (255, 174, 0), "purple": (145, 145, 255), "yellow": (255, 255, 0)}
LOOP = ["yellow", "orange", "green", "yellow", "orange", "purple", "green", "purple", "orange", "green", "yellow"]
"""Galbraith's offices in travel order, from office 0."""


def nearest(rgb):
    """The colour code closest to ``rgb`` (Euclidean distance), as the report measures colour."""
    return min(COLOURS, key=lambda name: sum((a - b) ** 2 for a, b in zip(COLOURS[name], rgb)))


class BayesLoc(Node):
    def __init__(self):
        super().__init__("final_project")
        self.declare_parameter("targets", [7, 9, 0])
        self.declare_parameter("speed", 0.1)
        self.targets = list(self.get_parameter("targets").value)
        self.speed = self.get_parameter("speed").value
        self.cmd_pub = self.create_publisher(TwistStamped, "cmd_vel", 10)
        self.create_subscription(Float64MultiArray, "mean_img_rgb", self.colour_callback, 1)
        self.create_subscription(UInt32, "line_idx", self.line_callback, 1)
        self.timer = self.create_timer(0.1, self.step)
        self.rgb, self.line, self.new_line = None, 0, False
        self.belief = [1.0 / len(LOOP)] * len(LOOP)
        self.state, self.until, self.detected = "follow", 0.0, -100.0
        self.error = self.last_error = self.integral = 0.0
        self.get_logger().info(f"delivering to offices {self.targets}")

    def colour_callback(self, msg):
        self.rgb = list(msg.data)

    def line_callback(self, msg):
        self.line, self.new_line = msg.data, True

    def now(self):
        return self.get_clock().now().nanoseconds / 1e9

    def send(self, v, w):
        msg = TwistStamped()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = "base_link"
        msg.twist.linear.x = float(v)
        msg.twist.angular.z = float(w)
        self.cmd_pub.publish(msg)

    def measure(self):
        """One Bayes step: the robot moved on one office (0.95) or stayed (0.05), then saw a colour."""
        colour = nearest(self.rgb)
        n = len(LOOP)
        predicted = [0.95 * self.belief[(i - 1) % n] + 0.05 * self.belief[i] for i in range(n)]
        posterior = [p * (0.88 if LOOP[i] == colour else 0.04) for i, p in enumerate(predicted)]
        total = sum(posterior)
        self.belief = [p / total for p in posterior]
        best = max(range(n), key=lambda i: (self.belief[i], i))
        self.get_logger().info(f"saw {colour}: office {best} with p = {self.belief[best]:.3f}")
        return best

    def step(self):
        if self.rgb is None:
            return
        now = self.now()
        office_colour = min(self.rgb) <= 210
        if self.state == "follow":
            if office_colour and now - self.detected >= 13:
                self.detected, self.state, self.until = now, "roll", now + 3
                self.send(self.speed, 0)
            elif office_colour or now - self.detected < 9:
                self.send(self.speed, 0)
            elif self.new_line:
                self.new_line = False
                self.last_error, self.error = self.error, 320.0 - self.line
                if self.line:
                    self.integral += 0.15 * self.error
                derivative = self.error - self.last_error
                self.send(self.speed, 0.0055 * self.error + 0.001 * self.integral + 0.017 * derivative)
        elif now >= self.until:
            if self.state == "roll":
                self.state, self.until = "stand", now + 3
                self.send(0, 0)
            elif self.state == "stand":
                office = self.measure()
                if office in self.targets and self.belief[office] > 0.92:
                    self.get_logger().info(f"delivering mail at office {office}")
                    self.targets.remove(office)
                    self.state, self.until = "turn_in", now + 6
                    self.detected += 12
                    self.send(0, math.pi / 12)
                else:
                    self.state = "follow"
                    self.send(self.speed, 0)
            elif self.state == "turn_in":
                self.state, self.until = "turn_back", now + 6
                self.send(0, -math.pi / 12)
            elif self.state == "turn_back":
                self.state = "follow"
                self.send(self.speed, 0)


def main(args=None):
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = BayesLoc()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        node.get_logger().info("stopping")
    finally:
        for _ in range(3):
            node.send(0, 0)
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
