"""The simulated ROS 1 client library and messages: put on the node's ``sys.path`` (never imported from here)."""
