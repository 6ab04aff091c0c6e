"""The simulated ROS 2 (Jazzy) client library and messages: put on the node's ``sys.path``, never imported from here."""
