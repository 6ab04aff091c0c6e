"""sensor_msgs, simulated by mailsim."""
