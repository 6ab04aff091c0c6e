"""launch.launch_description_sources: launch files, loaded as ``ros2 launch`` loads them (Python ones only)."""

import os

from . import (
    LAUNCH_FILES,
    InvalidLaunchFileError,
    LaunchDescription,
    LaunchDescriptionSource,
    NotSimulated,
    unsimulated,
    where,
)
from .utilities import normalize_to_list_of_substitutions, perform_substitutions


class InvalidPythonLaunchFileError(InvalidLaunchFileError):
    pass


def load_python_launch_file_as_module(python_launch_file_path):
    """The launch file at ``python_launch_file_path`` run as a module of its own, as launch runs it."""
    from importlib.machinery import SourceFileLoader
    from importlib.util import module_from_spec, spec_from_loader

    path = os.path.abspath(python_launch_file_path)
    if not os.path.isfile(path):
        raise InvalidLaunchFileError(f"launch file {path} does not exist")
    LAUNCH_FILES.add(path)
    loader = SourceFileLoader("python_launch_file", path)
    module = module_from_spec(spec_from_loader(loader.name, loader))
    loader.exec_module(module)
    return module


def get_launch_description_from_python_launch_file(python_launch_file_path):
    """What the launch file's ``generate_launch_description()`` returns."""
    module = load_python_launch_file_as_module(python_launch_file_path)
    if not hasattr(module, "generate_launch_description"):
        raise InvalidPythonLaunchFileError(
            f"launch file at '{python_launch_file_path}' does not contain the required function "
            "'generate_launch_description()'"
        )
    description = module.generate_launch_description()
    if not isinstance(description, LaunchDescription):
        raise InvalidPythonLaunchFileError(
            f"generate_launch_description() of '{python_launch_file_path}' returned a {type(description).__name__}, "
            "expected a launch.LaunchDescription"
        )
    return description


class PythonLaunchDescriptionSource(LaunchDescriptionSource):
    """A Python launch file (its path may be made of substitutions)."""

    def __init__(self, launch_file_path):
        super().__init__(None, "<unknown>", "interpreted python launch file")
        self._path = normalize_to_list_of_substitutions(launch_file_path)
        self._expanded = None
        self._where = where()

    @property
    def location(self):
        return self._expanded if self._expanded is not None else "".join(s.describe() for s in self._path)

    def get_launch_description(self, context):
        if self._launch_description is None:
            self._expanded = perform_substitutions(context, self._path)
            self._check(self._expanded)
            self._launch_description = get_launch_description_from_python_launch_file(self._expanded)
        return self._launch_description

    def _check(self, path):
        pass


class AnyLaunchDescriptionSource(PythonLaunchDescriptionSource):
    """A launch file of any kind: mailsim reads Python ones."""

    def _check(self, path):
        if not path.endswith(".py"):
            raise NotSimulated(f"the launch file {path}", self._where, _PYTHON)


_PYTHON = "mailsim reads Python launch files"
FrontendLaunchDescriptionSource = unsimulated(
    LaunchDescriptionSource, "launch.launch_description_sources.FrontendLaunchDescriptionSource", _PYTHON
)
XMLLaunchDescriptionSource = unsimulated(
    LaunchDescriptionSource, "launch.launch_description_sources.XMLLaunchDescriptionSource", _PYTHON
)
YAMLLaunchDescriptionSource = unsimulated(
    LaunchDescriptionSource, "launch.launch_description_sources.YAMLLaunchDescriptionSource", _PYTHON
)

__all__ = [
    "AnyLaunchDescriptionSource",
    "FrontendLaunchDescriptionSource",
    "InvalidPythonLaunchFileError",
    "PythonLaunchDescriptionSource",
    "XMLLaunchDescriptionSource",
    "YAMLLaunchDescriptionSource",
    "get_launch_description_from_python_launch_file",
    "load_python_launch_file_as_module",
]
