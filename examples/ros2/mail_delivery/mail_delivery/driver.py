"""The driver: it follows the line and delivers where the localizer is sure a target office is.

A timer runs its state machine (``follow`` -> ``roll`` -> ``turn_in`` -> ``turn_back`` -> ``follow``) and
publishes the command on ``cmd_vel`` as the TurtleBot3 on Jazzy takes it, a TwistStamped. It follows the line
with the report's PID on ``line_idx`` (straight on where the line is hidden under an office's patch). When the
localizer's ``state`` names a pending office of ``targets``, it rolls on ``roll`` seconds onto the patch, then
turns a quarter turn towards the doors (to its left, travelling counter-clockwise) and back.
"""

import math

import rclpy
from geometry_msgs.msg import TwistStamped
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Float64, UInt32

TURN_RATE = math.pi / 12
"""rad/s: six seconds make a quarter turn, as in the report"""
TURN_TIME = 6.0


class Driver(Node):
    def __init__(self):
        super().__init__("driver")
        self.declare_parameter("targets", [7, 9, 0])  # mailsim gives the episode's targets
        self.pending = list(self.get_parameter("targets").value)
        self.speed = self.declare_parameter("speed", 0.1).value
        self.roll = self.declare_parameter("roll", 2.0).value
        self.kp, self.ki, self.kd = 0.0055, 0.001, 0.017
        self.line, self.fresh = 0, False
        self.err = self.prev = self.integral = 0.0
        self.w = 0.0
        self.phase, self.since, self.delivering = "follow", 0.0, None
        self.cmd = self.create_publisher(TwistStamped, "cmd_vel", 10)
        self.create_subscription(UInt32, "line_idx", self.on_line, 10)
        self.create_subscription(Float64, "state", self.on_state, 10)
        self.timer = self.create_timer(0.05, self.step)
        self.get_logger().info(f"delivering to offices {self.pending}")

    def now(self):
        return self.get_clock().now().nanoseconds * 1e-9

    def on_line(self, msg):
        self.line, self.fresh = msg.data, True

    def on_state(self, msg):
        office = round(msg.data)
        if self.phase == "follow" and office in self.pending:
            self.pending.remove(office)
            self.delivering = office
            self.enter("roll")

    def enter(self, phase):
        self.phase, self.since = phase, self.now()

    def drive(self, v, w):
        t = TwistStamped()
        t.header.stamp = self.get_clock().now().to_msg()
        t.header.frame_id = "base_link"
        t.twist.linear.x, t.twist.angular.z = v, w
        self.cmd.publish(t)

    def step(self):
        elapsed = self.now() - self.since
        if self.phase == "roll":
            self.drive(self.speed, 0.0)
            if elapsed >= self.roll:
                self.get_logger().info(f"delivering mail for office {self.delivering}")
                self.enter("turn_in")
        elif self.phase == "turn_in":
            self.drive(0.0, TURN_RATE)
            if elapsed >= TURN_TIME:
                self.enter("turn_back")
        elif self.phase == "turn_back":
            self.drive(0.0, -TURN_RATE)
            if elapsed >= TURN_TIME:
                self.get_logger().info(f"delivered; left to deliver: {self.pending}")
                self.enter("follow")
        else:
            self.follow()

    def follow(self):
        if self.fresh:
            self.fresh = False
            if self.line:
                self.prev, self.err = self.err, 320.0 - self.line
                self.integral += 0.15 * self.err
                self.w = self.kp * self.err + self.ki * self.integral + self.kd * (self.err - self.prev)
            else:  # the line is hidden under an office's patch: straight on
                self.w = 0.0
        self.drive(self.speed, self.w)


def main(args=None):
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = Driver()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        for _ in range(3):  # the robot must not drive on when the node ends
            node.cmd.publish(TwistStamped())
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
