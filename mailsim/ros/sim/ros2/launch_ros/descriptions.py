"""launch_ros.descriptions: the parameter descriptions (composable nodes are not simulated)."""

from launch import NotSimulated, where

from .parameter_descriptions import Parameter, ParameterFile, ParameterValue


class ComposableNode:
    def __init__(self, *args, **kwargs):
        instead = "mailsim runs nodes in processes of their own"
        raise NotSimulated("launch_ros.descriptions.ComposableNode", where(), instead)


__all__ = ["ComposableNode", "Parameter", "ParameterFile", "ParameterValue"]
