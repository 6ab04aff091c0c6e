"""What the delivery cases share: a node that follows the line to the first office and stands on it, turns in
place or while driving, and drives on along the line. Each case beside it is a node file that imports this."""

import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import String, UInt32


class Robot:
    def __init__(self, name):
        rospy.init_node(name)
        self.pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.rgb, self.line = None, 320
        rospy.Subscriber("camera_rgb", String, self.on_colour, queue_size=1)
        rospy.Subscriber("line_idx", UInt32, self.on_line, queue_size=1)
        self.rate = rospy.Rate(20)

    def on_colour(self, msg):
        self.rgb = [float(part.split(":")[1]) for part in msg.data.split(",")]

    def on_line(self, msg):
        self.line = msg.data

    def command(self, v, w):
        twist = Twist()
        twist.linear.x, twist.angular.z = v, w
        self.pub.publish(twist)

    def follow(self, seconds=None, until_office=False, v=0.1):
        """Steer on the line for ``seconds``, or until the camera sees an office's patch."""
        end = None if seconds is None else rospy.get_time() + seconds
        while not rospy.is_shutdown():
            if until_office and self.rgb is not None and min(self.rgb) <= 210:
                return
            if end is not None and rospy.get_time() >= end:
                return
            self.command(v, 0.0055 * (320 - self.line) if self.line else 0.0)
            self.rate.sleep()

    def to_first_office(self):
        """Follow the line to the first office, roll 3 s onto its patch and stand, as the report's robot does."""
        self.follow(until_office=True)
        self.command(0.1, 0.0)
        rospy.sleep(3)
        self.command(0.0, 0.0)
        rospy.sleep(1)

    def turn(self, w, seconds, v=0.0):
        """Turn at ``w`` rad/s for ``seconds`` (standing, unless ``v``)."""
        self.command(v, w)
        rospy.sleep(seconds)
