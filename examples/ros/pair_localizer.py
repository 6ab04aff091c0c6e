#!/usr/bin/env python3
"""The localizer of a two-node pair (run with pair_driver.py): it keeps the belief over offices.

When the driver reports that it stands on an office (``/driver/at_office``), the localizer measures the
colour on ``camera_rgb``, updates its Bayes filter and answers on ``/localizer/decision``, a String:
``deliver K`` at a pending target it is sure of, ``drive`` otherwise.

    mailsim ros examples/ros/pair_localizer.py examples/ros/pair_driver.py --map galbraith --deliver 7 9 0
"""

import rospy
from std_msgs.msg import String

CODES = [(72, 255, 72), (255, 174, 0), (145, 145, 255), (255, 255, 0)]
LOOP = [3, 1, 0, 3, 1, 2, 0, 2, 1, 0, 3]


class Localizer:
    def __init__(self, targets):
        self.targets = targets
        self.rgb = None
        self.belief = [1.0 / len(LOOP)] * len(LOOP)
        self.decision = rospy.Publisher("/localizer/decision", String, queue_size=1)
        rospy.Subscriber("camera_rgb", String, self.on_colour)
        rospy.Subscriber("/driver/at_office", String, self.on_office)

    def on_colour(self, msg):
        self.rgb = [float(part.split(":")[1]) for part in msg.data.split(",")]

    def on_office(self, msg):
        colour = min(range(len(CODES)), key=lambda c: sum((a - b) ** 2 for a, b in zip(CODES[c], self.rgb)))
        n = len(LOOP)
        prior = [0.95 * self.belief[(i - 1) % n] + 0.05 * self.belief[i] for i in range(n)]
        post = [p * (0.88 if LOOP[i] == colour else 0.04) for i, p in enumerate(prior)]
        self.belief = [p / sum(post) for p in post]
        office = max(range(n), key=lambda i: (self.belief[i], i))
        rospy.loginfo("colour %d: office %d, p = %.3f", colour, office, self.belief[office])
        if office in self.targets and self.belief[office] > 0.92:
            self.targets.remove(office)
            self.decision.publish("deliver %d" % office)
        else:
            self.decision.publish("drive")


if __name__ == "__main__":
    rospy.init_node("localizer")
    Localizer(rospy.get_param("/targets"))  # the offices to deliver to: mailsim sets it from --deliver
    rospy.spin()
