"""The runtime behind the simulated rospy: scheduler, clock, topics, wire format, the node's process."""
