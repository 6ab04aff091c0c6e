"""The localizer: it keeps the belief over the offices and publishes where it is sure the robot is.

It watches the camera's mean colour (``colour``, remapped to the camera's ``mean_img_rgb`` by the launch file)
and line (``line_idx``). An office starts where the colour leaves the line's grey (any channel at or below
``office_threshold``), once the camera has been back on the line (its grey, the line in view) for half a
second since the last office: standing and turning on a patch to deliver is still the same office. The colour
is averaged over ``measure_from``..``measure_to`` seconds after the office starts, classified to the nearest
colour code, and the Bayes filter predicts one office on and updates with it. It then publishes ``state``
(std_msgs/Float64): the office the belief favours when its probability is at least ``confidence``, else -1.0
(not sure yet).
"""

import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Float64, Float64MultiArray, UInt32

from .bayes import most_likely, nearest_colour, predict, update

LINE_FRAMES = 4
"""frames on the line (its grey, the line in view) that re-arm the office detector: half a second at 8 Hz"""


class Localizer(Node):
    def __init__(self):
        super().__init__("localizer")
        # the map, from config/galbraith.yaml: no defaults, so that a launch without it fails at once
        self.declare_parameter("colour_codes", Parameter.Type.DOUBLE_ARRAY)
        self.declare_parameter("office_colours", Parameter.Type.INTEGER_ARRAY)
        codes = self.get_parameter("colour_codes").value
        self.codes = [codes[i : i + 3] for i in range(0, len(codes), 3)]
        self.office_colours = list(self.get_parameter("office_colours").value)
        self.threshold = self.declare_parameter("office_threshold", 210.0).value
        self.p_correct = self.declare_parameter("p_correct", 0.88).value
        self.confidence = self.declare_parameter("confidence", 0.92).value
        self.window = (
            self.declare_parameter("measure_from", 1.0).value,
            self.declare_parameter("measure_to", 2.0).value,
        )
        n = len(self.office_colours)
        self.belief = [1.0 / n] * n
        self.line = 0
        self.on_line_frames = LINE_FRAMES
        self.entered = None  # when the camera entered the current office, in seconds
        self.samples = []
        self.state = self.create_publisher(Float64, "state", 10)
        self.create_subscription(Float64MultiArray, "colour", self.on_colour, 10)
        self.create_subscription(UInt32, "line_idx", self.on_line, 10)
        self.get_logger().info(f"{n} offices, {len(self.codes)} colours; publishing my belief on state")

    def now(self):
        return self.get_clock().now().nanoseconds * 1e-9

    def on_line(self, msg):
        self.line = msg.data

    def on_colour(self, msg):
        rgb = list(msg.data)
        office = min(rgb) <= self.threshold
        if self.entered is None:
            if office and self.on_line_frames >= LINE_FRAMES:
                self.entered, self.samples = self.now(), []
            self.on_line_frames = 0 if office or not self.line else self.on_line_frames + 1
            return
        since = self.now() - self.entered
        if since < self.window[0]:
            return
        if since < self.window[1]:
            self.samples.append(rgb)
            return
        samples = self.samples or [rgb]
        mean = [sum(channel) / len(samples) for channel in zip(*samples, strict=True)]
        colour = nearest_colour(mean, self.codes)
        self.belief = update(predict(self.belief), colour, self.office_colours, self.p_correct)
        office, p = most_likely(self.belief)
        sure = p >= self.confidence
        self.get_logger().info(
            f"measured colour {colour} ({', '.join(f'{c:.1f}' for c in mean)}): office {office}, p = {p:.3f}"
            + ("" if sure else " (not sure yet)")
        )
        self.state.publish(Float64(data=float(office) if sure else -1.0))
        self.entered = None


def main(args=None):
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = Localizer()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
