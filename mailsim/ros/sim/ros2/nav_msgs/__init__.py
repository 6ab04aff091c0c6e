"""nav_msgs, simulated by mailsim."""
