"""tf2_msgs, simulated by mailsim."""
