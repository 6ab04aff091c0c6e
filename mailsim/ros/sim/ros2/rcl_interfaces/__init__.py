"""rcl_interfaces, simulated by mailsim."""
