"""std_msgs, simulated by mailsim."""
