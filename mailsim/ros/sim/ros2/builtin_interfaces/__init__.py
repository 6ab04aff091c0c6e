"""builtin_interfaces, simulated by mailsim."""
