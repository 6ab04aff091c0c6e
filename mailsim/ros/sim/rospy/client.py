"""``rospy.client``: where rospy keeps ``init_node``, ``spin`` and the parameters.

A node that imports from rospy's own modules (``from rospy.client import ...``) gets the names of the
simulated ``rospy``; a name mailsim does not simulate stops the node, as it does from ``rospy``.
"""

from rospy import *  # noqa: F403
from rospy import __getattr__  # noqa: F401
