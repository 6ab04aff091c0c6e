"""launch_ros.substitutions: a package's share folder, found in the workspace around the launch file."""

from launch import Substitution, unsimulated
from launch.utilities import normalize_to_list_of_substitutions, perform_substitutions


class FindPackageShare(Substitution):
    """The package's share folder: in mailsim, the package's own folder in the workspace, which holds what its
    setup.py installs to share/ (``launch/``, ``config/``) under the same names."""

    def __init__(self, package):
        self.__package = normalize_to_list_of_substitutions(package)

    @property
    def package(self):
        return self.__package

    def perform(self, context):
        from ament_index_python.packages import get_package_share_directory

        return get_package_share_directory(perform_substitutions(context, self.__package))

    def describe(self):
        return f"FindPackageShare(pkg='{' + '.join(s.describe() for s in self.__package)}')"


FindPackagePrefix = unsimulated(
    Substitution,
    "launch_ros.substitutions.FindPackagePrefix",
    "mailsim runs packages from their source; use FindPackageShare",
)
FindPackage = unsimulated(
    Substitution,
    "launch_ros.substitutions.FindPackage",
    "mailsim runs packages from their source; use FindPackageShare",
)
ExecutableInPackage = unsimulated(
    Substitution, "launch_ros.substitutions.ExecutableInPackage", "name the executable in a launch_ros.actions.Node"
)
Parameter = unsimulated(
    Substitution, "launch_ros.substitutions.Parameter", "nodes are not asked for their parameters in a launch file"
)

__all__ = ["ExecutableInPackage", "FindPackage", "FindPackagePrefix", "FindPackageShare", "Parameter"]
