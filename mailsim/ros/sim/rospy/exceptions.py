"""``rospy.exceptions``: where rospy keeps the exceptions.

A node that imports from rospy's own modules (``from rospy.exceptions import ...``) gets the names of the
simulated ``rospy``; a name mailsim does not simulate stops the node, as it does from ``rospy``.
"""

from rospy import *  # noqa: F403
from rospy import __getattr__  # noqa: F401
