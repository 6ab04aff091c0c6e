"""geometry_msgs, simulated by mailsim."""
