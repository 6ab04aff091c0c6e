"""visualization_msgs, simulated by mailsim."""
