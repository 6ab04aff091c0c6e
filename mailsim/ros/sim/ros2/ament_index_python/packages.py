"""ament_index_python.packages: the packages of the workspace mailsim found, by name.

mailsim runs packages from their source, not from an install: a package's share folder is its own folder,
which holds what its setup.py installs to ``share/PKG`` (``launch/``, ``config/``, ``package.xml``) under the
same names. The workspace is handed to the process in :data:`PACKAGES_ENV`. Plain Python (3.8 and later).
"""

import json
import os
import pathlib

PACKAGES_ENV = "MAILSIM_ROS_PACKAGES"
"""The environment variable mailsim hands the workspace in: JSON, ``{"root": FOLDER, "packages": {NAME: FOLDER}}``."""


ROBOT_PACKAGES = ("turtlebot3",)
ROBOT = "; the TurtleBot3's own launch (its bringup, its camera) is what mailsim simulates: launch your nodes only"
"""What to say of the robot's own packages, which a student's launch file may include."""


class PackageNotFoundError(KeyError):
    pass


def _workspace():
    try:
        found = json.loads(os.environ.get(PACKAGES_ENV) or "{}")
    except ValueError:
        found = {}
    return found.get("root"), dict(found.get("packages") or {})


def get_search_paths():
    root, _ = _workspace()
    return [root] if root else []


def get_packages_with_prefixes():
    """Each package's folder, by name."""
    return _workspace()[1]


def get_package_share_directory(package_name, print_warning=True):
    """The package's share folder: its own folder (see the module's description)."""
    packages = _workspace()[1]
    if package_name not in packages:
        robot = ROBOT if package_name.startswith(ROBOT_PACKAGES) else ""
        raise PackageNotFoundError(f"package '{package_name}' not found, searching: {get_search_paths()}{robot}")
    return packages[package_name]


def get_package_share_path(package_name, print_warning=True):
    return pathlib.Path(get_package_share_directory(package_name, print_warning))


def get_package_prefix(package_name):
    from _mailsim_ros.unsupported import unsupported

    instead = "mailsim runs packages from their source; use get_package_share_directory"
    unsupported("ament_index_python.get_package_prefix", instead)


__all__ = [
    "PackageNotFoundError",
    "get_package_prefix",
    "get_package_share_directory",
    "get_package_share_path",
    "get_packages_with_prefixes",
    "get_search_paths",
]
