"""``rospy.timer``: where rospy keeps ``Rate``, ``sleep`` and ``Timer``.

A node that imports from rospy's own modules (``from rospy.timer import ...``) gets the names of the
simulated ``rospy``; a name mailsim does not simulate stops the node, as it does from ``rospy``.
"""

from rospy import *  # noqa: F403
from rospy import __getattr__  # noqa: F401
