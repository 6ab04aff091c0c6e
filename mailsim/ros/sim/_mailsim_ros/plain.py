"""A command line's value as YAML reads it, for an interpreter without PyYAML: rospy's ``_param:=value``, rclpy's
``-p name:=value`` and a launch substitution are read as YAML when PyYAML is there, and as this where it is not."""

from __future__ import annotations

__all__ = ["plain_value"]


def plain_value(text):
    """``text``'s true or false, int or float, as YAML reads them; any other text as it is."""
    lowered = text.strip().lower()
    if lowered in ("true", "false"):
        return lowered == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text
