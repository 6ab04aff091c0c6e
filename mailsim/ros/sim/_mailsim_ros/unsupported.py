"""What mailsim does not simulate: a node that reaches for it stops with one line saying so."""

from __future__ import annotations

import sys
from importlib.machinery import PathFinder as _PathFinder

CAMERA = (
    "mailsim publishes the camera as camera_rgb / mean_img_rgb / color_rgb (String or a *MultiArray) and "
    "line_idx (String or an integer), and drives the robot from cmd_vel (Twist)"
)

INSTEAD = {
    "sensor_msgs": "no camera images are simulated; " + CAMERA,
    "cv_bridge": "no camera images are simulated; " + CAMERA,
    "image_transport": "no camera images are simulated; " + CAMERA,
    "actionlib": "actions are not simulated; publish and subscribe to topics instead",
    "rosservice": "services are not simulated; publish and subscribe to topics instead",
    "std_srvs": "services are not simulated; publish and subscribe to topics instead",
    "tf": "no transforms are simulated; " + CAMERA,
    "tf2_ros": "no transforms are simulated; " + CAMERA,
    "nav_msgs": "no odometry or maps are simulated; " + CAMERA,
}

ROS_PACKAGES = {
    "actionlib_msgs", "diagnostic_msgs", "dynamic_reconfigure", "gazebo_msgs", "genpy", "message_filters",
    "rosbag", "rosgraph", "rosgraph_msgs", "rosnode", "rosparam", "rospkg", "rostopic", "tf2_msgs",
    "tf_conversions", "trajectory_msgs", "turtlesim", "visualization_msgs",
}  # fmt: skip
"""ROS 1 Python packages that exist in a ROS install and not here."""

SIMULATED = "rospy, std_msgs.msg, geometry_msgs.msg and roslib"


class Unsupported(BaseException):
    """The node used something mailsim does not simulate (a BaseException: a node's ``except
    Exception`` must not swallow it)."""


def unsupported(what, instead=None):
    """Stop the node: ``what`` is not simulated."""
    raise Unsupported(f"{what} is not simulated by mailsim ({instead or 'mailsim simulates ' + SIMULATED})")


def _typo_of(name, names):
    """The one of ``names`` that ``name`` is likely a typo of, or None."""
    import difflib  # here: only a node that reaches for a missing name needs it

    close = difflib.get_close_matches(name, [n for n in names if not n.startswith("_")], 1, 0.8)
    return close[0] if close else None


def missing(module, name, names, instead=None):
    """Stop the node at ``module.name``, a name the simulated ``module`` (whose names are ``names``) lacks:
    a typo of one of them is Python's own AttributeError, with its suggestion; anything else is not simulated."""
    typo = _typo_of(name, names) if instead is None else None
    if typo is not None:
        if sys.version_info >= (3, 12):  # its traceback adds the suggestion itself, from name and obj
            raise AttributeError(f"module {module!r} has no attribute {name!r}", name=name, obj=sys.modules[module])
        raise AttributeError(f"module {module!r} has no attribute {name!r}. Did you mean: {typo!r}?")
    unsupported(f"{module}.{name}", instead)


SIM_PACKAGES = ("rospy", "std_msgs", "geometry_msgs", "roslib", "_mailsim_ros")

MODULE_INSTEAD = {
    "srv": "services are not simulated; publish and subscribe to topics instead",
    "service": "services are not simulated; publish and subscribe to topics instead",
    "numpy_msg": "no camera images are simulated; " + CAMERA,
}
"""What to use instead of a module of a simulated package that mailsim does not have, by its name."""


class _Finder:
    """A meta path finder (``find_spec`` is all the import system asks of one; the ``importlib.abc`` base
    class would cost the node's start-up a dozen modules it may never use)."""

    def find_spec(self, fullname, path, target=None):
        top = fullname.split(".")[0]
        if top in SIM_PACKAGES:
            if path is not None and _PathFinder.find_spec(fullname, path) is None:  # std_msgs.srv, rospy.impl
                parent, _, last = fullname.rpartition(".")
                typo = _typo_of(last, vars(sys.modules[parent])) if parent in sys.modules else None
                if typo is not None:  # from std_msgs.msg import Strng
                    raise ImportError(f"cannot import name {last!r} from {parent!r}. Did you mean: {typo!r}?")
                unsupported(f"import {fullname}", MODULE_INSTEAD.get(fullname.split(".")[1]))
            return
        if top in INSTEAD or top in ROS_PACKAGES or top.endswith(("_msgs", "_srvs")):
            unsupported(f"import {fullname}", INSTEAD.get(top))
        return


def install():
    """Refuse every import of a ROS package mailsim does not simulate."""
    sys.meta_path.insert(0, _Finder())
