"""rclpy.impl: the logger and its severities, where rclpy keeps them."""
