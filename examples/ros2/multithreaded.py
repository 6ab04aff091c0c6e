#!/usr/bin/env python3
"""A MultiThreadedExecutor node: the line follower keeps its own callback while a reentrant "errand" callback
blocks for a whole stop, measurement and delivery.

The camera callbacks and the steering timer are in a mutually exclusive group, so they never run at the same
time as each other; the errand at each office runs in a reentrant group of its own and sleeps through the stop
and the delivery turn with time.sleep, while the camera callbacks go on updating the latest reading on another
of the executor's threads. The steering timer stands aside while an errand holds the robot.

    mailsim ros examples/ros2/multithreaded.py --map galbraith --deliver 7 9 0
"""

import math
import time

import rclpy
from geometry_msgs.msg import TwistStamped
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Float64MultiArray, UInt32

COLOURS = {"green": (72, 255, 72), "orange": (255, 174, 0), "purple": (145, 145, 255), "yellow": (255, 255, 0)}
LOOP = ["yellow", "orange", "green", "yellow", "orange", "purple", "green", "purple", "orange", "green", "yellow"]


class ErrandRobot(Node):
    def __init__(self):
        super().__init__("errand_robot")
        self.declare_parameter("targets", [7, 9, 0])
        self.targets = list(self.get_parameter("targets").value)
        camera = MutuallyExclusiveCallbackGroup()
        self.errands = ReentrantCallbackGroup()
        self.create_subscription(Float64MultiArray, "mean_img_rgb", self.colour_callback, 1, callback_group=camera)
        self.create_subscription(UInt32, "line_idx", self.line_callback, 1, callback_group=camera)
        self.create_timer(0.1, self.steer, callback_group=camera)
        self.cmd_pub = self.create_publisher(TwistStamped, "cmd_vel", 10)
        self.rgb, self.line = None, 0
        self.belief = [1.0 / len(LOOP)] * len(LOOP)
        self.error = self.last_error = self.integral = 0.0
        self.busy, self.detected = False, -100.0
        self.errand = None

    def send(self, v, w):
        msg = TwistStamped()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.twist.linear.x, msg.twist.angular.z = float(v), float(w)
        self.cmd_pub.publish(msg)

    def colour_callback(self, msg):
        self.rgb = list(msg.data)

    def line_callback(self, msg):
        self.line = msg.data

    def seconds(self):
        return self.get_clock().now().nanoseconds / 1e9

    def steer(self):
        if self.rgb is None or self.busy:
            return
        now = self.seconds()
        if min(self.rgb) <= 210 and now - self.detected >= 13:
            self.busy, self.detected = True, now
            self.errand = self.create_timer(0.0, self.stop_and_measure, callback_group=self.errands)
            return
        if min(self.rgb) <= 210 or now - self.detected < 9:
            self.send(0.1, 0.0)
            return
        self.last_error, self.error = self.error, 320.0 - self.line
        if self.line:
            self.integral += 0.15 * self.error
        self.send(0.1, 0.0055 * self.error + 0.001 * self.integral + 0.017 * (self.error - self.last_error))

    def stop_and_measure(self):
        """The errand at an office, in the reentrant group: it blocks its own thread only."""
        self.destroy_timer(self.errand)
        self.send(0.1, 0.0)
        time.sleep(3)  # roll into the office
        self.send(0.0, 0.0)
        time.sleep(3)  # stand: the camera callbacks keep the reading fresh meanwhile
        colour = min(COLOURS, key=lambda c: sum((a - b) ** 2 for a, b in zip(COLOURS[c], self.rgb)))
        n = len(LOOP)
        predicted = [0.95 * self.belief[(i - 1) % n] + 0.05 * self.belief[i] for i in range(n)]
        posterior = [p * (0.88 if LOOP[i] == colour else 0.04) for i, p in enumerate(predicted)]
        self.belief = [p / sum(posterior) for p in posterior]
        office = max(range(n), key=lambda i: (self.belief[i], i))
        self.get_logger().info(f"saw {colour}: office {office} with p = {self.belief[office]:.3f}")
        if office in self.targets and self.belief[office] > 0.92:
            self.get_logger().info(f"delivering mail at office {office}")
            self.targets.remove(office)
            self.send(0.0, math.pi / 12)
            time.sleep(6)
            self.send(0.0, -math.pi / 12)
            time.sleep(6)
            self.detected += 12
        self.send(0.1, 0.0)
        self.busy = False


def main(args=None):
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    robot = ErrandRobot()
    executor = MultiThreadedExecutor()
    executor.add_node(robot)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        for _ in range(3):
            robot.send(0.0, 0.0)
        executor.shutdown()
        robot.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
