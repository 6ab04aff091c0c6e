"""rosgraph_msgs, simulated by mailsim."""
